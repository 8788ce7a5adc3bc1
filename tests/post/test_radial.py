"""Radial profiles of the round pipe (granularpost.radial) on synthetic
particles with known answers: the bins, the concentration (its
area-weighted mean is the pipe's solid fraction exactly, flat for a uniform
suspension), a parabolic axial velocity recovered annulus by annulus, the
mass weighting, the CSV."""
import math
import os

import numpy as np

from tests.post import _util
from granularpost import radial

R, L, D = 0.02, 1.0, 2.8e-3


def uniform_frame(n, rng, vel=None, rmax=R):
    r = rmax * np.sqrt(rng.random(n))
    t = 2 * math.pi * rng.random(n)
    pos = np.column_stack([rng.random(n) * L, r * np.cos(t), r * np.sin(t)])
    v = np.zeros((n, 3))
    if vel is not None:
        v[:, 0] = vel(r)
    return {"pos": pos, "vel": v, "radius": np.full(n, D / 2), "mass": np.full(n, 1e-5)}


class TestRadial(_util.TmpDirCase):
    def test_edges(self):
        e = radial.edges(R, 4, "area")
        np.testing.assert_allclose(np.diff(e ** 2), np.full(4, R * R / 4), rtol=1e-12)
        self.assertEqual(e[0], 0.0)
        self.assertEqual(e[-1], R)
        np.testing.assert_allclose(radial.edges(R, 4, "width"), [0, R / 4, R / 2, 3 * R / 4, R])
        with self.assertRaises(ValueError):
            radial.edges(R, 4, "volume")

    def test_concentration_mean_is_phi(self):
        rng = np.random.default_rng(1)
        for equal in ("area", "width"):
            f = uniform_frame(5000, rng, rmax=R - D / 2)
            p = radial.profiles([f], R, L, n=10, equal=equal)
            phi = 5000 * math.pi / 6 * D ** 3 / (math.pi * R * R * L)
            self.assertAlmostEqual(p["phi"], phi, places=14)
            mean = float(np.sum(p["concentration"] * p["area"]) / (math.pi * R * R))
            self.assertAlmostEqual(mean / phi, 1.0, places=12)
            self.assertEqual(int(p["count"].sum()), 5000)

    def test_uniform_is_flat(self):
        rng = np.random.default_rng(2)
        frames = [uniform_frame(20000, rng) for _ in range(3)]
        p = radial.profiles(frames, R, L, n=8, equal="area")
        self.assertEqual(p["frames"], 3)
        # equal-area annuli hold equal shares: counts within 5 sigma
        exp = 60000 / 8
        self.assertLess(np.max(np.abs(p["count"] - exp)), 5 * math.sqrt(exp))
        np.testing.assert_allclose(p["concentration"], p["phi"], rtol=0.05)

    def test_parabolic_velocity(self):
        rng = np.random.default_rng(3)
        v0 = 10.0
        f = uniform_frame(200000, rng, vel=lambda r: v0 * (1 - (r / R) ** 2))
        p = radial.profiles([f], R, L, n=5, equal="area")
        e = p["edges"]
        # the mean of 1 - r^2/R^2 over an annulus (uniform in area)
        exact = v0 * (1 - (e[1:] ** 2 + e[:-1] ** 2) / (2 * R * R))
        np.testing.assert_allclose(p["velocity"], exact, atol=0.02)
        # r_mid halves each annulus' area, where the parabola takes the mean
        np.testing.assert_allclose(v0 * (1 - (p["r_mid"] / R) ** 2), exact, rtol=1e-12)

    def test_mass_weighted_and_empty(self):
        f = {"pos": np.array([[0.1, 0.001, 0.0], [0.2, 0.0, 0.0015], [0.3, 0.019, 0.0]]),
             "vel": np.array([[1.0, 0, 0], [4.0, 0, 0], [2.0, 0, 0]]),
             "radius": np.full(3, D / 2), "mass": np.array([3.0, 1.0, 1.0])}
        p = radial.profiles([f], R, L, n=4, equal="width")
        self.assertAlmostEqual(p["velocity"][0], (3 * 1 + 1 * 4) / 4.0, places=14)
        self.assertTrue(np.isnan(p["velocity"][1]) and np.isnan(p["velocity"][2]))
        self.assertAlmostEqual(p["velocity"][3], 2.0, places=14)
        path = os.path.join(self.tmp, "r.csv")
        radial.write_csv(path, p)
        rows = [l for l in open(path) if l[0].isdigit()]
        self.assertEqual(len(rows), 4)
        self.assertTrue(rows[0].endswith(",2\n"))

    def test_split(self):
        self.assertEqual(len(radial.sphere_points()), 136)
        rng = np.random.default_rng(4)
        f = uniform_frame(3000, rng, vel=lambda r: 5.0 + 0 * r, rmax=R - D / 2)
        p = radial.profiles([f], R, L, n=8, equal="area", split=True)
        self.assertTrue(p["split"])
        # the split keeps the solid volume: the area-weighted mean is phi
        mean = float(np.sum(p["concentration"] * p["area"]) / (math.pi * R * R))
        self.assertAlmostEqual(mean / p["phi"], 1.0, places=12)
        # spheres at the wall reach the outer annulus, binned by centre they do not
        wall = {"pos": np.array([[0.5, R - D / 2, 0.0]]), "vel": np.array([[3.0, 0, 0]]),
                "radius": np.array([D / 2]), "mass": np.array([1.0])}
        e = radial.edges(R, 20, "width")
        cen = radial.profiles([wall], R, L, n=20, equal="width")
        spl = radial.profiles([wall], R, L, n=20, equal="width", split=True)
        self.assertEqual(cen["concentration"][-1], 0.0)
        self.assertGreater(spl["concentration"][-1], 0.0)
        self.assertAlmostEqual(float(np.sum(spl["concentration"] * spl["area"])) * L,
                               math.pi / 6 * D ** 3, places=18)
        self.assertAlmostEqual(spl["velocity"][-1], 3.0, places=12)
        # a sphere on the axis: its points fill the inner annuli
        axisf = {"pos": np.array([[0.5, 0.0, 0.0]]), "vel": np.zeros((1, 3)),
                 "radius": np.array([D / 2]), "mass": np.array([1.0])}
        a = radial.profiles([axisf], R, L, n=20, equal="width", split=True)
        self.assertTrue(np.all(a["concentration"][e[:-1] >= D / 2] == 0))


if __name__ == "__main__":
    import unittest
    unittest.main()
