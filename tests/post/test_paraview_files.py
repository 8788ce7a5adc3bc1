"""The files ParaView reads from a conveying case, without ParaView: 0/
written from the templates 0.orig/ with the values expanded
(granularpost.initialfields), the run record over 0.orig/, and the
particle series on the fluid's clock (granularpost.series)."""
import json
import os
import shutil

from tests.post import _util
from granularpost import casecopy, caseio, initialfields, runrecord, series

PIPES = os.path.join(_util.ROOT, "tutorials", "pneumaticConveying")
SCHEMA = os.path.join(PIPES, "caseParameters.schema")


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as fh:
        fh.write(text)


class TestInitialFields(_util.TmpDirCase):
    def case(self, name="verticalPipe"):
        c = os.path.join(self.tmp, name)
        casecopy.copy_case(os.path.join(PIPES, name), c)
        return c

    def test_tutorials_keep_templates_and_case_foam(self):
        for name in ("verticalPipe", "horizontalPipe"):
            src = os.path.join(PIPES, name)
            self.assertTrue(os.path.isfile(os.path.join(src, "case.foam")), name)
            self.assertEqual(os.path.getsize(os.path.join(src, "case.foam")), 0)
            self.assertEqual(sorted(os.listdir(os.path.join(src, "0.orig"))),
                             ["U", "p", "voidfraction"])
            # the copy a test or sweep starts from: templates, no 0/
            c = self.case(name)
            self.assertFalse(os.path.exists(os.path.join(c, "0")), name)
            self.assertTrue(os.path.isfile(os.path.join(c, "case.foam")), name)

    def test_values_expanded(self):
        c = self.case()
        caseio.set_case_parameters(os.path.join(c, "caseParameters"), {"Ugas": 19})
        write(os.path.join(c, "constant", "inletVelocity"),
              "type fixedValue; value uniform (0 19 0);\n")
        self.assertEqual(initialfields.write_initial_fields(c, log=lambda m: None),
                         ["U", "p", "voidfraction"])
        with open(os.path.join(c, "0", "U")) as fh:
            u = fh.read()
        self.assertIn("internalField uniform (0 19 0);", u)
        self.assertIn("inlet { type fixedValue; value uniform (0 19 0); }", u)
        for bad in ("$", "#include", "nParticles"):
            self.assertNotIn(bad, u.split("\n", 1)[1])  # past the header comment
        self.assertTrue(u.startswith("// generated from 0.orig/U"))
        with open(os.path.join(c, "0", "p")) as fh:
            self.assertIn("internalField uniform 0;", fh.read())

    def test_multi_line_include_and_rerun_changes_nothing(self):
        c = self.case("horizontalPipe")
        table = "type uniformFixedValue;\nuniformValue table\n(\n    (0 (20 0 0))\n);\n" \
                "value uniform (20 0 0);\n"
        write(os.path.join(c, "constant", "inletVelocity"), table)
        initialfields.write_initial_fields(c, log=lambda m: None)
        path = os.path.join(c, "0", "U")
        with open(path) as fh:
            u = fh.read()
        self.assertIn("internalField uniform (20 0 0);", u)
        self.assertIn("        uniformValue table\n        (\n            (0 (20 0 0))\n", u)
        before = os.stat(path).st_mtime_ns
        self.assertEqual(initialfields.write_initial_fields(c, log=lambda m: None), [])
        self.assertEqual(os.stat(path).st_mtime_ns, before)

    def test_unknown_macro_and_unsupported_directive_are_named(self):
        c = self.case()
        write(os.path.join(c, "constant", "inletVelocity"), "type fixedValue; value $Unone;\n")
        with self.assertRaisesRegex(initialfields.ExpansionError,
                                    r"constant/inletVelocity:1: \$Unone is not set"):
            initialfields.write_initial_fields(c, log=lambda m: None)
        write(os.path.join(c, "constant", "inletVelocity"), "type fixedValue;\n")
        write(os.path.join(c, "0.orig", "p"), "internalField #calc \"1+1\";\n")
        with self.assertRaisesRegex(initialfields.ExpansionError, r"0.orig/p:1: #calc"):
            initialfields.write_initial_fields(c, log=lambda m: None)

    def test_case_without_templates_is_left_alone(self):
        c = os.path.join(self.tmp, "plain")
        write(os.path.join(c, "0", "U"), "internalField uniform (0 0 0);\n")
        self.assertEqual(initialfields.write_initial_fields(c), [])
        with open(os.path.join(c, "0", "U")) as fh:
            self.assertEqual(fh.read(), "internalField uniform (0 0 0);\n")

    def test_run_record_follows_the_templates(self):
        c = self.case()
        msgs = []
        self.assertEqual(runrecord.prepare(c, SCHEMA, 1.0, 5e-5, log=msgs.append)[0], "fresh")
        self.assertTrue(os.path.isfile(os.path.join(c, "runRecord", "files", "0.orig", "U")))
        write(os.path.join(c, "constant", "inletVelocity"), "type fixedValue; value uniform (0 14 0);\n")
        initialfields.write_initial_fields(c, log=lambda m: None)
        # a written time holds every field of the templates (0/ may be gone)
        shutil.rmtree(os.path.join(c, "0"))
        self.assertEqual(runrecord._fields(c), ["U", "p", "phi", "voidfraction"])
        d = os.path.join(c, "0.5")
        os.makedirs(os.path.join(d, "uniform"))
        write(os.path.join(d, "uniform", "time"), "x\n")
        for f in ("U", "p", "phi", "voidfraction"):
            write(os.path.join(d, f), "x\n" + runrecord.TRAILER.decode() + "\n")
        write(os.path.join(c, "DEM", "restart", "liggghts.restart.0.5"), "binary")
        runrecord._append_segment_line(c, "start 0 now")
        runrecord._append_segment_line(c, "end 0.5 10000 stopped")
        # the written 0/ is no input of its own: resuming is allowed
        initialfields.write_initial_fields(c, log=lambda m: None)
        self.assertEqual(runrecord.prepare(c, SCHEMA, 1.0, 5e-5, log=msgs.append),
                         ("resume", 0.5), msgs)
        # an edited template is refused and named
        with open(os.path.join(c, "0.orig", "voidfraction")) as fh:
            txt = fh.read()
        write(os.path.join(c, "0.orig", "voidfraction"),
              txt.replace("internalField uniform 1;", "internalField uniform 0.9;"))
        self.assertEqual(runrecord.prepare(c, SCHEMA, 1.0, 5e-5, log=msgs.append)[0], "refuse")
        self.assertTrue(any("0.orig/voidfraction changed" in m for m in msgs), msgs)

    def test_plain_copy_leaves_the_written_0_out(self):
        src = os.path.join(self.tmp, "unpacked")
        shutil.copytree(os.path.join(PIPES, "verticalPipe"), src,
                        ignore=shutil.ignore_patterns("[1-9]*", "0.[0-9]*", "log.*", "DEM"))
        write(os.path.join(src, "0", "U"), "written\n")
        dst = os.path.join(self.tmp, "copy")
        self.assertEqual(casecopy.copy_case(src, dst), "cleaned")
        self.assertFalse(os.path.exists(os.path.join(dst, "0")))
        self.assertTrue(os.path.isfile(os.path.join(dst, "0.orig", "U")))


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
