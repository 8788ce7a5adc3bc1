"""The continuity bound on Q* (granularpost.continuity): the bound, the
pipe's solid fraction, the solids' flux through the periodic plane, the
per-frame local bound and the flags, on synthetic frames with known
answers; and the bound in a post-processed case's metrics.json and
headline."""
import json
import math
import os

import numpy as np

from tests.post import _util
from granularpost import caseio, continuity as C, headline, metrics, pipeline, profiles
from granularpost import synthetic as S

PARAMS = {"inclination": 90, "pipeLength": 1.0, "pipeWidth": 0.04, "d": 2.0e-3,
          "rhoP": 1000.0}
VP = math.pi / 6 * 2.0e-3 ** 3
A = 0.04 * 2.0e-3  # cross-section of the slab, W d


def geom():
    return caseio.Geometry(dict(PARAMS))


def frame(g, xa, v, step=0, time=None):
    xa = np.asarray(xa, float)
    xt = np.linspace(0.002, 0.038, len(xa)) if len(xa) > 1 else np.array([0.02])
    fr = S.make_frame(g, xa, xt, vaxial=v, step=step)
    fr.time = time
    return fr


class TestBound(_util.TmpDirCase):
    def test_bound_values(self):
        self.assertAlmostEqual(C.bound(0.2), 1.25, places=15)
        self.assertAlmostEqual(C.bound(0.0), 1.0, places=15)
        np.testing.assert_allclose(C.bound(np.array([0.5, 0.75])), [2.0, 4.0], rtol=1e-15)
        self.assertTrue(math.isinf(C.bound(1.0)))

    def test_solid_fraction(self):
        g = geom()
        fr = frame(g, np.linspace(0.1, 0.9, 400), 1.0)
        # 400 spheres of 2 mm in a 1 m x 0.04 m x 2 mm slab
        self.assertAlmostEqual(C.solid_fraction(fr, g), 400 * VP / (1.0 * A), places=13)

    def test_plane_flux_counts_the_slab_around_the_periodic_plane(self):
        g = geom()
        h = 0.1
        r = 1.0e-3
        # inside the slab on either side of the plane (x = 0.01 and x = L - 0.02,
        # wrapped), a sphere straddling the plane itself, one outside (0.5),
        # one centred on the slab's edge (half inside)
        xa = [0.01, 0.98, 0.0002, 0.5, 0.05]
        v = np.array([2.0, 3.0, 4.0, 100.0, 10.0])
        fr = frame(g, xa, v)
        expect = (VP * (2.0 + 3.0 + 4.0) + 0.5 * VP * 10.0) / (h * A)
        self.assertAlmostEqual(C.plane_flux(fr, g, h) / expect, 1.0, places=12)
        # the slice volumes sum to the sphere's volume
        vol = profiles.sphere_slice_volume(np.array([0.0]), np.array([r]), -1.0, 1.0)
        self.assertAlmostEqual(vol[0] / VP, 1.0, places=12)

    def test_uniform_suspension_local_bound(self):
        # particles spread uniformly moving at v: s0 = phi v, so the local
        # bound 1 + phi v/U; v/U = 1/(1 - phi) is exactly on both bounds
        g = geom()
        n = 2000
        xa = (np.arange(n) + 0.5) / n
        phi = n * VP / A
        u = 10.0
        v = u / (1 - phi)
        fr = frame(g, xa, v, time=1.0)
        ser = C.series([fr], g, [v / u], [u], h=0.1)
        self.assertAlmostEqual(ser["phi"][0], phi, places=13)
        self.assertAlmostEqual(ser["s0"][0] / (phi * v), 1.0, places=9)
        self.assertAlmostEqual(ser["bound_local"][0], 1 + phi * v / u, places=9)
        self.assertAlmostEqual(ser["bound_local"][0], C.bound(phi), places=9)

    def test_series_and_check_flag_the_frames_above(self):
        g = geom()
        u = 10.0
        n = 1000
        xa = (np.arange(n) + 0.5) / n
        phi = n * VP / A      # 0.0785
        frames, qs = [], []
        # frames 0-9: every particle at 8 m/s (Q* 0.8, below both bounds);
        # frame 10: the pipe at 13 m/s but the particles in the slab at 0
        # (s0 = 0, local bound 1: Q* = 1.17, above it)
        for k in range(11):
            vel = np.full(n, 8.0)
            if k == 10:
                vel[:] = 13.0
                # (every sphere reaching into the slab)
                slab = (xa < 0.0515) | (xa > 0.9485)
                vel[slab] = 0.0
            frames.append(frame(g, xa, vel, step=k, time=0.1 * k))
            qs.append(float(np.mean(vel)) / u)
        ser = C.series(frames, g, qs, np.full(11, u), h=0.1)
        np.testing.assert_array_equal(ser["above_local"], [False] * 10 + [True])
        self.assertAlmostEqual(ser["bound_local"][10], 1.0, places=12)
        c = C.check(ser, t_start=0.0)
        self.assertEqual(c["frames"], 11)
        self.assertEqual(c["frames_above_local"], 1)
        self.assertTrue(c["above_local"])
        self.assertAlmostEqual(c["times_above_local"][0], 1.0, places=12)
        self.assertAlmostEqual(c["max_excess_local"], qs[10] - 1.0, places=12)
        # global: the mean Q* of the frames against 1/(1 - phi)
        self.assertAlmostEqual(c["phi"], phi, places=12)
        self.assertAlmostEqual(c["bound"], 1 / (1 - phi), places=12)
        self.assertAlmostEqual(c["Qstar"], float(np.mean(qs)), places=12)
        self.assertFalse(c["above"])
        # a given steady mean above the bound is flagged, with its SE margin
        c2 = C.check(ser, qstar_mean=1.2, qstar_se=0.01, index=5, t_start=0.0)
        self.assertTrue(c2["above"])
        self.assertAlmostEqual(c2["margin"], 1 / (1 - phi) - 1.2, places=12)
        self.assertAlmostEqual(c2["margin_se"], (1 / (1 - phi) - 1.2) / 0.01, places=9)
        text = "\n".join(C.lines(c2))
        self.assertIn("ABOVE CONTINUITY BOUND: Q* = 1.2", text)
        self.assertIn("ABOVE CONTINUITY BOUND (local", text)
        # only the local line when the mean is within
        text = "\n".join(C.lines(c))
        self.assertEqual(text.count("ABOVE CONTINUITY BOUND"), 1)
        self.assertIn("continuity bound Q* <= 1/(1 - phi) = %.4g" % (1 / (1 - phi)), text)
        # frames before the gas start are not judged
        c3 = C.check(ser, t_start=0.05)
        self.assertEqual(c3["frames"], 10)

    def test_within_both_bounds_prints_no_flag(self):
        g = geom()
        n = 1000
        xa = (np.arange(n) + 0.5) / n
        frames = [frame(g, xa, 9.0, step=k, time=0.1 * k) for k in range(12)]
        ser = C.series(frames, g, np.full(12, 0.9), np.full(12, 10.0))
        c = C.check(ser, t_start=0.0)
        self.assertFalse(c["above"] or c["above_local"])
        self.assertNotIn("ABOVE", "\n".join(C.lines(c)))


class TestPostprocessed(_util.TmpDirCase):
    def make(self, v):
        g = geom()
        params = dict(PARAMS, Ugas=10.0, settleTime=0.0, rhoF=1.205, nParticles=1000)
        n = 1000
        xa = (np.arange(n) + 0.5) / n
        xt = np.linspace(0.002, 0.038, n)
        frames = [S.make_frame(g, xa, xt, vaxial=v, step=100 * k) for k in range(30)]
        case = os.path.join(self.tmp, "case_v%g" % v)
        S.write_case(case, params, frames, dt=1e-4)
        pipeline.postprocess(case, log=lambda *a: None)
        return case, n * VP / A

    def test_metrics_and_headline_flag_a_rate_above_the_bound(self):
        # Q* = 1.2 against 1/(1 - 0.0785) = 1.085: above
        case, phi = self.make(12.0)
        _, m = metrics.read(case)
        self.assertAlmostEqual(m["phiPipe"]["value"], phi, places=8)
        self.assertAlmostEqual(m["QstarBound"]["value"], 1 / (1 - phi), places=8)
        self.assertIs(m["aboveContinuityBound"]["value"], True)
        self.assertEqual(m["QstarBound"]["unit"], "-")
        with open(os.path.join(case, "results", "summary.json")) as fh:
            summary = json.load(fh)
        text = "\n".join(headline.headline(summary))
        self.assertIn("ABOVE CONTINUITY BOUND: Q* = 1.2", text)
        rows = open(os.path.join(case, "results", "continuity.csv")).read()
        self.assertIn("QstarBoundLocal", rows)

    def test_within_the_bound(self):
        case, phi = self.make(9.0)
        _, m = metrics.read(case)
        self.assertIs(m["aboveContinuityBound"]["value"], False)
        self.assertIs(m["aboveLocalContinuityBound"]["value"], False)
        self.assertEqual(m["framesAboveLocalContinuityBound"]["value"], 0)
        with open(os.path.join(case, "results", "summary.json")) as fh:
            text = "\n".join(headline.headline(json.load(fh)))
        self.assertNotIn("ABOVE", text)
        self.assertIn("continuity bound Q* <= 1/(1 - phi)", text)


if __name__ == "__main__":
    import unittest
    unittest.main()
