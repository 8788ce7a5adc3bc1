"""The vibrated bed's case set-up (granularpost.vibratedcase) and its
family cross-checks (granularpost.parameters, family vibratedBed), and
the tutorial check's joining of the base record's run segments."""
import importlib.util
import math
import os
import shutil

from tests.post import _util

from granularpost import parameters, vibratedcase

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CASE = os.path.join(ROOT, "tutorials", "vibratedBed")


def load_check():
    spec = importlib.util.spec_from_file_location(
        "checkVibratedBed", os.path.join(CASE, "checkVibratedBed.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


class VibratedCase(_util.TmpDirCase):
    def case(self, **kv):
        c = os.path.join(self.tmp, "case")
        os.makedirs(os.path.join(c, "DEM"))
        os.makedirs(os.path.join(c, "system"))
        shutil.copy(os.path.join(CASE, "caseParameters.schema"), c)
        with open(os.path.join(CASE, "caseParameters")) as fh:
            lines = fh.read().split("\n")
        out = []
        for line in lines:
            k = line.split()[0] if line.split() else ""
            out.append("%s %s;" % (k, kv.pop(k)) if k in kv else line)
        out += ["%s %s;" % kv_ for kv_ in kv.items()]
        with open(os.path.join(c, "caseParameters"), "w") as fh:
            fh.write("\n".join(out) + "\n")
        return c

    def test_tutorial_parameters_valid(self):
        _, errors = parameters.validate(os.path.join(CASE, "caseParameters"),
                                        os.path.join(CASE, "caseParameters.schema"))
        self.assertEqual(errors, [])

    def test_packing_above_the_base_without_overlap(self):
        c = self.case(nParticles=300)
        p, _ = vibratedcase.prepare(c)
        pos = vibratedcase.positions(p)
        self.assertEqual(len(pos), 300)
        zlo = p["zBase0"] + p["baseAmplitude"]
        d = p["d"]
        for x, z in pos:
            self.assertGreaterEqual(z, zlo + d / 2 - 1e-12)
            self.assertTrue(d / 2 - 1e-12 <= x <= p["width"] - d / 2 + 1e-12)
        for i in range(len(pos)):
            for j in range(i):
                self.assertGreaterEqual(math.dist(pos[i], pos[j]), d)
        for f in ("DEM/in.params", "DEM/in.damping", "DEM/data.positions", "DEM/in.positions",
                  "DEM/base.stl", "system/parameters"):
            self.assertTrue(os.path.isfile(os.path.join(c, f)), f)
        self.assertEqual(vibratedcase.positions(p), pos)  # seeded: the same packing again

    def test_family_checks(self):
        c = self.case(zBase0=1e-3)
        _, errors = parameters.validate(os.path.join(c, "caseParameters"),
                                        os.path.join(c, "caseParameters.schema"))
        self.assertTrue(any("zBase0" in e for e in errors), errors)
        c2 = os.path.join(self.tmp, "c2")
        shutil.move(c, c2)
        c = self.case(thickness=2e-3, nParticles=100000)
        _, errors = parameters.validate(os.path.join(c, "caseParameters"),
                                        os.path.join(c, "caseParameters.schema"))
        self.assertTrue(any("thickness" in e for e in errors), errors)
        self.assertTrue(any("nParticles" in e for e in errors), errors)

    def test_base_segments_joined(self):
        chk = load_check()
        c = self.case()
        post = os.path.join(c, "DEM", "post")
        os.makedirs(post)
        dt = 1e-5
        # segment 1 from step 60000 to 80000 (killed after its write at
        # 70000), segment 2 resumed at 70000: its rows replace the first's
        with open(os.path.join(post, "base_60000.seg"), "w") as fh:
            fh.write("# time zBase\n" + "".join("%g %g\n" % (t / 100, 1.0) for t in range(61, 81)))
        with open(os.path.join(post, "base_70000.seg"), "w") as fh:
            fh.write("# time zBase\n" + "".join("%g %g\n" % (t / 100, 2.0) for t in range(71, 91)))
        t, z, n = chk.join_base(c, dt)
        self.assertEqual(n, 2)
        self.assertEqual(len(t), 30)
        self.assertEqual(list(z[:10]), [1.0] * 10)  # 0.61 .. 0.70 from the first
        self.assertEqual(list(z[10:]), [2.0] * 20)

    def test_base_law(self):
        chk = load_check()
        p = {"settleTime": 0.6, "zBase0": 4e-3, "baseAmplitude": 1.5e-3, "baseFrequency": 2.0}
        dt = 1e-5
        self.assertEqual(chk.base_model(p, 60000, dt), 4e-3)
        self.assertAlmostEqual(chk.base_model(p, 60000 + 12500, dt), 4e-3 + 1.5e-3, delta=1e-15)
