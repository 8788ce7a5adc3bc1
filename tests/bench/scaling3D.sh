#!/bin/bash
# Benchmark (prints figures, not a test; issue 18 item 3): the 3-D round
# pipe (tutorials/pneumaticConveying/roundPipe3D: O-grid, 16 000 cells,
# 11 200 particles of 2.8 mm, 14 m/s) run for the same short window on 1,
# 2, 4 and 8 ranks, each through its own ./Allrun (caseParameters nProcs:
# the fluid and the DEM cut into slabs along the pipe), then a second
# series with the pipe twice as long and twice the particles on twice the
# ranks (the same particles a rank). Prints per run: wall and CPU time and
# the stages, the speedup over the serial run's wall time, peak memory, the
# coupling's exchange traffic per coupling step and rank (messages, payload
# bytes, the size all-to-all, the particles a rank holds) beside the bytes
# LIGGGHTS couple/cfd's global arrays would move, and the largest position
# difference against the serial run at the window's end (17-digit dumps).
# Counts do not depend on the machine; times do: runs with more ranks than
# cores are oversubscribed (correctness and counts, not speed), and a
# speedup is only meaningful with the cores otherwise idle (the load
# average is printed).
# Usage: tests/bench/scaling3D.sh [workdir] [ranks ...]   (default 1 2 4 8)
#   GF_SCALING_WINDOW="settleTime endTime" (default "0.01 0.01"),
#   GF_SCALING_CELLS=N cells along the 1 m pipe (default 250; 2N for the
#   2 m one), GF_SCALING_DOUBLE=0 skips the second series, GF_SCALING_REPORT=1 runs
#   nothing and reports the runs already in workdir.
cd "$(dirname "${BASH_SOURCE[0]}")/../.." || exit 1
. etc/bashrc
. etc/caseFunctions
work="${1:-$GF_ROOT/build/bench/scaling3D}"
shift 2>/dev/null
ranks="${*:-1 2 4 8}"
read -r settle tend <<<"${GF_SCALING_WINDOW:-0.01 0.01}"
# cells along the 1 m pipe (the tutorial's 250; 256 makes every cut of 2,
# 4 and 8 ranks a DEM cut too, so no particle's centre lies in another
# rank's cells: f = 0 in doc/scaling.md's model)
cells="${GF_SCALING_CELLS:-250}"
mkdir -p "$work"
run() { # name nProcs caseParameters edits...
    local name="$1" dir="$work/$1" np="$2"
    shift 2
    rm -rf "$dir"
    gfCopyCase tutorials/pneumaticConveying/roundPipe3D "$dir" >/dev/null || return 1
    # a dispersed start (no 0.3 s settling column): the same state for every
    # rank count, particles on every rank from the first step
    gfSetParams "$dir/caseParameters" insertion=uniform settleTime="$settle" endTime="$tend" \
        writeInterval="$tend" nCellsAxial="$cells" "$@"
    [ "$np" = 1 ] || gfSetParams "$dir/caseParameters" nProcs="$np"
    cat >>"$dir/DEM/in.liggghts" <<'EOF'
variable        exactEvery equal round(${writeInterval}/${dtDem})
dump            exact all custom ${exactEvery} DEM/post/exact.*.txt id x y z vx vy vz
dump_modify     exact sort id format "%d %.17g %.17g %.17g %.17g %.17g %.17g"
EOF
    echo "$name: $np rank(s), load average $(cut -d' ' -f1-3 /proc/loadavg)" >"$dir/bench.load"
    (cd "$dir" && GF_RENDER=0 ./Allrun >log.Allrun 2>&1)
    echo "$name: $(grep -E '^(PASS|FAIL)' "$dir/log.Allrun")"
}
names=""
report=${GF_SCALING_REPORT:-0}
for n in $ranks; do
    [ "$report" = 1 ] || run "np$n" "$n"
    names="$names np$n"
done
if [ "${GF_SCALING_DOUBLE:-1}" = 1 ]; then
    # twice the pipe, twice the particles, twice the ranks: a rank holds
    # what it held above, so its traffic must be the same if it does not
    # grow with the total
    for n in $ranks; do
        [ "$n" -ge 2 ] || continue
        [ $((2 * n)) -le 8 ] || continue
        [ "$report" = 1 ] || run "long_np$((2 * n))" $((2 * n)) pipeLength=2 nCellsAxial=$((2 * cells)) nParticles=22400
        names="$names long_np$((2 * n))"
    done
fi
"$GF_PYTHON" - "$work" $names <<'PY'
import os, re, sys
from granularpost import caseio

work, names = sys.argv[1], sys.argv[2:]


def figures(name):
    d = os.path.join(work, name)
    log = open(os.path.join(d, "log.voidFractionPimpleFoam")).read()
    f = {"name": name, "load": open(os.path.join(d, "bench.load")).read().split("average")[1].strip()}
    m = re.search(r"after (\d+) coupling steps, wall ([0-9.eE+-]+) s, cpu \(all ranks\) ([0-9.eE+-]+) s", log)
    f["steps"], f["wall"], f["cpu"] = int(m.group(1)), float(m.group(2)), float(m.group(3))
    for st in ("DEM", "locate", "void fraction", "forces", "fluid solve", "exchange"):
        m = re.search(r"\n    %s: ([0-9.eE+-]+) s \([^)]*\), cpu ([0-9.eE+-]+) s" % st, log)
        f[st] = float(m.group(1))
    m = re.search(r"peak memory ([0-9.]+) MB \(largest rank\), ([0-9.]+) MB \(all (\d+) ranks\)", log)
    f["mem"], f["memAll"], f["np"] = float(m.group(1)), float(m.group(2)), int(m.group(3))
    tr = log.rfind("exchange traffic per coupling step")
    f["traffic"] = tr >= 0
    if tr >= 0:
        block = log[tr:tr + 1500]
        for key in ("messages", "payload bytes", "size all-to-all bytes", "DEM particles",
                    "parcels received"):
            m = re.search(r"%s: ([0-9.eE+-]+) ([0-9.eE+-]+) ([0-9.eE+-]+)" % key, block)
            f[key] = tuple(float(v) for v in m.groups())
        m = re.search(r"an array of the (\d+) particles on every rank .* would be (\d+) bytes", block)
        f["N"], f["ccfd"] = int(m.group(1)), int(m.group(2))
    f["pass"] = re.search(r"^PASS", open(os.path.join(d, "log.Allrun")).read(), re.M) is not None
    return f


def last_exact(name):
    files = caseio.dump_files(os.path.join(work, name), "exact.*.txt")
    fr = caseio.read_dump(files[-1])[-1]
    return fr


def max_dx(a, b):
    """largest position difference (m) between two runs' last exact dumps,
    periodic along x (the nearest image), and the particle counts"""
    fa, fb = last_exact(a), last_exact(b)
    ia, ib = fa.columns.index("id"), fb.columns.index("id")
    pa = {int(r[ia]): r[ia + 1:ia + 4] for r in fa.data}
    pb = {int(r[ib]): r[ib + 1:ib + 4] for r in fb.data}
    if set(pa) != set(pb):
        return float("inf"), fa.step
    L = fa.box[0][1] - fa.box[0][0]
    dx = 0.0
    for i, p in pa.items():
        q = pb[i]
        e = q[0] - p[0]
        e -= L * round(e / L)
        dx = max(dx, abs(e), abs(q[1] - p[1]), abs(q[2] - p[2]))
    return dx, fa.step


F = [figures(n) for n in names]
base = {f["name"]: f for f in F}
d = 2.8e-3
print("\n3-D round pipe scaling (issue 18 item 3): %s" % work)
print("| run | ranks | N | wall s | speedup | CPU s (all ranks) | DEM | locate | void fraction | "
      "forces | fluid | exchange | peak MB (rank / all) | messages | payload bytes (max / mean) | "
      "sizes bytes | particles a rank (max / min) | couple/cfd bytes a rank | max dx vs serial | "
      "check | load at start |")
print("|" + "---|" * 21)
for f in F:
    ref = "np1" if not f["name"].startswith("long") else None
    sp = base["np1"]["wall"] / f["wall"] if ref and "np1" in base else float("nan")
    if ref and f["name"] != "np1" and "np1" in base:
        dx, step = max_dx("np1", f["name"])
        dxs = "%.2e d" % (dx / d)
    elif f["name"] == "np1":
        dxs = "-"
    else:
        dxs = "(no serial run)"
    if f["traffic"]:
        tr = ("%.1f | %.0f / %.0f | %.0f | %.0f / %.0f | %d"
              % (f["messages"][0], f["payload bytes"][0], f["payload bytes"][1],
                 f["size all-to-all bytes"][0], f["DEM particles"][0], f["DEM particles"][2],
                 f["ccfd"]))
    else:
        tr = "- | - | - | - | (serial: no exchange)"
    print("| %s | %d | %s | %.1f | %.2f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.2f | %.0f / %.0f "
          "| %s | %s | %s | %s |"
          % (f["name"], f["np"], f.get("N", "-"), f["wall"], sp, f["cpu"], f["DEM"], f["locate"],
             f["void fraction"], f["forces"], f["fluid solve"], f["exchange"], f["mem"],
             f["memAll"], tr, dxs, "PASS" if f["pass"] else "FAIL", f["load"]))
print("(stage columns: the largest rank's wall seconds; %d coupling steps of the window; "
      "couple/cfd bytes: its arrays as CFDEMcoupling fills them, 10 numbers of 8 bytes for each of the N particles on every rank)"
      % F[0]["steps"])
PY
