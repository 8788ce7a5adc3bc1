"""pvbatch script: the standard picture of a conveying case, the particles as
spheres coloured by their axial velocity over the gas void fraction (or the
gas velocity) of the fluid at the same time, one PNG per fluid write.

    pvbatch render_scene.py <case> [--out DIR] [--field voidfraction|U]
        [--every K] [--max N] [--size LONG] [--range VMIN VMAX]
        [--field-range FMIN FMAX]

Opens the case as a user does in ParaView: <case>/case.foam (the OpenFOAM
reader, its defaults) and <case>/DEM/post/particles.vtk.series (the
particles LIGGGHTS wrote at every fluid write, dump custom/vtk; times on
the fluid's clock, python/granularpost/series.py). A frame is drawn at each
time both hold, and the script stops if the two readers' data times differ
there. The fluid is cut at the slab's mid-plane (the mesh is one cell thick;
its front face would hide the spheres), coloured in grey, dark where the
gas is scarce; the spheres in colour (jet), one range for all frames
(global min/max unless --range / --field-range); parallel projection.
PNG names: snapshot_<DEM step>.png (the step of the particle file), for
contact_sheet.py. The time label is the fluid's (gas) time with the DEM's
beside it. Use render.sh to get an X server and the contact sheet."""
import argparse
import json
import os
import re
import sys
import time

from paraview.simple import (ColorBy, GetActiveViewOrCreate, GetAnimationScene,
                             GetColorTransferFunction, GetScalarBar, Glyph, Hide, Line,
                             OpenDataFile, OpenFOAMReader, Render, SaveScreenshot, Show, Slice,
                             Text)

from granularpost import caseio, series


def series_frames(case):
    """[(time, DEM step)] of the particle series on the fluid's clock."""
    with open(os.path.join(case, series.MAIN)) as fh:
        files = json.load(fh)["files"]
    out = []
    for f in files:
        m = re.search(r"particles_(\d+)\.vtk$", f["name"])
        out.append((float(f["time"]), int(m.group(1)) if m else -1))
    return sorted(out)


def pick(frames, every, nmax):
    frames = frames[::max(1, every)]
    if nmax and len(frames) > nmax:
        idx = sorted({int(round(i * (len(frames) - 1) / (nmax - 1.0))) for i in range(nmax)})
        frames = [frames[i] for i in idx]
    return frames


def data_time(proxy):
    return proxy.GetDataInformation().DataInformation.GetTime()


def grey_lut(name, lo, hi):
    """Grey from dark (lo) to white (hi): the gas under coloured spheres."""
    lut = GetColorTransferFunction(name)
    lut.ColorSpace = "RGB"
    lut.RGBPoints = [lo, 0.30, 0.30, 0.34, hi, 1.0, 1.0, 1.0]
    try:
        lut.AutomaticRescaleRangeMode = "Never"
    except AttributeError:
        pass
    return lut


def style_bar(bar, title, horizontal, location, position=None):
    bar.Title = title
    bar.ComponentTitle = ""
    bar.TitleColor = [0, 0, 0]
    bar.LabelColor = [0, 0, 0]
    bar.TitleFontSize = 14
    bar.LabelFontSize = 12
    bar.RangeLabelFormat = "%.3g"
    bar.Visibility = 1
    if horizontal:
        bar.Orientation = "Horizontal"
    if position is not None:
        bar.WindowLocation = "Any Location"
        bar.Position = position
        bar.ScalarBarLength = 0.36 if horizontal else 0.40
    else:
        bar.WindowLocation = location


def open_case(case, fields, every, nmax, who):
    """The case's fluid (case.foam, the OpenFOAM reader with the cell arrays
    ``fields``; a decomposed case when nothing is reconstructed), its
    particle series and the frames [(time, DEM step)] both hold, every
    K-th, at most nmax; None (after saying why) when there is none."""
    foam = os.path.join(case, "case.foam")
    if not os.path.exists(foam):
        open(foam, "a").close()  # ParaView opens the fluid case through an empty .foam file
    if not os.path.exists(os.path.join(case, series.MAIN)):
        print("%s: no %s (python3 -m granularpost.series %s writes it)" % (who, series.MAIN, case))
        return None
    fluid = OpenFOAMReader(FileName=foam)
    fluid.MeshRegions = ["internalMesh"]
    fluid.CellArrays = list(fields)
    fluid.Createcelltopointfiltereddata = 0
    fluid.UpdatePipelineInformation()
    if not [t for t in fluid.TimestepValues if t > 0] and \
            os.path.isdir(os.path.join(case, "processor0")):
        # a parallel run not reconstructed: its writes are in processor*/
        fluid.CaseType = "Decomposed Case"
        fluid.UpdatePipelineInformation()
    ftimes = list(fluid.TimestepValues)
    parts = OpenDataFile(os.path.join(case, series.MAIN))
    allf = series_frames(case)
    frames = [(t, st) for t, st in allf
              if any(abs(t - ft) <= 1e-9 * max(1.0, abs(t)) for ft in ftimes)]
    missing = len(allf) - len(frames)
    if missing:
        print("%s: %d particle frame%s with no fluid time left out"
              % (who, missing, "" if missing == 1 else "s"))
    frames = pick(frames, every, nmax)
    if not frames:
        print("%s: no time shared by case.foam (%s) and the particle series"
              % (who, ", ".join("%g" % t for t in ftimes[:5])))
        return None
    return fluid, parts, frames


def same_time(parts, fluid, t, who):
    """Both readers at data time t; False (after saying so) when they are
    not: the two would not step together."""
    parts.UpdatePipeline(t)
    fluid.UpdatePipeline(t)
    tp, tf = data_time(parts), data_time(fluid)
    if abs(tp - t) > 1e-9 * max(1.0, abs(t)) or abs(tf - t) > 1e-9 * max(1.0, abs(t)):
        print("%s: at t = %.10g s the particles show t = %.10g s and the fluid t = %.10g s: "
              "the two would not step together" % (who, t, tp, tf))
        return False
    return True


def white_view():
    """The standard pictures' render view: white, parallel projection, no
    orientation axes."""
    view = GetActiveViewOrCreate("RenderView")
    view.OrientationAxesVisibility = 0
    view.Background = [1, 1, 1]
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    view.CameraParallelProjection = 1
    return view


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("case")
    ap.add_argument("--out", default=None, help="default <case>/results/snapshots")
    ap.add_argument("--field", choices=["voidfraction", "U"], default="voidfraction",
                    help="the gas field under the particles (U: its axial component)")
    ap.add_argument("--every", type=int, default=1, help="every K-th fluid write")
    ap.add_argument("--max", type=int, default=0, help="at most N frames, evenly spaced")
    ap.add_argument("--size", type=int, default=1600, help="long image side in pixels")
    ap.add_argument("--range", type=float, nargs=2, default=None, metavar=("VMIN", "VMAX"),
                    help="particle axial velocity colour range (m/s)")
    ap.add_argument("--field-range", type=float, nargs=2, default=None,
                    metavar=("FMIN", "FMAX"), help="gas field range")
    a = ap.parse_args(argv)
    t_start = time.time()
    case = os.path.abspath(a.case)
    params = caseio.case_parameters(case)
    # the pipe case lies along x whatever its inclination (runs made before
    # it name their axis)
    axis = "x" if "inclination" in params else str(params.get("pipeAxis", "y")).strip()
    comp = {"x": 0, "y": 1}[axis]
    L = float(params["pipeLength"])
    W = float(params["pipeWidth"])
    settle = float(params.get("settleTime", 0.0))
    out = a.out or os.path.join(case, "results", "snapshots")
    os.makedirs(out, exist_ok=True)
    opened = open_case(case, [a.field], a.every, a.max, "render_scene")
    if opened is None:
        return 1
    fluid, parts, frames = opened

    # pass 1: one colour range for all frames, and both readers' data times
    vmin, vmax = float("inf"), float("-inf")
    fmin, fmax = float("inf"), float("-inf")
    fcomp = comp if a.field == "U" else 0
    for t, _ in frames:
        if not same_time(parts, fluid, t, "render_scene"):
            return 1
        rg = parts.PointData["v"].GetRange(comp)
        vmin, vmax = min(vmin, rg[0]), max(vmax, rg[1])
        rf = fluid.CellData[a.field].GetRange(fcomp)
        fmin, fmax = min(fmin, rf[0]), max(fmax, rf[1])
    if a.range:
        vmin, vmax = a.range
    if a.field_range:
        fmin, fmax = a.field_range
    if not vmax > vmin:
        vmax = vmin + 1e-6
    if not fmax > fmin:
        fmin = fmax - 1e-6

    view = white_view()

    b = fluid.GetDataInformation().GetBounds()
    zmid = 0.5 * (b[4] + b[5])
    cut = Slice(Input=fluid)
    cut.SliceType = "Plane"
    cut.SliceType.Origin = [0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), zmid]
    cut.SliceType.Normal = [0.0, 0.0, 1.0]
    try:
        cut.Triangulatetheslice = 0
    except AttributeError:
        pass
    gas = Show(cut, view)
    if a.field == "U":
        ColorBy(gas, ("CELLS", "U", "XYZ"[comp]))
    else:
        ColorBy(gas, ("CELLS", "voidfraction"))
    flut = grey_lut(a.field, fmin, fmax)
    if a.field == "U":
        flut.VectorMode = "Component"
        flut.VectorComponent = comp
    gas.LookupTable = flut
    # unlit: the grey is the field's value, not a shading of the plane
    gas.Ambient = 1.0
    gas.Diffuse = 0.0

    g = Glyph(Input=parts, GlyphType="Sphere")
    g.ScaleArray = ["POINTS", "radius"]
    g.ScaleFactor = 2.0  # the unit-diameter sphere scaled to 2 r
    g.GlyphMode = "All Points"
    try:
        g.OrientationArray = ["POINTS", "No orientation array"]
    except Exception:
        pass
    g.GlyphType.ThetaResolution = 12
    g.GlyphType.PhiResolution = 12
    disp = Show(g, view)
    ColorBy(disp, ("POINTS", "v", "XYZ"[comp]))
    vlut = GetColorTransferFunction("v")
    vlut.ApplyPreset("Jet", True)
    vlut.VectorMode = "Component"
    vlut.VectorComponent = comp
    vlut.RescaleTransferFunction(vmin, vmax)
    try:
        vlut.AutomaticRescaleRangeMode = "Never"
    except AttributeError:
        pass

    # the pipe walls across the axis, from the mesh
    ia, it = (1, 0) if axis == "y" else (0, 1)
    a_lo, a_hi = b[2 * ia], b[2 * ia + 1]
    t_lo, t_hi = b[2 * it], b[2 * it + 1]
    for tw in (t_lo, t_hi):
        p1, p2 = [0.0, 0.0, b[5]], [0.0, 0.0, b[5]]
        p1[ia], p2[ia] = a_lo, a_hi
        p1[it] = p2[it] = tw
        wd = Show(Line(Point1=p1, Point2=p2), view)
        wd.DiffuseColor = [0.1, 0.1, 0.1]
        wd.AmbientColor = [0.1, 0.1, 0.1]
        wd.LineWidth = 2.0

    ftitle = "gas void fraction" if a.field == "voidfraction" else "gas velocity U%s (m/s)" % axis
    vtitle = "particle velocity v%s (m/s)" % axis
    ac, tc = 0.5 * (a_lo + a_hi), 0.5 * (t_lo + t_hi)
    # pixels: the pipe at a.size / (1.04 L) px per metre, the time label
    # above it, the two colour bars beside (vertical) or below it
    pipe_px = int(a.size * (t_hi - t_lo) / (1.04 * (a_hi - a_lo)))
    if axis == "y":
        size = [pipe_px + 230, a.size]
        pscale = 0.52 * (a_hi - a_lo)
        wpp = 2.0 * pscale / size[1]  # metres a pixel
        cx = tc + (0.5 * size[0] - (16 + 0.5 * pipe_px)) * wpp
        cy = ac
        bx = (pipe_px + 50.0) / size[0]
        style_bar(GetScalarBar(vlut, view), vtitle, False, None, [bx, 0.53])
        style_bar(GetScalarBar(flut, view), ftitle, False, None, [bx, 0.06])
    else:
        size = [a.size, pipe_px + 170]
        pscale = 0.52 * (a_hi - a_lo) * size[1] / float(size[0])
        wpp = 2.0 * pscale / size[1]
        cx = ac
        cy = tc - (0.5 * size[1] - (40 + 0.5 * pipe_px)) * wpp
        style_bar(GetScalarBar(vlut, view), vtitle, True, None, [0.08, 0.06])
        style_bar(GetScalarBar(flut, view), ftitle, True, None, [0.56, 0.06])
    view.ViewSize = size
    disp.SetScalarBarVisibility(view, True)
    gas.SetScalarBarVisibility(view, True)
    label = Text(Text="")
    ld = Show(label, view)
    ld.Color = [0, 0, 0]
    ld.FontSize = 14
    # beside the pipe's top end (vertical), above the pipe (horizontal)
    ld.WindowLocation = "Upper Right Corner" if axis == "y" else "Upper Left Corner"
    Render(view)  # the first Render resets the camera: place it afterwards

    scene = GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    dt = series.clock(case)[0]
    written = []
    t_frames = time.time()
    for t, st in frames:
        scene.AnimationTime = t
        label.Text = ("t = %.4f s of gas flow\n(DEM %.4f s, step %d)" if axis == "y" else
                      "t = %.4f s of gas flow  (DEM %.4f s, step %d)") % (t, t + settle, st)
        view.CameraPosition = [cx, cy, 10.0]
        view.CameraFocalPoint = [cx, cy, 0.0]
        view.CameraViewUp = [0, 1, 0]
        view.CameraParallelScale = pscale
        Render(view)
        tp, tf = data_time(parts), data_time(fluid)
        if abs(tp - tf) > 0.25 * dt:
            print("render_scene: frame at t = %g s shows particles at %g s and the fluid at %g s"
                  % (t, tp, tf))
            return 1
        png = os.path.join(out, "snapshot_%09d.png" % st)
        SaveScreenshot(png, view, ImageResolution=size)
        written.append(png)
    Hide(label, view)
    n = max(len(written), 1)
    print("render_scene: %d PNG in %s (particle axial velocity %.4g .. %.4g m/s, %s %.4g .. "
          "%.4g; gas time %g .. %g s); %.2f s a frame (%.1f s in all)"
          % (len(written), out, vmin, vmax, a.field, fmin, fmax, frames[0][0], frames[-1][0],
             (time.time() - t_frames) / n, time.time() - t_start))
    return 0


def finish(main):
    """Run a pvbatch script's main(argv) and exit with its code, skipping
    ParaView's finalisation: under Xvfb it can fail (GLXBadContext) after
    all images are written and turn a good run into exit code 1."""
    rc = main(sys.argv[1:])
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(rc)


if __name__ == "__main__":
    finish(main)
