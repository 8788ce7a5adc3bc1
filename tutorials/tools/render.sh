#!/bin/bash
# render.sh <case> [outdir] [extra render_scene.py / render_snapshots.py options]
# Renders <case> with pvbatch into PNGs and assembles one contact sheet.
# A case with the particle series (DEM/post/particles.vtk.series) and a fluid
# gets the standard picture (render_scene.py): particles coloured by axial
# velocity over the gas void fraction at each fluid write, times on the
# fluid's clock; a 3-D round pipe (system/parameters with pipeDiameter and
# no pipeWidth) gets render_roundpipe.py's side view cut through the axis
# and its cross-section at mid-length instead. Otherwise (particles only:
# synthetic cases, runs made before LIGGGHTS wrote VTK) render_snapshots.py
# draws the particle VTK dumps, converting the text dumps first when there are none. Starts a
# private Xvfb when DISPLAY is unset (and stops it at the end).
set -e
if [ -z "$1" ] || [ "$1" = "-h" ] || [ "$1" = "--help" ]; then
    sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'
    exit 0
fi
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
case_dir="$(cd "$1" && pwd)"; shift
out="${1:-$case_dir/results/snapshots}"; [ $# -gt 0 ] && shift
PY=/usr/bin/python3
PVBATCH="${PVBATCH:-pvbatch}"
command -v "$PVBATCH" >/dev/null || { echo "render.sh: pvbatch not found" >&2; exit 2; }
scene=0
if [ -d "$case_dir/DEM/post/vtk" ] && [ -d "$case_dir/system" ]; then
    # the series lists what is on disk now (idempotent)
    "$PY" -m granularpost.series "$case_dir"
    [ -s "$case_dir/DEM/post/particles.vtk.series" ] && scene=1
fi
if [ $scene = 0 ] && ! ls "$case_dir"/DEM/post/*.vtk >/dev/null 2>&1; then
    echo "render.sh: no VTK dumps, converting text dumps"
    "$PY" -c "from granularpost import caseio; \
print(len(caseio.dumps_to_vtk('$case_dir')), 'VTK files')"
fi
# ParaView opens the fluid case through an empty .foam file
[ -d "$case_dir/system" ] && [ ! -e "$case_dir/case.foam" ] && touch "$case_dir/case.foam"
xpid=""
xlock="${TMPDIR:-/tmp}/granular-suite-xvfb.lock"
# A stopping Xvfb removes its display's socket on the way out; a server
# started for the same display meanwhile would lose its socket ("bad X
# server connection"). Starting and stopping therefore take the same lock,
# and the stop waits for the server to be gone.
cleanup() {
    [ -n "$xpid" ] || return 0
    exec 8>"$xlock"
    flock -w 60 8
    kill "$xpid" 2>/dev/null
    wait "$xpid" 2>/dev/null
    flock -u 8
    return 0
}
trap cleanup EXIT
if [ -z "$DISPLAY" ]; then
    command -v Xvfb >/dev/null || { echo "render.sh: no DISPLAY and no Xvfb" >&2; exit 2; }
    # An X server started with SIGUSR1 ignored signals its parent when it
    # accepts connections (a socket file alone is not enough under load).
    # Renders started together (parallel ctest, sweeps) pick and start their
    # servers one at a time, and never while another one stops.
    exec 8>"$xlock"
    flock -w 120 8 || { echo "render.sh: X display lock busy for 120 s" >&2; exit 2; }
    xready=0
    trap 'xready=1' USR1
    for n in $(seq 99 160); do
        [ -e "/tmp/.X$n-lock" ] || [ -e "/tmp/.X11-unix/X$n" ] && continue
        (trap '' USR1; exec Xvfb ":$n" -screen 0 1920x1600x24 -nolisten tcp -noreset \
            >/dev/null 2>&1 8>&-) &
        xpid=$!
        for i in $(seq 1 600); do
            [ "$xready" = 1 ] && break
            kill -0 "$xpid" 2>/dev/null || break
            sleep 0.1
        done
        if [ "$xready" = 1 ] && kill -0 "$xpid" 2>/dev/null; then
            export DISPLAY=":$n"
            break
        fi
        xpid=""
    done
    flock -u 8
    exec 8>&-
    # -noreset: without it the server resets when its last client leaves
    # (pvbatch's capability probe), refusing the next connection meanwhile
    # and signalling USR1 again
    trap '' USR1
    [ -n "$xpid" ] || { echo "render.sh: no free X display" >&2; exit 2; }
fi
mkdir -p "$out"
# a frame of an earlier render would enter this one's contact sheet
rm -f "$out"/snapshot_*.png
dtarg=""
[ -f "$case_dir/DEM/post/dt" ] && dtarg="--dt $(cat "$case_dir/DEM/post/dt")"
if [ $scene = 1 ]; then
    script=render_scene.py
    pf="$case_dir/system/parameters"
    if [ -f "$pf" ] && grep -q '^[[:space:]]*pipeDiameter[[:space:]]' "$pf" &&
        ! grep -q '^[[:space:]]*pipeWidth[[:space:]]' "$pf"; then
        script=render_roundpipe.py
    fi
    "$PVBATCH" "$here/$script" "$case_dir" --out "$out" "$@"
    # the frames are named by DEM step; their labels on the fluid's clock
    t0=$(sed -n 's/^[[:space:]]*settleTime[[:space:]]\{1,\}\([^;]*\);.*/\1/p' "$case_dir/caseParameters" | head -1)
    what="particles over the gas void fraction"
    [ $script = render_roundpipe.py ] && what="round pipe cut through its axis"
    "$PY" "$here/contact_sheet.py" "$out" -o "$out/contact_sheet.png" $dtarg --t0 "${t0:-0}" \
        --title "$(basename "$case_dir"): $what (t: gas flow time)"
else
    "$PVBATCH" "$here/render_snapshots.py" "$case_dir" --out "$out" "$@"
    "$PY" "$here/contact_sheet.py" "$out" -o "$out/contact_sheet.png" $dtarg \
        --title "$(basename "$case_dir")"
fi
