#!/bin/bash
# The forceModels list and its pairing (constant/couplingProperties), on
# the settling sphere in water. Refused at start, with the message that
# says what is valid: a misspelt name (the valid names listed, from the
# selection table), a list that does not go with modelType or is no pairing
# at all (the valid combinations listed), a name given twice, forceModels
# together with the older switches, a bad outsideMesh. Accepted: a list
# without modelType selects its pairing (in any order), and the list that
# modelType B implies gives the same sphere velocity, bit for bit, as the
# shorthand; the older switch buoyancy no still runs, with a warning.
set -u
work="$1"
. "$GF_ROOT/etc/caseFunctions"
src="$GF_ROOT/tutorials/validation/settlingSphere"
rm -rf "$work"; mkdir -p "$work"
base="$work/base"
gfCopyCase "$src" "$base" >/dev/null || exit 1
cp "$base/caseParameters.water" "$base/caseParameters"
gfSetParams "$base/caseParameters" endTime=0.02 writeInterval=0.02
mkdir -p "$base/DEM/post"
(cd "$base" && gfWriteDemParams && gfRun blockMesh >/dev/null) || exit 1

# variant NAME 'sed script on couplingProperties' [line to append]
variant() {
    local c="$work/$1"
    cp -r "$base" "$c"
    sed -i "$2" "$c/constant/couplingProperties"
    [ -n "${3:-}" ] && echo "$3" >>"$c/constant/couplingProperties"
    (cd "$c" && stdbuf -oL voidFractionPimpleFoam >log.solver 2>&1)
    echo $? >"$c/rc"
}
variant shorthand ''
variant listB '/^modelType/d' 'forceModels (drag buoyancy);'
variant listAnyOrder '/^modelType/d' 'forceModels (buoyancy drag);'
variant listA '/^modelType/d' 'forceModels (drag pressureGradient buoyancy);'
variant misspelt '' 'forceModels (drag buoyancyy);'
variant notWithType 's/^modelType .*/modelType A;/' 'forceModels (drag buoyancy);'
variant noPairing '/^modelType/d' 'forceModels (drag pressureGradient);'
variant twice '' 'forceModels (drag drag buoyancy);'
variant both '' 'forceModels (drag buoyancy);
buoyancy no;'
variant oldSwitch '' 'buoyancy no;'
variant outsideBad '' 'outsideMesh delete;'

"$GF_PYTHON" - "$work" <<'PY'
import os, sys
w = sys.argv[1]
ok = True
def check(cond, what):
    global ok
    print(("ok   " if cond else "FAIL ") + what)
    ok = ok and cond
def run(name):
    c = os.path.join(w, name)
    return int(open(os.path.join(c, "rc")).read()), open(os.path.join(c, "log.solver")).read()
def velocity(name):
    return open(os.path.join(w, name, "DEM", "post", "velocity.dat")).read()
def first_line(log, key):
    return next((l.strip() for l in log.splitlines() if key in l), "(none)")

for name, pairing, listed in (("shorthand", "B", "(drag buoyancy)"),
                              ("listB", "B", "(drag buoyancy)"),
                              ("listAnyOrder", "B", "(buoyancy drag)"),
                              ("listA", "A", "(drag pressureGradient buoyancy)")):
    rc, log = run(name)
    check(rc == 0 and "Coupling: modelType %s," % pairing in log
          and "Coupling: forceModels %s" % listed in log and "\nEnd" in log,
          "%s: runs as pairing %s with forceModels %s" % (name, pairing, listed))
check(velocity("listB") == velocity("shorthand") and len(velocity("listB").splitlines()) > 100,
      "forceModels (drag buoyancy) and modelType B: the same sphere velocity, bit for bit")

refused = (
    ("misspelt", ["Unknown forceModel buoyancyy", "Valid forceModel entries are :",
                  "3(buoyancy drag pressureGradient)"]),
    ("notWithType", ["forceModels (drag buoyancy) does not go with modelType A",
                     "modelType A: forceModels (drag pressureGradient buoyancy); fluid -eps grad p",
                     "modelType B: forceModels (drag buoyancy); fluid -grad p",
                     "modelType studyLiteral: forceModels (drag); fluid -eps grad p + eps g"]),
    ("noPairing", ["forceModels (drag pressureGradient) is not one of the pairings",
                   "modelType B: forceModels (drag buoyancy)"]),
    ("twice", ["forceModels (drag drag buoyancy) lists drag twice"]),
    ("both", ["give either it or the older switches pressureGradientForce and buoyancy"]),
    ("outsideBad", ["Unknown outsideMesh delete", "2(stop remove)"]),
)
for name, texts in refused:
    rc, log = run(name)
    missing = [t for t in texts if t not in log]
    check(rc != 0 and not missing and "Starting time loop" not in log,
          "%s: refused at start: %s" % (name, first_line(log, texts[0]) if not missing
                                       else "missing %s" % missing))
rc, log = run("oldSwitch")
check(rc == 0 and "buoyancy false with modelType B" in log and "inconsistent pairing" in log
      and "Coupling: forceModels (drag)" in log,
      "buoyancy no (older switch): runs with forceModels (drag) and a warning")
print("PASS: forceModelsInput" if ok else "FAIL: forceModelsInput")
sys.exit(0 if ok else 1)
PY
