#!/bin/bash
# Interrupt-and-restart round trip on the vertical pipe: run A goes straight
# from 0 to 0.02 s (writes every 0.01 s); run B is the same case stopped at
# 0.01 s and restarted from that write to 0.02 s. Passes when B resumed from
# the DEM restart (no second settling), kept every particle and every
# earlier write, ended on the same DEM step as A, and its mean axial
# particle velocity agrees with A's within 2 %. Positions are not compared:
# the restart reads fields written to 10 digits and a dense packing
# amplifies any difference within a few collision times (chaos).
set -u
work="$1"
. "$GF_ROOT/etc/bashrc"
src="$GF_ROOT/tutorials/pneumaticConveying/verticalPipe"
rm -rf "$work"; mkdir -p "$work"
prep() {
    cp -r "$src" "$1"
    sed -i "s/^settleTime .*/settleTime 0.02;/; s/^endTime .*/endTime $2;/; s/^writeInterval .*/writeInterval 0.01;/" "$1/caseParameters"
}
prep "$work/A" 0.02
prep "$work/B" 0.01
(cd "$work/A" && GF_RENDER=0 ./Allrun >log.Allrun 2>&1) || { echo "FAIL: run A"; exit 1; }
(cd "$work/B" && GF_RENDER=0 ./Allrun >log.Allrun 2>&1) || { echo "FAIL: run B first half"; exit 1; }
sed -i "s/^endTime .*/endTime 0.02;/" "$work/B/caseParameters"
(cd "$work/B" && GF_RENDER=0 ./Allrun >log.Allrun2 2>&1) || { echo "FAIL: run B restart"; exit 1; }
"$GF_PYTHON" - "$work" <<'PY'
import glob, math, os, re, sys
w = sys.argv[1]
def last(case):
    fs = glob.glob(os.path.join(case, "DEM", "post", "dump.*.txt"))
    f = max(fs, key=lambda p: int(re.findall(r"dump\.(\d+)\.txt", p)[0]))
    L = open(f).read().split("\n")
    i = [k for k, l in enumerate(L) if l.startswith("ITEM: ATOMS")][0]
    rows = [l.split() for l in L[i + 1:] if l.strip()]
    return int(L[1]), len(rows), sum(float(r[6]) for r in rows) / len(rows)
sa, na, va = last(os.path.join(w, "A"))
sb, nb, vb = last(os.path.join(w, "B"))
log = open(os.path.join(w, "B", "log.liggghts")).read()
resumed = "read_restart" in log and "Created orthogonal box" not in log
writes = all(os.path.isdir(os.path.join(w, "B", t)) for t in ("0.01", "0.02"))
dev = abs(va - vb) / abs(va)
ok = resumed and writes and sa == sb and na == nb and dev < 0.02
print(f"restart: resumed from DEM restart {resumed}, writes kept {writes}, "
      f"final DEM step {sb} (uninterrupted {sa}), particles {nb} ({na}), mean "
      f"axial velocity {vb:.4f} vs {va:.4f} m/s ({100 * dev:.2f} %, target 2 %)")
print("PASS: restartRoundTrip" if ok else "FAIL: restartRoundTrip")
sys.exit(0 if ok else 1)
PY
