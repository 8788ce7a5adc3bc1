"""Regime classifier on synthetic particle fields built for each regime,
with the metric values checked against their construction."""
import math
import unittest

import numpy as np

from tests.post import _util  # noqa: F401
from granularpost import caseio, regime, synthetic as S


def geom_of(axis):
    return caseio.Geometry(dict(caseio.DEFAULT_PARAMETERS, pipeAxis=axis))


def frame(g, xa, xt, t=0.0):
    fr = S.make_frame(g, np.asarray(xa), np.asarray(xt), vaxial=1.0)
    fr.time = t
    return fr


def concat(*parts):
    return (np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts]))


def random_outside(g, n, seed, blocks):
    """n random particles outside the axial ranges of blocks."""
    xa, xt = S.random_uniform(4 * n, g, seed=seed)
    keep = np.ones(len(xa), bool)
    for a0, a1 in blocks:
        keep &= ~((xa > a0 - g.d) & (xa < a1 + g.d))
    return xa[keep][:n], xt[keep][:n]


class TestMetricsAndLabels(unittest.TestCase):
    def test_dispersed_vertical(self):
        g = geom_of("y")
        xa, xt = S.random_uniform(1000, g, seed=11)
        m = regime.frame_metrics(frame(g, xa, xt), g)
        self.assertEqual(regime.classify_metrics(m, False), "dispersed")
        # centroid offset of a uniform field: 0 within 4 sigma = 4 * 0.29 / sqrt(N)
        self.assertLess(abs(m["asymmetry"]), 4 * 0.289 / math.sqrt(1000))
        self.assertLess(m["axial_cv_excess"], 0.15)
        self.assertAlmostEqual(m["axial_cv_poisson"], math.sqrt(19 / 1000.0), places=12)
        self.assertLess(m["largest_fraction"], 0.02)
        self.assertLess(m["contact_fraction"], 0.3)
        vp = math.pi / 6 * g.d ** 3
        self.assertAlmostEqual(m["phi_mean"], 1000 * vp / g.slab_volume, places=12)

    def test_plug_vertical(self):
        # a close-packed block spanning the width, 0.1 m long, + 300 dispersed
        g = geom_of("y")
        block = S.hex_lattice(g, (0.40, 0.50), (0.0, g.W))
        xa, xt = concat(block, random_outside(g, 300, 12, [(0.40, 0.50)]))
        m = regime.frame_metrics(frame(g, xa, xt), g)
        self.assertEqual(regime.classify_metrics(m, False), "plug")
        self.assertGreater(m["largest_coverage"], 0.95)
        self.assertAlmostEqual(m["largest_length"], 0.10, delta=0.003)
        self.assertAlmostEqual(m["largest_fraction"], len(block[0]) / float(len(xa)),
                               delta=5.0 / len(xa))
        self.assertGreater(m["axial_cv_excess"], 1.0)
        self.assertGreater(m["contact_fraction"], m["largest_fraction"] - 1e-9)

    def test_plug_across_periodic_boundary(self):
        # the same block split by the periodic boundary (0.95 .. 1.05)
        g = geom_of("y")
        a, t = S.hex_lattice(g, (0.95, 1.05), (0.0, g.W))
        m = regime.frame_metrics(frame(g, np.mod(a, g.L), t), g)
        self.assertEqual(m["largest_size"], len(a))
        self.assertAlmostEqual(m["largest_length"], 0.10, delta=0.003)
        self.assertEqual(regime.classify_metrics(m, False), "plug")

    def test_transition_vertical(self):
        # dense strands on one wall (40 % of the width, 0.05 m long) that do not
        # span the pipe, in a dispersed background
        g = geom_of("y")
        blocks = [(0.1, 0.15), (0.35, 0.40), (0.6, 0.65), (0.85, 0.9)]
        parts = [S.hex_lattice(g, b, (0.0, 0.4 * g.W)) for b in blocks]
        xa, xt = concat(*(parts + [random_outside(g, 400, 13, blocks)]))
        m = regime.frame_metrics(frame(g, xa, xt), g)
        self.assertEqual(regime.classify_metrics(m, False), "transition")
        self.assertAlmostEqual(m["largest_coverage"], 0.4, delta=0.05)
        self.assertAlmostEqual(m["largest_length"], 0.05, delta=0.003)
        self.assertEqual(m["n_clusters_ge10"], 4)

    def test_homogeneous_horizontal(self):
        g = geom_of("x")
        xa, xt = S.random_uniform(1500, g, seed=14)
        m = regime.frame_metrics(frame(g, xa, xt), g)
        self.assertEqual(regime.classify_metrics(m, True), "homogeneous")
        self.assertLess(abs(m["asymmetry"]), 4 * 0.289 / math.sqrt(1500))

    def test_stratified_horizontal(self):
        # 3 close-packed rows on the bottom over the whole length:
        # asymmetry = 0.5 - h / (2 W) with h = d (1 + sqrt 3), coverage h / W,
        # one cluster as long as the pipe, uniform along the axis
        g = geom_of("x")
        xa, xt = S.hex_lattice(g, (0.0, g.L), (0.0, 0.008))
        m = regime.frame_metrics(frame(g, xa, xt), g)
        h = g.d * (1 + math.sqrt(3))
        self.assertEqual(regime.classify_metrics(m, True), "stratified")
        self.assertAlmostEqual(m["asymmetry"], 0.5 - h / (2 * g.W), delta=1e-3)
        self.assertAlmostEqual(m["largest_coverage"], h / g.W, delta=1e-6)
        self.assertAlmostEqual(m["largest_length"], g.L, delta=1e-3)  # lattice gap 0.4 mm
        self.assertEqual(m["largest_fraction"], 1.0)
        self.assertLess(m["axial_cv_excess"], 0.05)
        self.assertAlmostEqual(m["contact_fraction"], 1.0)
        self.assertGreater(m["coordination"], 4.0)  # 3 rows: interior 6, edge rows 4

    def test_dunes_horizontal(self):
        # 4 triangular heaps (base 0.12 m, height 0.02 m = W/2) every 0.25 m
        g = geom_of("x")
        parts = [S.heap(g, c, 0.12, 0.02) for c in (0.125, 0.375, 0.625, 0.875)]
        xa, xt = concat(*parts)
        m = regime.frame_metrics(frame(g, xa, xt), g)
        self.assertEqual(regime.classify_metrics(m, True), "moving dunes")
        self.assertAlmostEqual(m["largest_coverage"], 0.5, delta=0.05)
        self.assertAlmostEqual(m["largest_length"], 0.12, delta=0.006)
        self.assertEqual(m["n_clusters_ge10"], 4)
        self.assertAlmostEqual(m["largest_fraction"], 0.25, delta=0.01)
        # centroid of a triangle at a third of its height (lattice: +-10 %)
        self.assertAlmostEqual(m["asymmetry"], 0.5 - (0.02 / 3) / g.W, delta=0.03)
        self.assertGreater(m["axial_cv_excess"], 0.8)

    def test_slug_horizontal(self):
        g = geom_of("x")
        block = S.hex_lattice(g, (0.2, 0.32), (0.0, g.W))
        xa, xt = concat(block, random_outside(g, 200, 15, [(0.2, 0.32)]))
        m = regime.frame_metrics(frame(g, xa, xt), g)
        self.assertEqual(regime.classify_metrics(m, True), "slug")
        self.assertAlmostEqual(m["largest_length"], 0.12, delta=0.003)
        self.assertGreater(m["largest_coverage"], 0.95)

    def test_numpy_fallback_matches(self):
        # the pure-numpy neighbour search and components equal scipy's
        g = geom_of("y")
        block = S.hex_lattice(g, (0.95, 1.05), (0.0, 0.02))
        xa, xt = concat((np.mod(block[0], g.L), block[1]), random_outside(g, 300, 16, [(0.9, 1.0)]))
        fr = frame(g, xa, xt)
        m1 = regime.frame_metrics(fr, g)
        saved = regime._KDTree
        try:
            regime._KDTree = None
            m2 = regime.frame_metrics(fr, g)
        finally:
            regime._KDTree = saved
        for k in m1:
            self.assertAlmostEqual(m1[k], m2[k], places=12, msg=k)


class TestTimeAggregation(unittest.TestCase):
    def setUp(self):
        self.g = geom_of("y")
        g = self.g
        block = S.hex_lattice(g, (0.40, 0.50), (0.0, g.W))
        self.plug = concat(block, random_outside(g, 300, 21, [(0.4, 0.5)]))
        self.disp = S.random_uniform(800, g, seed=22)

    def test_majority(self):
        frames = [frame(self.g, *f, t=0.1 * k) for k, f in
                  enumerate([self.plug, self.plug, self.disp, self.plug])]
        res = regime.classify(frames, self.g)
        self.assertEqual(res["regime"], "plug")
        self.assertEqual(res["rule"], "majority")
        self.assertAlmostEqual(res["label_shares"]["plug"], 0.75)
        self.assertEqual(res["n_frames"], 4)
        self.assertEqual([f["label"] for f in res["frames"]],
                         ["plug", "plug", "dispersed", "plug"])

    def test_alternating_is_transition(self):
        frames = [frame(self.g, *f, t=0.1 * k) for k, f in
                  enumerate([self.plug, self.disp, self.plug, self.disp])]
        res = regime.classify(frames, self.g)
        self.assertEqual(res["regime"], "transition")
        self.assertAlmostEqual(res["label_shares"]["dispersed"], 0.5)

    def test_averaged_metrics(self):
        frames = [frame(self.g, *self.disp, t=0.0), frame(self.g, *self.disp, t=0.1)]
        res = regime.classify(frames, self.g)
        self.assertEqual(res["regime"], "dispersed")
        m = regime.frame_metrics(frames[0], self.g)
        self.assertAlmostEqual(res["averaged_metrics"]["asymmetry"], m["asymmetry"], places=12)
        self.assertAlmostEqual(res["metrics_std"]["asymmetry"], 0.0, places=12)


class TestRoundPipe(unittest.TestCase):
    """The round pipe's counterpart of the slab rules (regime.classify_round)."""

    R, L, r = 0.02, 1.0, 1.4e-3

    def test_disc_coverage_exact_cases(self):
        # one disc of the pipe's radius at the centre covers it all; a disc
        # of radius R/2 covers a quarter (to the lattice's resolution)
        self.assertEqual(regime.disc_coverage([[0.0, 0.0]], [self.R], self.R), 1.0)
        c = regime.disc_coverage([[0.0, 0.0]], [self.R / 2], self.R, n_grid=80)
        self.assertAlmostEqual(c, 0.25, delta=0.01)
        self.assertEqual(regime.disc_coverage(np.zeros((0, 2)), [], self.R), 0.0)

    def _plug(self, rng, n_plug=1200, n_dilute=200):
        # touching square layers of spheres over the whole section, each
        # layer shifted at random across it (as a packing's layers are not
        # in register), x from 0.3 m, plus a few dispersed particles
        d = 2 * self.r
        pts = []
        for x in np.arange(0.3, 0.45, 0.7 * d):  # layers 0.7 d apart: connected
            sy, sz = rng.uniform(0, d, 2)
            g = np.arange(-self.R - d, self.R + d, d)
            for y in g + sy:
                for z in g + sz:
                    if y * y + z * z <= (self.R - self.r) ** 2:
                        pts.append((x, y, z))
        pts = np.array(pts[:n_plug])
        rr = np.sqrt(rng.uniform(0, 1, n_dilute)) * (self.R - self.r)
        th = rng.uniform(0, 2 * np.pi, n_dilute)
        dil = np.column_stack([rng.uniform(0.5, 1.0, n_dilute), rr * np.cos(th), rr * np.sin(th)])
        pos = np.vstack([pts, dil])
        return pos, np.full(len(pos), self.r)

    def test_plug_and_dispersed(self):
        rng = np.random.default_rng(1)
        pos, rad = self._plug(rng)
        m = regime.round_frame_metrics(pos, rad, self.L, self.R)
        self.assertGreater(m["largest_coverage"], 0.8)
        self.assertGreater(m["largest_fraction"], 0.5)
        out = regime.classify_round([(0.0, pos, rad), (0.1, pos, rad)], self.L, self.R)
        self.assertEqual(out["regime"], "plug")
        # the same number of particles at random over the pipe, no contacts
        n = len(pos)
        rr = np.sqrt(rng.uniform(0, 1, n)) * (self.R - self.r)
        th = rng.uniform(0, 2 * np.pi, n)
        disp = np.column_stack([rng.uniform(0, self.L, n), rr * np.cos(th), rr * np.sin(th)])
        out = regime.classify_round([(0.0, disp, rad)], self.L, self.R)
        self.assertEqual(out["regime"], "dispersed")
        self.assertLess(out["averaged_metrics"]["largest_fraction"], 0.1)


if __name__ == "__main__":
    unittest.main()
