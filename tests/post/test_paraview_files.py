"""The files ParaView reads from a conveying case, without ParaView: 0/U
written with plain values (granularpost.pipecase) and the particle series
on the fluid's clock (granularpost.series)."""
import json
import os
import shutil

from tests.post import _util
from granularpost import casecopy, caseio, pipecase, series

PIPES = os.path.join(_util.ROOT, "tutorials", "pneumaticConveying")
SCHEMA = os.path.join(PIPES, "caseParameters.schema")


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as fh:
        fh.write(text)


class TestInitialFields(_util.TmpDirCase):
    def test_u_has_plain_values(self):
        # ParaView's reader stops at a $Ugas macro or an #include
        c = os.path.join(self.tmp, "vp")
        casecopy.copy_case(os.path.join(PIPES, "verticalPipe"), c)
        caseio.set_case_parameters(os.path.join(c, "caseParameters"), {"Ugas": 19})
        pipecase.prepare(c, schema=SCHEMA)
        with open(os.path.join(c, "0", "U")) as fh:
            u = fh.read()
        self.assertNotIn("$", u)
        self.assertNotIn("#include", u)
        self.assertIn("internalField uniform (19 0 0);", u)
        self.assertIn("inlet { type fixedValue; value uniform (19 0 0); }", u)
        self.assertTrue(os.path.isfile(os.path.join(PIPES, "verticalPipe", "case.foam")))


class TestSeries(_util.TmpDirCase):
    """dtFluid 5e-5, nDem 10 (DEM step 5e-6 s), settleTime 0.02 (4000 steps),
    writeInterval 0.0025 (500 steps)."""

    def make(self, steps, fluid_times, settle=0.02):
        c = os.path.join(self.tmp, "c")
        write(os.path.join(c, "caseParameters"),
              "settleTime %g;\ndtFluid 5e-5;\nnDem 10;\nwriteInterval 0.0025;\n" % settle)
        for s in steps:
            write(os.path.join(c, "DEM", "post", "vtk", "particles_%d.vtk" % s), "vtk")
            write(os.path.join(c, "DEM", "post", "vtk", "particles_boundingBox_%d.vtk" % s),
                  "box")
        for t in fluid_times:
            os.makedirs(os.path.join(c, t), exist_ok=True)
        return c

    def read(self, c, which):
        with open(os.path.join(c, which)) as fh:
            return json.load(fh)

    def test_fluid_clock_and_the_settling_apart(self):
        c = self.make(range(0, 6001, 500), ["0", "0.0025", "0.005", "0.0075", "0.01"])
        s = series.write(c, log=lambda m: None)
        main = self.read(c, series.MAIN)
        self.assertEqual(main["file-series-version"], "1.0")
        # each time equals the one parsed from the fluid's directory name
        self.assertEqual([f["time"] for f in main["files"]],
                         [float(t) for t in ("0.0025", "0.005", "0.0075", "0.01")])
        self.assertEqual([f["name"] for f in main["files"]],
                         ["vtk/particles_%d.vtk" % k for k in (4500, 5000, 5500, 6000)])
        settling = self.read(c, series.SETTLING)["files"]
        self.assertEqual(settling[0], {"name": "vtk/particles_0.vtk", "time": -0.02})
        self.assertEqual(settling[-1], {"name": "vtk/particles_4000.vtk", "time": 0.0})
        self.assertEqual(len(settling), 9)
        self.assertEqual(s["unmatched"], [])

    def test_unaligned_settling_and_frames_without_a_fluid_write(self):
        # settleTime 0.0213: 4260 DEM steps, not a multiple of 500; LIGGGHTS
        # dumps at 4260 + 500 k (negative k during settling)
        c = self.make([260, 760, 4260, 4760, 5260, 5760], ["0", "0.0025", "0.005"],
                      settle=0.0213)
        msgs = []
        s = series.write(c, log=msgs.append)
        self.assertEqual([e["time"] for e in s["main"]], [0.0025, 0.005])
        self.assertEqual([e["time"] for e in s["settling"]], [-0.02, -0.0175, 0.0])
        # the frame at 0.0075 has no fluid write (yet): left out, and said so
        self.assertEqual([e["time"] for e in s["unmatched"]], [0.0075])
        self.assertTrue(any("no fluid write yet" in m for m in msgs), msgs)

    def test_rebuilt_after_a_resume_and_idempotent(self):
        c = self.make([4000, 4500, 5000], ["0", "0.0025", "0.005"])
        series.write(c, log=lambda m: None)
        path = os.path.join(c, series.MAIN)
        before = os.stat(path).st_mtime_ns
        self.assertEqual(series.write(c, log=lambda m: None)["main"][-1]["time"], 0.005)
        self.assertEqual(os.stat(path).st_mtime_ns, before)  # not rewritten
        # the resumed segment's frames join the earlier ones
        for s, t in ((5500, "0.0075"), (6000, "0.01")):
            write(os.path.join(c, "DEM", "post", "vtk", "particles_%d.vtk" % s), "vtk")
            os.makedirs(os.path.join(c, t))
        series.write(c, log=lambda m: None)
        self.assertEqual([f["time"] for f in self.read(c, series.MAIN)["files"]],
                         [0.0025, 0.005, 0.0075, 0.01])
        self.assertFalse(os.path.exists(path + ".tmp"))

    def test_decomposed_case_and_no_frames(self):
        c = self.make([4000, 4500], [])
        os.makedirs(os.path.join(c, "processor0", "0.0025"))
        self.assertEqual([e["time"] for e in series.write(c, log=lambda m: None)["main"]],
                         [0.0025])
        e = os.path.join(self.tmp, "empty")
        write(os.path.join(e, "caseParameters"), "settleTime 0;\ndtFluid 5e-5;\nnDem 10;\n")
        series.write(e)
        self.assertFalse(os.path.exists(os.path.join(e, series.MAIN)))

    def test_missing_parameter_is_named(self):
        c = self.make([0], [])
        write(os.path.join(c, "caseParameters"), "dtFluid 5e-5;\nnDem 10;\n")
        with self.assertRaisesRegex(ValueError, "settleTime"):
            series.write(c)


if __name__ == "__main__":
    import unittest
    unittest.main()
