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
           "0/C", "0/Cx", "0/Cy", "0/Cz", "DEM/post", "DEM/restart", "DEM/in.params",
           "DEM/in.damping", "constant/polyMesh", "constant/inletVelocity", "results",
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


def copy_case(src, dst):
    """Copies src to dst (which must not exist); returns 'git' or 'cleaned'."""
    src = os.path.abspath(src)
    if not os.path.isdir(src):
        raise FileNotFoundError("%s: no such case directory" % src)
    if os.path.exists(dst):
        raise FileExistsError("%s exists: copy into a new directory" % dst)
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
        out = [n for n in names
               if _is_output(os.path.normpath(os.path.join(rel, n)) if rel != "." else n)]
        # 0/ is written from the templates 0.orig/ when the case runs
        if rel == "." and "0" in names and "0.orig" in names:
            out.append("0")
        return out

    shutil.copytree(src, dst, symlinks=True, ignore=ignore)
    return "cleaned"


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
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
