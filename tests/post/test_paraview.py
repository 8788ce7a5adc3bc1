"""ParaView as a user opens a conveying case: a tiny real vertical-pipe run
(0.01 s of settling, 0.005 s of gas flow, then resumed to 0.0075 s), opened
with pvpython the way the README says (case.foam and
DEM/post/particles.vtk.series together, ParaView's defaults). Asserts that
the animation steps together (at every animation time the particles and
the fluid show that same time), that the particle frames carry id, type,
radius, mass, velocity and force, that the resumed run's series lists
both segments' frames and rewrites nothing when rebuilt, that ParaView
reads time 0 of the fluid (0/ written from 0.orig/ with its values
expanded), and that render.sh draws the particles over the gas void
fraction at each fluid write. About 40 s. Skipped when pvpython, Xvfb or
the built solver are missing."""
import json
import os
import shutil
import subprocess
import unittest

from tests.post import _util
from granularpost import caseio, casecopy, series

HAVE_PV = all(shutil.which(p) for p in ("pvpython", "pvbatch", "Xvfb"))
SOLVER = os.path.join(_util.ROOT, "platforms", "bin", "voidFractionPimpleFoam")
VERTICAL = os.path.join(_util.ROOT, "tutorials", "pneumaticConveying", "verticalPipe")
SETTLE, WRITE, END1, END2 = 0.01, 0.0025, 0.005, 0.0075

# run by pvpython: what ParaView shows at each step of the animation
PROBE = r'''
import json, sys
from paraview.simple import (GetAnimationScene, GetTimeKeeper, OpenDataFile, OpenFOAMReader,
                             ReloadFiles)
from paraview import servermanager as sm
from vtk.numpy_interface import dataset_adapter as dsa
case = sys.argv[1]
fluid = OpenFOAMReader(FileName=case + "/case.foam")       # ParaView's defaults
parts = OpenDataFile(case + "/DEM/post/particles.vtk.series")
scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
out = {"fluid": list(fluid.TimestepValues), "particles": list(parts.TimestepValues),
       "reader": parts.GetXMLName(), "frames": [],
       "animation": list(GetTimeKeeper().TimestepValues)}
for t in out["animation"]:
    scene.AnimationTime = t
    fluid.UpdatePipeline(t)
    parts.UpdatePipeline(t)
    pd = parts.PointData
    out["frames"].append({
        "t": t, "fluid": fluid.GetDataInformation().DataInformation.GetTime(),
        "particles": parts.GetDataInformation().DataInformation.GetTime(),
        "n": parts.GetDataInformation().GetNumberOfPoints(),
        "arrays": {k: pd[k].GetNumberOfComponents() for k in pd.keys()},
        "radius": list(pd["radius"].GetRange(0)),
        "f_norm": list(pd["f"].GetRange(-1))})
out["settling"] = list(OpenDataFile(case + "/DEM/post/settling.vtk.series").TimestepValues)
# time 0 of the fluid (0/, the initial fields), as a user who unticks Skip Zero Time sees it
fluid.SkipZeroTime = 0
ReloadFiles(fluid)
fluid.MeshRegions = ["internalMesh"]
fluid.CellArrays = ["U", "voidfraction"]
fluid.UpdatePipeline(0.0)
b = dsa.WrapDataObject(sm.Fetch(fluid)).CellData
out["zero"] = {"times": list(fluid.TimestepValues),
               "U_min": [float(x) for x in b["U"].Arrays[0].min(axis=0)],
               "U_max": [float(x) for x in b["U"].Arrays[0].max(axis=0)],
               "eps": [float(b["voidfraction"].Arrays[0].min()),
                       float(b["voidfraction"].Arrays[0].max())]}
print("PROBE " + json.dumps(out))
'''


@unittest.skipUnless(HAVE_PV, "pvpython, pvbatch and Xvfb needed")
@unittest.skipUnless(os.path.exists(SOLVER), "build the suite first (./Allwmake)")
class TestParaViewCase(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        import tempfile
        cls.tmp = tempfile.mkdtemp(prefix="gfpv_")
        cls.case = os.path.join(cls.tmp, "vp")
        casecopy.copy_case(VERTICAL, cls.case)
        cls.par = os.path.join(cls.case, "caseParameters")
        caseio.set_case_parameters(cls.par, {"settleTime": SETTLE, "endTime": END1,
                                             "writeInterval": WRITE})
        cls.log1 = cls.allrun()
        with open(os.path.join(cls.case, series.MAIN)) as fh:
            cls.series1 = json.load(fh)
        # extend the run: the second segment resumes from the write at END1
        caseio.set_case_parameters(cls.par, {"endTime": END2})
        cls.log2 = cls.allrun()

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    @classmethod
    def allrun(cls):
        env = dict(os.environ, GF_ROOT=_util.ROOT, GF_RENDER="0")
        r = subprocess.run(["bash", "./Allrun"], cwd=cls.case, capture_output=True, text=True,
                           env=env, timeout=300)
        return r.returncode, r.stdout + r.stderr

    def probe(self):
        script = os.path.join(self.tmp, "probe.py")
        with open(script, "w") as fh:
            fh.write(PROBE)
        env = dict(os.environ)
        env.pop("DISPLAY", None)
        r = subprocess.run(["pvpython", script, self.case], capture_output=True, text=True,
                           timeout=120, env=env)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        line = [l for l in r.stdout.split("\n") if l.startswith("PROBE ")]
        self.assertTrue(line, r.stdout + r.stderr)
        return json.loads(line[0][6:]), r.stderr

    def test_runs_pass_and_resume(self):
        for rc, log in (self.log1, self.log2):
            self.assertEqual(rc, 0, log[-3000:])
            self.assertIn("PASS", log)
        self.assertIn("resuming from t = %g" % END1, self.log2[1])

    def test_animation_steps_together(self):
        out, err = self.probe()
        writes = [round(WRITE * k, 12) for k in range(1, int(round(END2 / WRITE)) + 1)]
        self.assertEqual(out["reader"], "LegacyVTKFileReader")
        self.assertEqual(out["fluid"], writes)
        self.assertEqual(out["particles"], writes)
        # the animation's steps: those of case.foam and the particles together
        self.assertEqual(out["animation"], writes)
        self.assertEqual(len(out["frames"]), len(writes))
        n = caseio.read_case_parameters(self.par)["nParticles"]
        d = caseio.read_case_parameters(self.par)["d"]
        for fr in out["frames"]:
            # at each frame the particles' time equals the fluid's
            self.assertEqual(fr["particles"], fr["t"], fr)
            self.assertEqual(fr["fluid"], fr["t"], fr)
            self.assertEqual(fr["n"], n)
            for name, comps in (("id", 1), ("type", 1), ("radius", 1), ("mass", 1), ("v", 3),
                                ("f", 3)):
                self.assertEqual(fr["arrays"].get(name), comps, (name, fr["arrays"]))
            self.assertAlmostEqual(fr["radius"][0], d / 2, places=12)
            self.assertGreater(fr["f_norm"][1], 0.0)  # gravity and drag at least
        # the settling frames: on the fluid's clock, -settleTime .. 0
        self.assertAlmostEqual(out["settling"][0], -SETTLE, places=12)
        self.assertEqual(out["settling"][-1], 0.0)
        self.assertTrue(all(t <= 0 for t in out["settling"]))
        # time 0 of the fluid: 0/U with plain values (ParaView stopped at a
        # $Ugas macro: "Expected number, '(' or ')', found Ugas")
        self.assertEqual(out["zero"]["times"][0], 0.0)
        ugas = caseio.read_case_parameters(self.par)["Ugas"]
        # (x along the pipe)
        self.assertEqual(out["zero"]["U_min"], [ugas, 0.0, 0.0])
        self.assertEqual(out["zero"]["U_max"], [ugas, 0.0, 0.0])
        self.assertEqual(out["zero"]["eps"], [1.0, 1.0])
        self.assertNotIn("ERR|", err)

    def test_series_lists_both_segments_on_the_fluid_clock(self):
        with open(os.path.join(self.case, series.MAIN)) as fh:
            s2 = json.load(fh)
        self.assertEqual(s2["file-series-version"], "1.0")
        dt = 5e-5 / 10
        n_settle = int(round(SETTLE / dt))
        self.assertEqual([f["time"] for f in self.series1["files"]], [0.0025, 0.005])
        self.assertEqual([f["time"] for f in s2["files"]], [0.0025, 0.005, 0.0075])
        for f in s2["files"]:
            step = int(f["name"].split("_")[1].split(".")[0])
            self.assertEqual(f["name"], "vtk/particles_%d.vtk" % step)
            self.assertAlmostEqual(f["time"], (step - n_settle) * dt, places=12)
            self.assertTrue(os.path.isfile(os.path.join(self.case, "DEM", "post", f["name"])))
        # rebuilding changes nothing (the file is not even rewritten)
        path = os.path.join(self.case, series.MAIN)
        before = os.stat(path).st_mtime_ns
        s = series.write(self.case, log=lambda m: None)
        self.assertEqual([e["time"] for e in s["main"]], [0.0025, 0.005, 0.0075])
        self.assertEqual(os.stat(path).st_mtime_ns, before)

    def test_render_draws_particles_over_the_gas(self):
        out = os.path.join(self.tmp, "snap")
        env = dict(os.environ)
        env.pop("DISPLAY", None)  # render.sh starts its own Xvfb
        r = subprocess.run(["bash", os.path.join(_util.TOOLS, "render.sh"), self.case, out,
                            "--size", "1200"], capture_output=True, text=True, timeout=300,
                           env=env)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("render_scene:", r.stdout)
        dt = 5e-5 / 10
        n_settle = int(round(SETTLE / dt))
        steps = [n_settle + int(round(k * WRITE / dt)) for k in (1, 2, 3)]
        pngs = sorted(f for f in os.listdir(out) if f.startswith("snapshot_"))
        self.assertEqual(pngs, ["snapshot_%09d.png" % s for s in steps])
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.image as mpimg
        import numpy as np
        img = mpimg.imread(os.path.join(out, pngs[-1]))[:, :, :3]
        # the pipe case lies along x: 1200 px long, the colour bars below it
        self.assertEqual(img.shape[1], 1200)
        pipe = img[: 40 + int(1200 * 0.04 / 1.04) + 16, :]
        grey = (np.ptp(pipe, axis=2) < 0.03) & (pipe.mean(axis=2) > 0.2) & \
            (pipe.mean(axis=2) < 0.9)
        colour = np.ptp(pipe, axis=2) > 0.3
        self.assertGreater(grey.sum(), 200)    # the gas void fraction around the bed
        self.assertGreater(colour.sum(), 500)  # the particles
        self.assertTrue(os.path.getsize(os.path.join(out, "contact_sheet.png")) > 10000)


if __name__ == "__main__":
    unittest.main()
