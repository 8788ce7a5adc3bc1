"""Copy a case's source files only, never the outputs of earlier runs.

Inside a git work tree the copy holds exactly the files git tracks under
the case (so a test or a sweep point starts from what a fresh clone has,
whatever ``./Allrun`` left in the source directory). Outside one (a case
unpacked from an archive, or a case a user copied out), it copies the
directory without the run outputs that ``gfCleanCase`` removes.

    python3 -m granularpost.casecopy SRC DST     (DST must not exist)
"""

import fnmatch
import os
import shutil
import subprocess
import sys

# what a run writes into a case (etc/caseFunctions gfCleanCase, plus the
# validation cases' run directories); matched against paths relative to
# the case
OUTPUTS = ["[1-9]*", "0.[0-9]*", "-[0-9]*", "processor*", "log.*", "postProcessing", "VTK",
           "0/C", "0/Cx", "0/Cy", "0/Cz", "0/V", "DEM/post", "DEM/restart", "DEM/in.params",
           "DEM/in.damping", "DEM/in.positions", "DEM/data.positions", "constant/polyMesh", "constant/inletVelocity", "results",
           "runRecord", "system/derivedParameters", "run", "run-*", ".Allrun.lock",
           ".Allrun.pid", "__pycache__", "*.pyc", "compare.txt"]


def _is_output(rel):
    parts = rel.split(os.sep)
    for k in range(1, len(parts) + 1):
        head = "/".join(parts[:k])
        for pat in OUTPUTS:
            if "/" in pat:
                if fnmatch.fnmatchcase(head, pat):
                    return True
            elif k == 1 and fnmatch.fnmatchcase(parts[0], pat) and parts[0] != "0":
                return True
            elif fnmatch.fnmatchcase(parts[k - 1], pat) and pat in ("__pycache__", "*.pyc",
                                                                     "log.*"):
                return True
    return False


def tracked_files(src):
    """Paths (relative to src) git tracks under src, or None outside git."""
    try:
        top = subprocess.run(["git", "-C", src, "rev-parse", "--show-toplevel"],
                             capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return None
    out = subprocess.run(["git", "-C", src, "ls-files", "-z", "--", "."],
                         capture_output=True, check=True).stdout
    files = [f.decode() for f in out.split(b"\0") if f]
    return files if top else None


TEMPLATE_FILE = "caseTemplate"
# written from the parameters at run time (granularpost.pipecase)
GENERATED = ["system/parameters", "constant/g", "DEM/in.params", "DEM/in.damping",
             "DEM/in.scene", "DEM/in.positions", "DEM/data.positions", "0/U",
             "system/decomposeParDict"]


def template_of(case):
    """The template directory a thin case names in its caseTemplate file
    (a path relative to the suite's top), or None."""
    f = os.path.join(case, TEMPLATE_FILE)
    if not os.path.isfile(f):
        return None
    with open(f) as fh:
        rel = fh.read().strip()
    root = os.environ.get("GF_ROOT") or os.path.abspath(
        os.path.join(os.path.dirname(__file__), "..", ".."))
    t = os.path.join(root, rel)
    if not os.path.isdir(t):
        raise FileNotFoundError("%s: template %s not found (GF_ROOT %s)" % (f, t, root))
    return t


def _source_files(src):
    files = tracked_files(src)
    if files:
        return files
    out = []
    for r, dirs, fs in os.walk(src):
        rel = os.path.relpath(r, src)
        dirs[:] = [d for d in dirs if not _is_output(os.path.normpath(os.path.join(rel, d))
                                                     if rel != "." else d)]
        for f in fs:
            p = os.path.normpath(os.path.join(rel, f)) if rel != "." else f
            if not _is_output(p):
                out.append(p)
    return out


def instantiate(case, log=print):
    """Copy the template's files that a thin case does not have yet (a file
    the case holds, edited or its own, wins); returns the files copied."""
    t = template_of(case)
    if t is None:
        return []
    done = []
    for rel in _source_files(t):
        d = os.path.join(case, rel)
        if not os.path.lexists(d):
            os.makedirs(os.path.dirname(d) or case, exist_ok=True)
            shutil.copy2(os.path.join(t, rel), d)
            done.append(rel)
    return done


def clean_template(case, log=print):
    """Remove what instantiate copied (where still equal to the template's
    file) and the files written from the parameters; an edited copy is kept
    and named."""
    t = template_of(case)
    if t is None:
        return
    import filecmp
    own = set(tracked_files(case) or [])  # one git call, not one a file
    for rel in _source_files(t):
        d = os.path.join(case, rel)
        if not os.path.isfile(d) or rel in own:
            continue
        if filecmp.cmp(d, os.path.join(t, rel), shallow=False):
            os.remove(d)
        else:
            log("%s: kept %s (edited: differs from the template's)" % (case, rel))
    for rel in GENERATED:
        p = os.path.join(case, rel)
        if os.path.isfile(p):
            os.remove(p)
    for r, dirs, fs in sorted(os.walk(case, topdown=False)):
        if r != case and not os.listdir(r):
            os.rmdir(r)


def copy_case(src, dst):
    """Copies src to dst (which must not exist); returns 'git' or 'cleaned'.
    A thin case (one naming a caseTemplate) is copied onto its template's
    files, so the copy is a whole case whose dictionaries can be edited."""
    src = os.path.abspath(src)
    if not os.path.isdir(src):
        raise FileNotFoundError("%s: no such case directory" % src)
    if os.path.exists(dst):
        raise FileExistsError("%s exists: copy into a new directory" % dst)
    t = template_of(src)
    if t is not None:
        for rel in _source_files(t):
            d = os.path.join(dst, rel)
            os.makedirs(os.path.dirname(d), exist_ok=True)
            shutil.copy2(os.path.join(t, rel), d)
        for rel in _source_files(src):
            if rel in GENERATED or not os.path.lexists(os.path.join(src, rel)):
                continue
            d = os.path.join(dst, rel)
            os.makedirs(os.path.dirname(d) or dst, exist_ok=True)
            shutil.copy2(os.path.join(src, rel), d, follow_symlinks=False)
        return "git" if tracked_files(src) else "cleaned"
    files = tracked_files(src)
    if files:
        for rel in files:
            s, d = os.path.join(src, rel), os.path.join(dst, rel)
            if not os.path.lexists(s):
                continue  # tracked but deleted in the work tree
            os.makedirs(os.path.dirname(d), exist_ok=True)
            shutil.copy2(s, d, follow_symlinks=False)
        os.makedirs(dst, exist_ok=True)
        return "git"

    def ignore(d, names):
        rel = os.path.relpath(d, src)
        return [n for n in names
                if _is_output(os.path.normpath(os.path.join(rel, n)) if rel != "." else n)]

    shutil.copytree(src, dst, symlinks=True, ignore=ignore)
    return "cleaned"


def ensure_copy(src, dst):
    """copy_case unless dst exists; safe when several processes (parallel
    tests, sweep points) want the same shared directory at once: each copies
    into a directory of its own and renames it into place, which is atomic."""
    if os.path.isdir(dst):
        return
    tmp = "%s.tmp%d" % (dst, os.getpid())
    shutil.rmtree(tmp, ignore_errors=True)
    copy_case(src, tmp)
    try:
        os.rename(tmp, dst)
    except OSError:
        shutil.rmtree(tmp, ignore_errors=True)   # another process was first
        if not os.path.isdir(dst):
            raise


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) == 2 and argv[0] in ("instantiate", "clean-template"):
        try:
            if argv[0] == "instantiate":
                instantiate(argv[1])
            else:
                clean_template(argv[1])
        except OSError as e:
            sys.stderr.write("casecopy: %s\n" % e)
            return 1
        return 0
    if len(argv) != 2:
        sys.stderr.write(__doc__)
        return 2
    try:
        how = copy_case(argv[0], argv[1])
    except (OSError, subprocess.CalledProcessError) as e:
        sys.stderr.write("casecopy: %s\n" % e)
        return 1
    print("copied %s -> %s (%s)" % (argv[0], argv[1],
                                    "files git tracks" if how == "git" else
                                    "source files, run outputs left out"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
