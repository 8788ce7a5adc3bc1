"""A case's initial fields 0/ written from the templates in 0.orig/.

The templates use OpenFOAM's dictionary macros: ``#include
"../caseParameters"`` with ``$Ugas``, and ``#include
"../constant/inletVelocity"`` (written by the Allrun from caseParameters).
OpenFOAM expands them when it reads a field, but ParaView's OpenFOAM
reader does not: it stops at ``$Ugas`` ("Expected number, '(' or ')',
found Ugas") and shows no time 0. So the run reads (and ParaView shows)
0/ with every value written out, as OpenFOAM's own tutorials keep 0.orig/
and copy it to 0/ before a run.

Expansion: an ``#include`` of the case's caseParameters supplies the
macros and is dropped; any other ``#include "file"`` is replaced by the
file's (expanded) contents; ``$name`` and ``${name}`` take the value of
caseParameters or of a plain ``name value;`` entry met earlier in the
file. Anything else that OpenFOAM would evaluate (``#calc``, ``#eval``,
``#includeEtc``, scoped ``$a.b`` macros) is refused with the file and line,
so that 0/ never silently differs from what OpenFOAM would read.

A file whose expanded text equals what 0/ holds is left alone (mtime
kept), so a rerun with the same parameters changes nothing.

    python3 -m granularpost.initialfields CASE
"""

import os
import re
import sys

TEMPLATES = "0.orig"
HEADER = ("// generated from %s/%s by granularpost.initialfields when the case runs: "
          "edit the template, not this file\n")
_INCLUDE = re.compile(r'#include\s+"([^"]+)"')
_MACRO = re.compile(r"\$(\{[A-Za-z_]\w*\}|[A-Za-z_][\w.:]*)")
_ENTRY = re.compile(r"^\s*([A-Za-z_]\w*)\s+([^;{}()\s][^;{}]*?)\s*;")
_REFUSED = re.compile(r"#(calc|eval|includeEtc|includeFunc|includeIfPresent|codeStream|"
                      r"remove|inputMode)\b")


class ExpansionError(ValueError):
    pass


def _is_parameters(path, case):
    return os.path.abspath(path) == os.path.abspath(os.path.join(case, "caseParameters"))


def expand(path, case, macros=None, _depth=0):
    """The text of ``path`` with includes and macros expanded."""
    if _depth > 8:
        raise ExpansionError("%s: includes nested more than 8 deep" % path)
    macros = {} if macros is None else macros
    with open(path) as fh:
        lines = fh.read().split("\n")
    out = []
    for no, line in enumerate(lines, 1):
        where = "%s:%d" % (os.path.relpath(path, case), no)
        code = line.split("//", 1)[0]
        m = _REFUSED.search(code)
        if m:
            raise ExpansionError("%s: #%s is not expanded here (write the value out in the "
                                 "template)" % (where, m.group(1)))
        pieces, pos, multi = [], 0, False
        for inc in _INCLUDE.finditer(code):
            target = os.path.normpath(os.path.join(os.path.dirname(path), inc.group(1)))
            if not os.path.isfile(target):
                raise ExpansionError("%s: #include \"%s\": %s not found" % (
                    where, inc.group(1), os.path.relpath(target, case)))
            pieces.append(code[pos:inc.start()])
            if _is_parameters(target, case):
                # the macro source: its keys are case parameters, not field entries
                macros.update({k: str(v) for k, v in _raw_params(target).items()})
            else:
                body = expand(target, case, macros, _depth + 1).strip().split("\n")
                if len(body) > 1:
                    # a multi-line body (the inlet's step table) on lines of
                    # its own, indented below the entry that includes it
                    ind = " " * (len(code) - len(code.lstrip()) + 4)
                    body = [""] + [ind + b for b in body] + [ind[4:]]
                pieces.append("\n".join(body))
                multi = len(body) > 1
            pos = inc.end()
        if pieces:
            rest = code[pos:]
            code = "".join(pieces) + (rest.lstrip() if multi else rest)
        code = _MACRO.sub(lambda mm: _value(mm.group(1), macros, where), code)
        m = _ENTRY.match(code)
        if m and m.group(1) not in ("FoamFile",):
            macros.setdefault(m.group(1), m.group(2))
        # the templates' comments say why a value is what it is: keep them
        comment = line[len(line.split("//", 1)[0]):]
        text = "\n".join(l.rstrip() for l in (code + comment).split("\n"))
        if text or not out or out[-1]:
            out.append(text)
    return "\n".join(out).rstrip("\n") + "\n"


def _raw_params(path):
    """key -> value text of caseParameters, as written (OpenFOAM pastes the
    text, so 14 stays 14 and 5e-5 stays 5e-5)."""
    out = {}
    with open(path) as fh:
        for line in fh:
            m = re.match(r"\s*([A-Za-z_]\w*)\s+([^;]+);", line.split("//", 1)[0])
            if m:
                out[m.group(1)] = m.group(2).strip()
    return out


def _value(name, macros, where):
    name = name.strip("{}")
    if "." in name or ":" in name:
        raise ExpansionError("%s: scoped macro $%s is not expanded here" % (where, name))
    if name not in macros:
        raise ExpansionError("%s: $%s is not set (not in caseParameters nor an earlier "
                             "entry of the file)" % (where, name))
    return macros[name]


def write_initial_fields(case, log=print):
    """Writes 0/<field> for every template in 0.orig/; returns the names
    (re)written. No 0.orig/: nothing to do (a case that keeps 0/ itself)."""
    src = os.path.join(case, TEMPLATES)
    if not os.path.isdir(src):
        return []
    dst = os.path.join(case, "0")
    os.makedirs(dst, exist_ok=True)
    written = []
    for name in sorted(os.listdir(src)):
        path = os.path.join(src, name)
        if not os.path.isfile(path) or name.startswith(".") or name.endswith("~"):
            continue
        text = HEADER % (TEMPLATES, name) + expand(path, case)
        out = os.path.join(dst, name)
        if os.path.exists(out):
            with open(out) as fh:
                if fh.read() == text:
                    continue
        tmp = out + ".tmp"
        with open(tmp, "w") as fh:
            fh.write(text)
        os.replace(tmp, out)
        written.append(name)
    if written:
        log("initialfields: 0/%s written from %s/" % (" 0/".join(written), TEMPLATES))
    return written


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        sys.stderr.write(__doc__)
        return 2
    try:
        write_initial_fields(argv[0])
    except (OSError, ExpansionError) as e:
        sys.stderr.write("initialfields: %s\n" % e)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
