"""The conveying start-up files without running (granularpost.pipecase,
issue 19): the seeded random insertion (no overlap, inside the pipe,
another seed another packing, the same seed the same one), the settling
floor only for insertion inletBlock, and the damping switch (dampingMode
perPair from restitution per contact pair, single one eta for every pair)
written to DEM/in.damping with the line the DEM log prints."""
import math
import os
import re

from tests.post import _util
from granularpost import casecopy, caseio, parameters, pipecase, restitution

PIPES = os.path.join(_util.ROOT, "tutorials", "pneumaticConveying")
SCHEMA = os.path.join(PIPES, "caseParameters.schema")


def positions(case):
    # DEM/data.positions: id type diameter density x y z after "Atoms"
    with open(os.path.join(case, "DEM", "data.positions")) as fh:
        lines = fh.read().split("\n")
    rows = lines[lines.index("Atoms") + 1:]
    return [tuple(map(float, l.split()[4:7])) for l in rows if l.strip()]


class TestStartup(_util.TmpDirCase):
    def case(self, name, tutorial="verticalPipe", **edits):
        c = os.path.join(self.tmp, name)
        casecopy.copy_case(os.path.join(PIPES, tutorial), c)
        if edits:
            caseio.set_case_parameters(os.path.join(c, "caseParameters"), edits)
        return c, pipecase.prepare(c, schema=SCHEMA)

    def test_random_insertion(self):
        for tut in ("verticalPipe", "horizontalPipe"):
            c, p = self.case("a" + tut, tut)
            pos = positions(c)
            d, L, W = p["d"], p["pipeLength"], p["pipeWidth"]
            self.assertEqual(len(pos), p["nParticles"])
            dmin = min(math.hypot(a[0] - b[0], a[1] - b[1])
                       for i, a in enumerate(pos) for b in pos[i + 1:])
            self.assertGreaterEqual(dmin, 1.01 * d * (1 - 1e-9), tut)   # no overlap
            self.assertTrue(all(d / 2 <= x <= L - d / 2 and d / 2 <= y <= W - d / 2
                                and abs(z - d / 2) < 1e-12 for x, y, z in pos), tut)
            c1, _ = self.case("b" + tut, tut, seed=1)
            c0, _ = self.case("c" + tut, tut)
            self.assertEqual(positions(c0), pos)           # same seed, same packing
            self.assertNotEqual(positions(c1), pos)        # another seed, another
        # inletBlock: a block at the inlet end (the floor's); bottomBed along the pipe
        vx = [x for x, _, _ in positions(os.path.join(self.tmp, "averticalPipe"))]
        hy = [y for _, y, _ in positions(os.path.join(self.tmp, "ahorizontalPipe"))]
        self.assertLess(max(vx), 0.45)
        self.assertLess(max(hy), 0.02)

    def test_floor_only_for_inlet_block(self):
        for tut, floor in (("verticalPipe", 1), ("horizontalPipe", 0), ("inclinedPipe", 0)):
            c, _ = self.case(tut, tut)
            with open(os.path.join(c, "DEM", "in.scene")) as fh:
                self.assertIn("variable settleFloor equal %d\n" % floor, fh.read(), tut)

    def test_capacity(self):
        p = dict(d=2.8e-3, pipeLength=1.0, pipeWidth=0.04, nParticles=2711, seed=3,
                 insertion="inletBlock")
        self.assertEqual(parameters.conveying_capacity(p), 2711)
        self.assertEqual(len(pipecase.packing(p)), 2711)   # the capacity is placed

    def damping(self, case):
        with open(os.path.join(case, "DEM", "in.damping")) as fh:
            txt = fh.read()
        eta = {k: float(v) for k, v in re.findall(r"^variable (eta\w+) equal (\S+)$", txt, re.M)}
        return eta, txt

    def test_damping_modes(self):
        c, p = self.case("perPair")
        self.assertEqual(p["restitution"], 0.1)            # the SPEC 7 base
        self.assertEqual(p["dampingMode"], "perPair")
        eta, txt = self.damping(c)
        m = restitution.sphere_mass(p["d"], p["rhoP"])
        self.assertAlmostEqual(eta["etaPP"], restitution.eta_from_e(0.1, m / 2, p["kn"]), 15)
        self.assertAlmostEqual(eta["etaPW"], restitution.eta_from_e(0.1, m, p["kn"]), 15)
        self.assertIn('print "damping: dampingMode perPair: restitution 0.1', txt)
        c, _ = self.case("single", dampingMode="single")
        eta, txt = self.damping(c)
        self.assertEqual((eta["etaPP"], eta["etaPW"]), (0.35, 0.35))
        self.assertIn('print "damping: dampingMode single: one damping 0.35 N s/m', txt)
        c, _ = self.case("single2", dampingMode="single", damping=0.02)
        self.assertEqual(self.damping(c)[0], {"etaPP": 0.02, "etaPW": 0.02})


if __name__ == "__main__":
    import unittest
    unittest.main()

    def dem_variable(self, case, name):
        with open(os.path.join(case, "DEM", "in.params")) as fh:
            return float(re.search(r"^variable %s equal (\S+)$" % name, fh.read(), re.M).group(1))

    def test_friction_of_each_pair(self):
        # SPEC 7: one friction for both pairs; frictionWall splits them
        c, _ = self.case("same", friction=0.5)
        self.assertEqual(self.dem_variable(c, "frictionWall"), 0.5)
        c, _ = self.case("split", friction=0.8, frictionWall=0.3)
        self.assertEqual((self.dem_variable(c, "friction"), self.dem_variable(c, "frictionWall")),
                         (0.8, 0.3))
        with open(os.path.join(c, "DEM", "in.liggghts")) as fh:
            self.assertIn("coefficientFriction peratomtypepair 2 ${friction} ${frictionWall} "
                          "${frictionWall} ${frictionWall}", fh.read())

    def inlet_table(self, case):
        with open(os.path.join(case, "0", "U")) as fh:
            txt = fh.read()
        inlet = txt[txt.index("inlet"):]
        return [(float(t), float(u)) for t, u in
                re.findall(r"\(([-0-9.e]+) \(([-0-9.e]+) 0 0\)\)", inlet)]

    def test_one_way_paths(self):
        # SPEC 7 A: two runs, 14 -> 18 and 18 -> 14, one 0.5 m/s step a
        # second from rampStart (DEM clock; the fluid's starts after the 0.5 s
        # of settling), the end velocity kept
        for u0, u1 in ((14, 18), (18, 14)):
            c, _ = self.case("path%d" % u0, Ugas=u0, rampStart=3.5, rampEnd=u1, endTime=12)
            tab = self.inlet_table(c)
            sign = 1 if u1 > u0 else -1
            self.assertEqual(tab[0], (0.0, u0))
            steps = [u for t, u in tab[1:] if abs(t - round(t)) < 1e-9]
            self.assertEqual(steps, [u0 + sign * 0.5 * k for k in range(1, 9)])
            self.assertEqual([t for t, u in tab[1:] if abs(t - round(t)) < 1e-9],
                             [float(k) for k in range(4, 12)])
            self.assertEqual(tab[-1][1], u1)

    def test_ramp_keys_refused(self):
        for edits, words in (({"rampStart": 3.5, "rampEnd": 18, "rampTop": 18},
                              "give one"),
                             ({"rampStart": 3.5, "rampEnd": 14}, "no step"),
                             ({"rampStart": 3.5, "rampEnd": 15.2}, "whole number"),
                             ({"rampEnd": 18}, "without rampStart")):
            c = os.path.join(self.tmp, "bad")
            casecopy.copy_case(os.path.join(PIPES, "verticalPipe"), c)
            caseio.set_case_parameters(os.path.join(c, "caseParameters"), edits)
            _, err = parameters.validate(os.path.join(c, "caseParameters"), SCHEMA)
            self.assertTrue(any(words in e and "caseParameters" in e for e in err), (edits, err))
            import shutil
            shutil.rmtree(c)
