"""pvbatch script: the standard picture of a 3-D round-pipe case
(tutorials/pneumaticConveying/roundPipe3D), one PNG per fluid write, as
render_scene.py draws the slab scenes.

    pvbatch render_roundpipe.py <case> [--out DIR] [--every K] [--max N]
        [--size LONG] [--range VMIN VMAX] [--field-range FMIN FMAX]
        [--no-section]

Opens the case as a user does in ParaView: <case>/case.foam (the OpenFOAM
reader) and <case>/DEM/post/particles.vtk.series (times on the fluid's
clock, python/granularpost/series.py). A frame is drawn at each time both
hold; the script stops if the two readers' data times differ there.

The picture: a side view of the pipe (axis x, drawn horizontal, the flow
from left to right, as render_scene.py draws the slab's vertical pipe) cut
through its axis: the gas void fraction on the plane z = 0 in grey (dark
where the gas is scarce), and the particles whose centres lie within one
diameter d of that plane (|z| <= d) as spheres of diameter 2 r coloured by
their axial velocity vx (jet), one range for all frames (the min/max of the
drawn particles over the frames unless --range / --field-range). The cut
plane is drawn behind the spheres (parallel projection: moved along the
line of sight, unchanged in the picture), so that the spheres behind z = 0
show too. Below it on the right, enlarged to 185 px across (3x for the
1 m pipe at 1600 px; never shrunk), the cross-section at mid-length x = L/2 seen along the axis (from upstream; horizontal z,
vertical y): the void fraction there and the particles within d of it.
PNG names: snapshot_<DEM step>.png, for contact_sheet.py. Use render.sh to
get an X server and the contact sheet."""
import argparse
import os
import sys
import time

from paraview.simple import (Calculator, ColorBy, GetAnimationScene, GetColorTransferFunction,
                             GetScalarBar, Glyph, Hide, Line, PolyLineSource, Render,
                             SaveScreenshot, Show, Slice, Text, Threshold, Transform)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from render_scene import (data_time, finish, grey_lut, open_case, same_time,  # noqa: E402
                          style_bar, white_view)

from granularpost import foamio, series  # noqa: E402

SECTION_PX = 185.0  # the cross-section's diameter in pixels (no smaller than the pipe's)


def near(parts, coord, centre, half):
    """The particles whose centre coordinate `coord` lies within `half`
    of `centre` (a vertex cell each: Threshold on a point array)."""
    c = Calculator(Input=parts)
    c.AttributeType = "Point Data"
    c.ResultArrayName = "sel"
    c.Function = "abs(coords%s-(%.10g))" % (coord.upper(), centre)
    th = Threshold(Input=c)
    th.Scalars = ["POINTS", "sel"]
    try:
        th.LowerThreshold = -1.0
        th.UpperThreshold = half
        th.ThresholdMethod = "Between"
    except AttributeError:  # ParaView before 5.10
        th.ThresholdRange = [-1.0, half]
    return th


def spheres(src):
    g = Glyph(Input=src, GlyphType="Sphere")
    g.ScaleArray = ["POINTS", "radius"]
    g.ScaleFactor = 2.0  # the unit-diameter sphere scaled to 2 r
    g.GlyphMode = "All Points"
    try:
        g.OrientationArray = ["POINTS", "No orientation array"]
    except Exception:
        pass
    g.GlyphType.ThetaResolution = 12
    g.GlyphType.PhiResolution = 12
    return g


def moved(src, translate, rotate=(0.0, 0.0, 0.0), scale=(1.0, 1.0, 1.0)):
    tr = Transform(Input=src)
    try:
        tr.TransformAllInputVectors = 0
    except AttributeError:
        pass
    tr.Transform = "Transform"
    tr.Transform.Translate = list(translate)
    tr.Transform.Rotate = list(rotate)
    tr.Transform.Scale = list(scale)
    return tr


def wall(view, p1, p2, width=2.0):
    wd = Show(Line(Point1=p1, Point2=p2), view)
    wd.DiffuseColor = [0.1, 0.1, 0.1]
    wd.AmbientColor = [0.1, 0.1, 0.1]
    wd.LineWidth = width
    return wd


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("case")
    ap.add_argument("--out", default=None, help="default <case>/results/snapshots")
    ap.add_argument("--every", type=int, default=1, help="every K-th fluid write")
    ap.add_argument("--max", type=int, default=0, help="at most N frames, evenly spaced")
    ap.add_argument("--size", type=int, default=1600, help="image width in pixels")
    ap.add_argument("--range", type=float, nargs=2, default=None, metavar=("VMIN", "VMAX"),
                    help="particle axial velocity colour range (m/s)")
    ap.add_argument("--field-range", type=float, nargs=2, default=None,
                    metavar=("FMIN", "FMAX"), help="void fraction grey range")
    ap.add_argument("--no-section", action="store_true",
                    help="leave out the cross-section at mid-length")
    a = ap.parse_args(argv)
    t_start = time.time()
    case = os.path.abspath(a.case)
    params = foamio.read_params(os.path.join(case, "system", "parameters"))
    L = float(params["pipeLength"])
    D = float(params["pipeDiameter"])
    R = 0.5 * D
    d = float(params["d"])
    settle = float(params.get("settleTime", 0.0))
    out = a.out or os.path.join(case, "results", "snapshots")
    os.makedirs(out, exist_ok=True)
    opened = open_case(case, ["voidfraction"], a.every, a.max, "render_roundpipe")
    if opened is None:
        return 1
    fluid, parts, frames = opened

    xmid = 0.5 * L
    side = near(parts, "z", 0.0, d)
    sect = near(parts, "x", xmid, d)
    cut = Slice(Input=fluid)
    cut.SliceType = "Plane"
    cut.SliceType.Origin = [xmid, 0.0, 0.0]
    cut.SliceType.Normal = [0.0, 0.0, 1.0]
    xcut = Slice(Input=fluid)
    xcut.SliceType = "Plane"
    xcut.SliceType.Origin = [xmid, 0.0, 0.0]
    xcut.SliceType.Normal = [1.0, 0.0, 0.0]
    for c in (cut, xcut):
        try:
            c.Triangulatetheslice = 0
        except AttributeError:
            pass

    # pass 1: one colour range for all frames, and both readers' data times
    vmin, vmax = float("inf"), float("-inf")
    fmin, fmax = float("inf"), float("-inf")
    nside = []
    for t, _ in frames:
        if not same_time(parts, fluid, t, "render_roundpipe"):
            return 1
        for src in (side, sect):
            src.UpdatePipeline(t)
            if src.GetDataInformation().GetNumberOfPoints():
                rg = src.PointData["v"].GetRange(0)
                vmin, vmax = min(vmin, rg[0]), max(vmax, rg[1])
        nside.append(side.GetDataInformation().GetNumberOfPoints())
        for c in (cut, xcut):
            c.UpdatePipeline(t)
            rf = c.CellData["voidfraction"].GetRange(0)
            fmin, fmax = min(fmin, rf[0]), max(fmax, rf[1])
    if a.range:
        vmin, vmax = a.range
    if a.field_range:
        fmin, fmax = a.field_range
    if not vmax > vmin:
        vmin, vmax = (0.0, 1e-6) if not vmin < float("inf") else (vmin, vmin + 1e-6)
    if not fmax > fmin:
        fmin = fmax - 1e-6

    view = white_view()

    # pixels: the pipe's length over 1.04 of the width; below it the colour
    # bars (left) and the enlarged cross-section (right)
    ppm = a.size / (1.04 * L)  # pixels a metre
    pipe_px = ppm * D
    # the cross-section enlarged to SECTION_PX (3x for the 1 m pipe at 1600
    # px), never shrunk below the side view's scale
    zoom = max(1.0, SECTION_PX / pipe_px)
    sec_px = zoom * pipe_px if not a.no_section else 0.0
    below_px = max(150.0, sec_px + 50.0)
    size = [a.size, int(50 + pipe_px + below_px)]
    wpp = 1.0 / ppm
    pscale = 0.5 * size[1] * wpp
    cx = 0.5 * L
    # the pipe's axis 50 px + half the pipe below the top edge
    cy = -(0.5 * size[1] - 50 - 0.5 * pipe_px) * wpp
    zback = -4.0 * D  # the cut planes, behind every drawn sphere

    flut = grey_lut("voidfraction", fmin, fmax)
    vlut = GetColorTransferFunction("v")
    vlut.ApplyPreset("Jet", True)
    vlut.VectorMode = "Component"
    vlut.VectorComponent = 0
    vlut.RescaleTransferFunction(vmin, vmax)
    try:
        vlut.AutomaticRescaleRangeMode = "Never"
    except AttributeError:
        pass

    def show_gas(src):
        disp = Show(src, view)
        ColorBy(disp, ("CELLS", "voidfraction"))
        disp.LookupTable = flut
        disp.Ambient = 1.0  # unlit: the grey is the field's value
        disp.Diffuse = 0.0
        return disp

    def show_parts(src):
        disp = Show(src, view)
        ColorBy(disp, ("POINTS", "v", "X"))
        disp.LookupTable = vlut
        return disp

    gas = show_gas(moved(cut, (0.0, 0.0, zback)))
    pdisp = show_parts(spheres(side))
    for yw in (-R, R):
        wall(view, [0.0, yw, 2 * D], [L, yw, 2 * D])

    labels = []
    if not a.no_section:
        # the section's centre on the screen: right, below the pipe
        sx = L - 0.5 * zoom * D - 0.01 * L
        sy = -(0.5 * pipe_px + 25 + 0.5 * sec_px) * wpp
        # seen along +x (from upstream): the screen's right is +z, its up y;
        # (x, y, z) -> (z, y, -x) is a turn of +90 deg about y
        rot = (0.0, 90.0, 0.0)

        def to_panel(src, z):
            # the VTK transform scales, rotates, then translates: put the
            # section's plane x = L/2 at the origin first
            t0 = moved(src, (-xmid, 0.0, 0.0))
            return moved(t0, (sx, sy, z), rot, (zoom, zoom, zoom))

        show_gas(to_panel(xcut, zback))
        # the wall, a circle of radius R
        import math
        circ = PolyLineSource()
        circ.Points = [c for k in range(96) for c in
                       (sx + zoom * R * math.cos(2 * math.pi * k / 96.0),
                        sy + zoom * R * math.sin(2 * math.pi * k / 96.0), 2 * D)]
        circ.Closed = 1
        cd = Show(circ, view)
        cd.DiffuseColor = [0.1, 0.1, 0.1]
        cd.AmbientColor = [0.1, 0.1, 0.1]
        cd.LineWidth = 2.0
        show_parts(to_panel(spheres(sect), 0.0))
        lab = Text(Text="cross-section at x = %.3g m\n(%sparticles\nwithin d of it)"
                   % (xmid, "enlarged %.2gx; " % zoom if zoom > 1.01 else ""))
        ld = Show(lab, view)
        ld.Color = [0, 0, 0]
        ld.FontSize = 12
        ld.WindowLocation = "Any Location"
        ld.Position = [(sx / wpp + 0.5 * size[0] - cx / wpp - 0.5 * sec_px - 190) / size[0],
                       (0.5 * size[1] + (sy - cy) / wpp - 0.5 * sec_px + 4) / size[1]]
        labels.append(lab)
        # where the section lies on the side view
        wall(view, [xmid, -R, 2 * D], [xmid, R, 2 * D], 1.0)

    pdisp.SetScalarBarVisibility(view, True)
    gas.SetScalarBarVisibility(view, True)
    style_bar(GetScalarBar(vlut, view), "particle axial velocity vx (m/s)", True, None,
              [0.03, 0.08])
    style_bar(GetScalarBar(flut, view), "gas void fraction", True, None, [0.35, 0.08])
    for bar in (GetScalarBar(vlut, view), GetScalarBar(flut, view)):
        bar.ScalarBarLength = 0.26
    # Show / ColorBy may have rescaled the maps to the first frame: the
    # one range of all frames
    vlut.RescaleTransferFunction(vmin, vmax)
    flut.RGBPoints = [fmin, 0.30, 0.30, 0.34, fmax, 1.0, 1.0, 1.0]
    label = Text(Text="")
    ld = Show(label, view)
    ld.Color = [0, 0, 0]
    ld.FontSize = 14
    ld.WindowLocation = "Upper Left Corner"
    view.ViewSize = size
    Render(view)  # the first Render resets the camera: place it afterwards

    scene = GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    dt = series.clock(case)[0]
    written = []
    t_frames = time.time()
    for (t, st), n in zip(frames, nside):
        scene.AnimationTime = t
        label.Text = ("t = %.4f s of gas flow  (DEM %.4f s, step %d).  Cut through the axis "
                      "(z = 0), flow up the pipe (+x) to the right; the %d particles within "
                      "d = %.3g mm of the cut" % (t, t + settle, st, n, 1e3 * d))
        view.CameraPosition = [cx, cy, 10.0]
        view.CameraFocalPoint = [cx, cy, 0.0]
        view.CameraViewUp = [0, 1, 0]
        view.CameraParallelScale = pscale
        Render(view)
        tp, tf = data_time(parts), data_time(fluid)
        if abs(tp - tf) > 0.25 * dt:
            print("render_roundpipe: frame at t = %g s shows particles at %g s and the fluid "
                  "at %g s" % (t, tp, tf))
            return 1
        png = os.path.join(out, "snapshot_%09d.png" % st)
        SaveScreenshot(png, view, ImageResolution=size)
        written.append(png)
    Hide(label, view)
    n = max(len(written), 1)
    print("render_roundpipe: %d PNG in %s (particle axial velocity %.4g .. %.4g m/s, void "
          "fraction %.4g .. %.4g; gas time %g .. %g s); %.2f s a frame (%.1f s in all)"
          % (len(written), out, vmin, vmax, fmin, fmax, frames[0][0], frames[-1][0],
             (time.time() - t_frames) / n, time.time() - t_start))
    return 0


if __name__ == "__main__":
    finish(main)
