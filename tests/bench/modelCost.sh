#!/bin/bash
# Benchmark (prints figures, not a test): what each optional model costs in
# a coupled run. The vertical conveying scene (SPEC 7 A, 1000 particles,
# 14 m/s, pseudo-2D) is run with
#   bare      the engine without the suite's LIGGGHTS styles (demPlugins no)
#   none      the styles registered but none used (what a scene without
#             electrostatics, breakage or rolling friction runs)
#   rolling   fix rolling/cdt, mu_r 5e-5 m (the conveying tutorials' default)
#   elec      fix wall/electrostatic, Lambda 1, both walls (SPEC eq. 12)
#   breakage  fix breakage/ghadiri (SPEC eqs. 13-14) detecting every impact,
#             thresholds above the scene's impact speeds (no event: in a
#             coupled run the first insertions stop LIGGGHTS with 'Lost
#             atoms', a known bug of this version, see README)
#   all       the three together
# each REPEATS times; prints the CPU time of the whole solver run and of its
# DEM stage (the coupling's own report, CPU so that other load on the cores
# does not count), best of the repeats, the spread of the repeats, and the
# cost relative to 'bare'.
# Usage: tests/bench/modelCost.sh [workdir] [repeats] [coupled seconds]
cd "$(dirname "${BASH_SOURCE[0]}")/../.." || exit 1
. etc/bashrc
. etc/caseFunctions
work="${1:-$GF_ROOT/build/bench/modelCost}"
rep="${2:-3}"
tend="${3:-0.2}"
rm -rf "$work"; mkdir -p "$work"
tpl=tutorials/pneumaticConveying/verticalPipe
variants="bare none rolling elec breakage all"
load0=$(cut -d' ' -f1 /proc/loadavg)
for v in $variants; do
    for r in $(seq "$rep"); do
        c="$work/$v.$r"
        gfCopyCase "$tpl" "$c" >/dev/null || exit 1
        gfSetParams "$c/caseParameters" endTime=$tend settleTime=0.2 writeInterval=$tend
        roll="0"; extra=""
        case $v in
        bare) echo "demPlugins no;" >>"$c/constant/couplingProperties" ;;
        rolling) roll="5.0e-5" ;;
        elec) extra='fix elec all wall/electrostatic lambda 1 mode twowalls axis y lo 0 hi ${pipeWidth} g 9.81' ;;
        breakage) extra='fix brk all breakage/ghadiri v_chip 1000 v_frag 2000 file DEM/post/breakage_events.txt' ;;
        all) roll="5.0e-5"
             extra='fix elec all wall/electrostatic lambda 1 mode twowalls axis y lo 0 hi ${pipeWidth} g 9.81\nfix brk all breakage/ghadiri v_chip 1000 v_frag 2000 file DEM/post/breakage_events.txt' ;;
        esac
        gfSetParams "$c/caseParameters" rollingFriction=$roll
        [ -n "$extra" ] && sed -i "s|^fix             integr|$extra\nfix             integr|" "$c/DEM/in.liggghts"
        (cd "$c" && GF_RENDER=0 ./Allrun >log.Allrun 2>&1)
        grep -q "^PASS" "$c/log.Allrun" || echo "modelCost: $v.$r did not pass its own check, see $c/log.Allrun"
    done
done
echo "modelCost: vertical pipe, 1000 particles, 14 m/s, 0.2 s settling + $tend s coupled, best of $rep; load average at start $load0"
printf "%-9s %12s %10s %12s %10s %10s\n" variant "run cpu s" "spread %" "DEM cpu s" "vs bare %" "DEM vs bare"
for v in $variants; do
    for r in $(seq "$rep"); do
        awk -v v="$v" '
            /coupling steps, wall/ { for (i = 1; i <= NF; i++) if ($i == "ranks)") cpu = $(i + 1) }
            /^    DEM:/ { dem = $(NF - 1) }
            END { print v, cpu, dem }' "$work/$v.$r/log.voidFractionPimpleFoam"
    done
done | awk '
    { n[$1]++; if (!($1 in best) || $2 < best[$1]) { best[$1] = $2; dem[$1] = $3 }
      if (!($1 in worst) || $2 > worst[$1]) worst[$1] = $2; }
    END {
        split("bare none rolling elec breakage all", vs, " ")
        for (k = 1; k <= 6; k++) {
            v = vs[k]; if (!(v in best)) continue
            printf "%-9s %12.2f %10.1f %12.2f %+10.1f %+10.1f\n", v, best[v],
                100 * (worst[v] - best[v]) / best[v], dem[v],
                100 * (best[v] - best["bare"]) / best["bare"],
                100 * (dem[v] - dem["bare"]) / dem["bare"]
        }
    }'
for v in breakage all; do
    f="$work/$v.1/DEM/post/breakage_events.txt"
    [ -f "$f" ] && echo "  $v: $(grep -vc '^#' "$f") breakage events logged in $tend s"
done
