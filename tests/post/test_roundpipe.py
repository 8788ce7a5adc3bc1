"""The 3-D round pipe's case writer (granularpost.roundpipe): the alpha
0.16 particle count, the O-grid's sizes, the seeded 3-D random insertion
(no overlap, inside the cylinder, the same for a seed and another for
another), the capacity check, and the files prepare writes."""
import math
import os
import re

from tests.post import _util
from granularpost import casecopy, parameters, roundpipe

BASE = {"nParticles": 400, "d": 2.8e-3, "pipeDiameter": 0.04, "pipeLength": 0.1,
        "nCellsAcross": 10, "nCellsAxial": 25, "insertion": "uniform", "seed": 0,
        "rhoP": 1123.0}


class TestRoundPipe(_util.TmpDirCase):
    def test_alpha_count(self):
        # 0.16 x 0.64 x pi (0.02)^2 x 1 / (pi 0.0028^3 / 6)
        self.assertEqual(roundpipe.particles_for_alpha(0.16), 11195)
        p = dict(BASE, pipeLength=1.0, nParticles=11200)
        self.assertAlmostEqual(roundpipe.alpha_of(p), 0.16, delta=1e-3)

    def test_ogrid(self):
        ni, nr, a, per, n = roundpipe.ogrid(dict(BASE))
        self.assertEqual((ni, nr), (4, 3))
        self.assertEqual(ni + 2 * nr, 10)
        self.assertEqual(per, 64)
        self.assertEqual(n, 64 * 25)
        self.assertAlmostEqual(a, 0.008, places=15)
        # cells of about 4 mm along the y and z axes
        self.assertAlmostEqual(2 * a / ni, 0.004, places=12)
        self.assertAlmostEqual((0.02 - a) / nr, 0.004, places=12)

    def _check_packing(self, p):
        pts = roundpipe.packing(p)
        self.assertEqual(len(pts), p["nParticles"])
        d, R = p["d"], 0.5 * p["pipeDiameter"]
        for x, y, z in pts:
            self.assertLessEqual(math.hypot(y, z), R - d / 2)
            self.assertGreaterEqual(x, d / 2 - 1e-15)
            self.assertLessEqual(x, p["pipeLength"] - d / 2 + 1e-15)
        # no two closer than a diameter
        cell = {}
        for i, q in enumerate(pts):
            cell.setdefault(tuple(int(c // d) for c in q), []).append(i)
        for (a, b, c), idx in cell.items():
            near = [j for da in (-1, 0, 1) for db in (-1, 0, 1) for dc in (-1, 0, 1)
                    for j in cell.get((a + da, b + db, c + dc), [])]
            for i in idx:
                for j in near:
                    if j > i:
                        self.assertGreaterEqual(math.dist(pts[i], pts[j]), d)
        return pts

    def test_packing(self):
        pts = self._check_packing(dict(BASE))
        # the uniform insertion reaches the wall and the inner block's corners
        rmax = max(math.hypot(y, z) for _, y, z in pts)
        self.assertGreater(rmax, 0.018)
        self.assertEqual(pts, roundpipe.packing(dict(BASE)))
        self.assertNotEqual(pts, roundpipe.packing(dict(BASE, seed=1)))
        col = self._check_packing(dict(BASE, insertion="inletBlock", pipeLength=0.5))
        x0, x1, rc, frac = roundpipe.packing_region(dict(BASE, insertion="inletBlock",
                                                         pipeLength=0.5))
        self.assertAlmostEqual(frac, roundpipe.PACK_FRACTION, places=12)
        self.assertLessEqual(max(x for x, _, _ in col), x1)

    def test_capacity_check(self):
        schema = roundpipe.schema_path(_util.ROOT)
        path = os.path.join(self.tmp, "caseParameters")
        with open(path, "w") as fh:
            fh.write("Ugas 14;\nnParticles 1000000;\n")
        _, errors = parameters.validate(path, schema)
        self.assertTrue(any("nParticles" in e and "more than fit" in e for e in errors), errors)
        with open(path, "w") as fh:
            fh.write("Ugas 14;\n")
        values, errors = parameters.validate(path, schema)
        self.assertEqual(errors, [])
        self.assertEqual(values["nParticles"], 11200)

    def test_prepare(self):
        case = os.path.join(self.tmp, "case")
        # the template's tracked files only (not what a run left in the tree)
        casecopy.copy_case(os.path.join(_util.ROOT, "tutorials", "pneumaticConveying",
                                        "pipe3D"), case)
        with open(os.path.join(case, "caseParameters"), "w") as fh:
            fh.write("Ugas 14;\nnParticles 300;\npipeLength 0.1;\nnCellsAxial 25;\n"
                     "insertion uniform;\nwallLambda 1;\n")
        p = roundpipe.prepare(case, schema=roundpipe.schema_path(_util.ROOT))
        par = open(os.path.join(case, "system", "parameters")).read()
        for k, v in (("nCellsInner", "4"), ("nCellsRadial", "3"), ("nCells", "1600")):
            self.assertRegex(par, r"\n%s\s+%s;" % (k, v))
        data = open(os.path.join(case, "DEM", "data.positions")).read()
        self.assertIn("300 atoms", data)
        scene = open(os.path.join(case, "DEM", "in.scene")).read()
        self.assertIn("mode cylinder point 0 0 0 axis 1 0 0 radius 0.02", scene)
        self.assertIn("vector -1 0 0", scene)
        u = open(os.path.join(case, "0", "U")).read()
        self.assertNotIn("frontAndBack", u)
        self.assertIn("inlet { type fixedValue; value uniform (14 0 0); }", u)
        self.assertEqual(p["inclination"], 90)


if __name__ == "__main__":
    import unittest
    unittest.main()
