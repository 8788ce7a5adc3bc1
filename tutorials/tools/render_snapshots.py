"""pvbatch script: render particle VTK dumps of a case as spheres coloured by
the axial velocity, one PNG per dump.

    pvbatch render_snapshots.py <case> [--out DIR] [--axis x|y] [--dt DT]
        [--every K] [--max N] [--size LONG] [--range VMIN VMAX]

Reads <case>/DEM/post/*.vtk (legacy VTK polydata written by LIGGGHTS
dump custom/vtk, point data 'radius' and the velocity vector 'v' or scalars
'vx','vy'), Glyph(Sphere) scaled by the radius (diameter = 2 r), coloured by
the velocity component along the pipe axis with one colour range for all
frames (global min/max unless --range), parallel projection of the slab.
PNG names: snapshot_<step>.png.  Use render.sh to get an X server and the
contact sheet.  Needs only ParaView's python (no matplotlib)."""
import argparse
import glob
import os
import re
import sys

from paraview.simple import (ColorBy, Delete, GetActiveViewOrCreate, GetColorTransferFunction,
                             GetScalarBar, Glyph, LegacyVTKReader, Line, Render,
                             SaveScreenshot, Show, Text)


def read_params(case):
    p = {}
    # every parameter of the run (the pipe case writes system/parameters)
    f = os.path.join(case, "system", "parameters")
    if not os.path.exists(f):
        f = os.path.join(case, "caseParameters")
    if os.path.exists(f):
        txt = re.sub(r"//[^\n]*", "", open(f).read())
        for k, v in re.findall(r"^\s*(\w+)\s+([^;{}]+);", txt, flags=re.M):
            p[k] = v.strip()
    return p


def dump_box(case):
    """Box bounds of the first text dump (None if there is none)."""
    files = glob.glob(os.path.join(case, "DEM", "post", "dump.*.txt"))
    if not files:
        return None
    with open(sorted(files)[0]) as fh:
        lines = [fh.readline() for _ in range(8)]
    try:
        return [[float(v) for v in lines[5 + k].split()[:2]] for k in range(3)]
    except (IndexError, ValueError):
        return None


def step_of(f):
    nums = re.findall(r"\d+", os.path.basename(f))
    return int(nums[-1]) if nums else 0


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("case")
    ap.add_argument("--out", default=None, help="default <case>/results/snapshots")
    ap.add_argument("--axis", choices=["x", "y"], default=None,
                    help="pipe axis (default pipeAxis of caseParameters, else y)")
    ap.add_argument("--dt", type=float, default=None,
                    help="DEM time step for the time label (default DEM/post/dt)")
    ap.add_argument("--every", type=int, default=1, help="render every K-th dump")
    ap.add_argument("--max", type=int, default=0, help="at most N dumps, evenly spaced")
    ap.add_argument("--size", type=int, default=1600, help="long image side in pixels")
    ap.add_argument("--range", type=float, nargs=2, default=None, metavar=("VMIN", "VMAX"))
    ap.add_argument("--pattern", default="*.vtk", help="glob in DEM/post (default *.vtk)")
    a = ap.parse_args(argv)
    case = os.path.abspath(a.case)
    params = read_params(case)
    # the pipe case lies along x whatever its inclination
    axis = a.axis or ("x" if "inclination" in params else params.get("pipeAxis", "y").strip())
    comp = {"x": 0, "y": 1}[axis]
    out = a.out or os.path.join(case, "results", "snapshots")
    os.makedirs(out, exist_ok=True)
    dt = a.dt
    dtf = os.path.join(case, "DEM", "post", "dt")
    if dt is None and os.path.exists(dtf):
        dt = float(open(dtf).read().split()[0])
    files = sorted(glob.glob(os.path.join(case, "DEM", "post", a.pattern)), key=step_of)
    files = files[::max(1, a.every)]
    if a.max and len(files) > a.max:
        idx = sorted({int(round(i * (len(files) - 1) / (a.max - 1.0))) for i in range(a.max)})
        files = [files[i] for i in idx]
    if not files:
        print("render_snapshots: no VTK files in %s/DEM/post" % case)
        return 1
    L = float(params.get("pipeLength", 1.0))
    W = float(params.get("pipeWidth", 0.04))

    # pass 1: global velocity range and bounds
    vmin, vmax = float("inf"), float("-inf")
    bounds = None
    arrays = None
    for f in files:
        r = LegacyVTKReader(FileNames=[f])
        r.UpdatePipeline()
        pd = r.PointData
        names = pd.keys()
        if "v" in names:
            rg = pd["v"].GetRange(comp)
            arrays = ("v", ["X", "Y", "Z"][comp])
        elif ("v" + axis) in names:
            rg = pd["v" + axis].GetRange(0)
            arrays = ("v" + axis, None)
        else:
            print("render_snapshots: %s has no velocity array (v or v%s)" % (f, axis))
            return 1
        vmin, vmax = min(vmin, rg[0]), max(vmax, rg[1])
        b = r.GetDataInformation().GetBounds()
        if bounds is None:
            bounds = list(b)
        else:
            bounds = [min(bounds[0], b[0]), max(bounds[1], b[1]), min(bounds[2], b[2]),
                      max(bounds[3], b[3]), min(bounds[4], b[4]), max(bounds[5], b[5])]
        Delete(r)
    if a.range:
        vmin, vmax = a.range
    if not vmax > vmin:
        vmax = vmin + 1e-6
    # pipe extent: dump box, else [0, W] x [0, L]
    box = dump_box(case)
    ia, it = (1, 0) if axis == "y" else (0, 1)
    if box is None:
        box = [[0.0, 0.0], [0.0, 0.0], [0.0, 0.0]]
        box[ia] = [0.0, L]
        box[it] = [0.0, W]
    a_lo, a_hi = box[ia]
    t_lo, t_hi = box[it]
    if t_hi - t_lo > 1.5 * W:  # walls inside a larger box: centred pipe
        tc = 0.5 * (t_lo + t_hi)
        t_lo, t_hi = tc - 0.5 * W, tc + 0.5 * W
    ac, tc = 0.5 * (a_lo + a_hi), 0.5 * (t_lo + t_hi)
    if axis == "y":
        size = [max(260, int(a.size * W / L) + 220), a.size]
        pscale = 0.52 * L
        # pipe in the left part of the image, the colour bar on the right
        cx = tc + 0.22 * (2.0 * pscale * size[0] / float(size[1]))
        cy = ac
    else:
        size = [a.size, max(260, int(a.size * W / L) + 200)]
        pscale = 0.52 * L * size[1] / float(size[0])
        cx = ac
        cy = tc - 0.2 * (2.0 * pscale)
    walls = []
    for tw in (t_lo, t_hi):
        p1, p2 = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
        p1[ia], p2[ia] = a_lo, a_hi
        p1[it] = p2[it] = tw
        ln = Line(Point1=p1, Point2=p2)
        walls.append(ln)
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = size
    view.OrientationAxesVisibility = 0
    view.Background = [1, 1, 1]
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    view.CameraParallelProjection = 1
    for ln in walls:
        wd = Show(ln, view)
        wd.DiffuseColor = [0.2, 0.2, 0.2]
        wd.AmbientColor = [0.2, 0.2, 0.2]
        wd.LineWidth = 2.0
    Render(view)  # the first Render resets the camera: do it before placing it
    written = []
    for f in files:
        r = LegacyVTKReader(FileNames=[f])
        g = Glyph(Input=r, GlyphType="Sphere")
        g.ScaleArray = ["POINTS", "radius"]
        g.ScaleFactor = 2.0
        g.GlyphMode = "All Points"
        try:
            g.OrientationArray = ["POINTS", "No orientation array"]
        except Exception:
            pass
        g.GlyphType.ThetaResolution = 12
        g.GlyphType.PhiResolution = 12
        disp = Show(g, view)
        if arrays[1]:
            ColorBy(disp, ("POINTS", arrays[0], arrays[1]))
        else:
            ColorBy(disp, ("POINTS", arrays[0]))
        lut = GetColorTransferFunction(arrays[0])
        lut.ApplyPreset("Jet", True)
        if arrays[1]:
            lut.VectorMode = "Component"
            lut.VectorComponent = comp
        lut.RescaleTransferFunction(vmin, vmax)
        try:
            lut.AutomaticRescaleRangeMode = "Never"
        except Exception:
            pass
        bar = GetScalarBar(lut, view)
        bar.Title = "axial velocity v%s (m/s)" % axis
        bar.ComponentTitle = ""
        bar.TitleColor = [0, 0, 0]
        bar.LabelColor = [0, 0, 0]
        bar.Visibility = 1
        if axis == "x":
            bar.Orientation = "Horizontal"
            bar.WindowLocation = "Lower Center"
        else:
            bar.WindowLocation = "Lower Right Corner"
        disp.SetScalarBarVisibility(view, True)
        st = step_of(f)
        txt = Text(Text=("t = %.4f s" % (st * dt)) if dt else ("step %d" % st))
        tdisp = Show(txt, view)
        tdisp.Color = [0, 0, 0]
        tdisp.FontSize = 14
        tdisp.WindowLocation = "Upper Left Corner"
        view.CameraPosition = [cx, cy, 10.0]
        view.CameraFocalPoint = [cx, cy, 0.0]
        view.CameraViewUp = [0, 1, 0]
        view.CameraParallelScale = pscale
        Render(view)
        png = os.path.join(out, "snapshot_%09d.png" % st)
        SaveScreenshot(png, view, ImageResolution=size)
        written.append(png)
        Delete(txt)
        Delete(g)
        Delete(r)
    print("render_snapshots: %d PNG in %s (axial velocity range %.4g .. %.4g m/s)"
          % (len(written), out, vmin, vmax))
    return 0


if __name__ == "__main__":
    rc = main(sys.argv[1:])
    sys.stdout.flush()
    sys.stderr.flush()
    # skip ParaView's finalisation: under Xvfb it can fail (GLXBadContext)
    # after all images are written and turn a good run into exit code 1
    os._exit(rc)
