"""Readers, concentration profile, flow rate and pressure along the pipe."""
import math
import os

import numpy as np

from tests.post import _util
from granularpost import caseio, profiles, synthetic as S


def geom_of(axis="y", **kw):
    return caseio.Geometry(dict(caseio.DEFAULT_PARAMETERS, pipeAxis=axis, **kw))


class TestReaders(_util.TmpDirCase):
    def test_case_parameters_and_edit(self):
        path = os.path.join(self.tmp, "caseParameters")
        with open(path, "w") as fh:
            fh.write("/* header */\nFoamFile\n{\n    version 2.0;\n    object caseParameters;\n}\n"
                     "nParticles   1000;   // N\nUgas 14.5;\npipeAxis x;\nfriction 3e-1;\n")
        p = caseio.read_case_parameters(path)
        self.assertEqual(p["nParticles"], 1000)
        self.assertEqual(p["Ugas"], 14.5)
        self.assertEqual(p["pipeAxis"], "x")
        self.assertAlmostEqual(p["friction"], 0.3)
        self.assertNotIn("version", p)  # FoamFile block skipped
        self.assertEqual(p["pipeWidth"], 0.04)  # default
        appended = caseio.set_case_parameters(path, {"Ugas": 18, "restitution": 0.5})
        self.assertEqual(appended, ["restitution"])
        p = caseio.read_case_parameters(path)
        self.assertEqual(p["Ugas"], 18)
        self.assertEqual(p["restitution"], 0.5)
        with open(path) as fh:
            self.assertIn("// N", fh.read())  # comments kept

    def test_dump_round_trip_and_multi_frame(self):
        g = geom_of("y")
        xa, xt = S.random_uniform(50, g, seed=1)
        fr = S.make_frame(g, xa, xt, vaxial=2.0, step=1200)
        f = os.path.join(self.tmp, "dump.1200.txt")
        caseio.write_dump(f, fr.step, fr.box, fr.columns, fr.data)
        caseio.write_dump(f, 1300, fr.box, fr.columns, fr.data, mode="a")
        frames = caseio.read_dump(f)
        self.assertEqual([x.step for x in frames], [1200, 1300])
        self.assertEqual(frames[0].columns, S.COLUMNS)
        np.testing.assert_allclose(frames[0].pos, fr.pos, rtol=1e-8)
        np.testing.assert_allclose(frames[1].vel[:, 1], 2.0)
        np.testing.assert_allclose(frames[0].box[1], [0.0, 1.0])

    def test_foam_fields(self):
        f = os.path.join(self.tmp, "U")
        vals = np.arange(12.0).reshape(4, 3)
        caseio.write_foam_field(f, "U", vals, "vector")
        np.testing.assert_allclose(caseio.read_foam_field(f), vals)
        with open(os.path.join(self.tmp, "p"), "w") as fh:
            fh.write("FoamFile { class volScalarField; }\ninternalField   uniform 3.5;\n"
                     "boundaryField { inlet { type zeroGradient; } }\n")
        np.testing.assert_allclose(caseio.read_foam_field(os.path.join(self.tmp, "p"), 5),
                                   [3.5] * 5)


class TestConcentration(_util.TmpDirCase):
    def test_sphere_slices(self):
        r = 1.4e-3
        vp = 4.0 / 3.0 * math.pi * r ** 3
        # plane through the centre: half each side; all slices sum to vp
        self.assertAlmostEqual(profiles.sphere_slice_volume(0.0, r, -1.0, 0.0), vp / 2, delta=vp * 1e-12)
        edges = np.linspace(-0.01, 0.01, 21)
        s = profiles.sphere_slice_volume(0.0013, r, edges[:-1], edges[1:]).sum()
        self.assertAlmostEqual(s, vp, delta=vp * 1e-12)
        # cap of height h: pi h^2 (3r - h) / 3
        h = 0.5e-3
        self.assertAlmostEqual(profiles.sphere_slice_volume(0.0, r, r - h, 1.0),
                               math.pi * h * h * (3 * r - h) / 3, delta=vp * 1e-12)

    def test_profile_of_random_field(self):
        # N = 1000, uniform: mean solid fraction = N vp / (L W d) exactly (volume
        # conserved by the exact split), and away from the walls the normalised
        # profile is flat within 10 % (averaged over 10 frames, 20 strips)
        g = geom_of("y")
        frames = []
        for k in range(10):
            xa, xt = S.random_uniform(1000, g, seed=k)
            frames.append(S.make_frame(g, xa, xt, step=k))
            frames[-1].time = 0.1 * k
        prof = profiles.concentration_profile(frames, g, 20)
        vp = math.pi / 6 * g.d ** 3
        self.assertAlmostEqual(prof["phi"].mean(), 1000 * vp / g.slab_volume, delta=1e-12)
        self.assertLess(np.max(np.abs(prof["phi_norm"][2:-2] - 1.0)), 0.10)
        self.assertEqual(len(prof["phi"]), 20)
        # centre counting conserves the volume too
        prof_c = profiles.concentration_profile(frames, g, 20, split=False)
        self.assertAlmostEqual(prof_c["phi"].mean(), prof["phi"].mean(), delta=1e-12)
        np.testing.assert_allclose(prof["alpha"], prof["phi"] / 0.64)

    def test_profile_of_bottom_layer_horizontal(self):
        # horizontal pipe (axis x): a hexagonal layer of 3 rows on the bottom
        # wall: the bottom strips hold all the solid, the top ones none; the
        # layer's mean fraction over its height is pi/(3 sqrt 3) * rows/(height/d)
        g = geom_of("x")
        xa, xt = S.hex_lattice(g, (0, g.L), (0, 0.008))
        fr = S.make_frame(g, xa, xt, vaxial=3.0)
        fr.time = 0.0
        prof = profiles.concentration_profile([fr], g, 20)
        self.assertTrue(np.all(prof["phi"][10:] == 0.0))
        h = g.d + 2 * g.d * math.sqrt(3) / 2  # 3 rows: layer height
        strips = prof["phi"] * g.L * (g.W / 20) * g.d
        self.assertAlmostEqual(strips.sum(), len(xa) * math.pi / 6 * g.d ** 3,
                               delta=1e-15)
        # 3 touching rows of L/d spheres over h = d (1 + sqrt 3):
        # phi = (pi/2) d / h = 0.575 (1 % for the lattice end effects)
        phi_layer = strips.sum() / (g.L * h * g.d)
        self.assertAlmostEqual(phi_layer, math.pi / 2 / (1 + math.sqrt(3)), delta=0.006)
        self.assertGreater(prof["phi"][0], 0.4)
        v = prof["vaxial"][:4]
        np.testing.assert_allclose(v[np.isfinite(v)], 3.0)
        self.assertGreaterEqual(np.isfinite(v).sum(), 3)


class TestFlowRate(_util.TmpDirCase):
    def test_uniform_velocity(self):
        g = geom_of("y")
        xa, xt = S.random_uniform(500, g, seed=3)
        fr = S.make_frame(g, xa, xt, vaxial=7.0)
        fr.time = 1.0
        m = fr.mass()[0]
        ser = profiles.flow_rate_series([fr], g, ugas=14.0)
        self.assertAlmostEqual(ser["Q"][0], 500 * m * 7.0 / g.L, delta=1e-14)
        self.assertAlmostEqual(ser["Qstar"][0], 0.5, delta=1e-12)

    def test_equals_counted_crossings(self):
        # particles of different constant axial speeds in a periodic pipe: the
        # mass crossing a cross-section per unit time equals sum m v / L
        # (counted analytically over T = 200 s; error <= N m / T)
        g = geom_of("x")
        rng = np.random.default_rng(4)
        n = 200
        xa, xt = S.random_uniform(n, g, seed=4)
        v = rng.uniform(-2.0, 12.0, n)
        fr = S.make_frame(g, xa, xt, vaxial=v)
        fr.time = 0.0
        m = fr.mass()
        T, x0 = 200.0, 0.37
        # signed crossings of x0 by x(t) = xa + v t on the unrolled line
        cross = np.floor((xa + v * T - x0) / g.L) - np.floor((xa - x0) / g.L)
        q_count = np.sum(m * cross) / T
        q = profiles.flow_rate_series([fr], g, ugas=10.0)["Q"][0]
        self.assertAlmostEqual(q_count, q, delta=n * m[0] / T)

    def test_step_schedule(self):
        uf, pl = profiles.step_schedule(14, 18, 0.5, 1.0, t0=3.0)
        self.assertEqual(uf(2.0), 14)
        self.assertEqual(uf(3.5), 14)
        self.assertEqual(uf(4.2), 14.5)
        self.assertEqual(uf(11.5), 18)   # 8 steps up: 18 from 11 s to 12 s
        self.assertEqual(uf(12.5), 17.5)
        self.assertEqual(uf(100.0), 14)
        self.assertEqual(len(pl), 17)
        self.assertEqual([p[3] for p in pl].count("up"), 9)


class TestPressure(_util.TmpDirCase):
    def test_linear_pressure_drop(self):
        # p(x) = 250 (1 - x) t Pa on a uniform 4 mm mesh, stored kinematic
        # (p / 1.205): recovered per time and time-averaged over t >= 2
        g = geom_of("y")
        S.write_fluid(self.tmp, g, [1, 2, 3], lambda x, t: 250.0 * (1 - x) * t)
        pr = profiles.pressure_along_pipe(self.tmp, g, rho=1.205, tmin=2.0)
        self.assertEqual(len(pr["x"]), 250)
        np.testing.assert_allclose(pr["x"], (np.arange(250) + 0.5) * 0.004, rtol=1e-9)
        np.testing.assert_allclose(pr["p"][0], 250 * (1 - pr["x"]), rtol=1e-8)
        np.testing.assert_allclose(pr["p_mean"], 2.5 * 250 * (1 - pr["x"]), rtol=1e-8)
        np.testing.assert_allclose(pr["averaged_times"], [2, 3])
        # already in Pa: no conversion
        pr2 = profiles.pressure_along_pipe(self.tmp, g, kinematic=False)
        np.testing.assert_allclose(pr2["p"][0], 250 * (1 - pr["x"]) / 1.205, rtol=1e-8)
        # axial bins of a non-uniform mesh: 10 bins of 25 cells
        pr3 = profiles.pressure_along_pipe(self.tmp, g, n_bins=10)
        self.assertEqual(len(pr3["x"]), 10)
        np.testing.assert_allclose(pr3["p"][0], 250 * (1 - pr3["x"]), rtol=1e-3)

    def test_every_step_average(self):
        # a fieldAverage result at the latest time: pMean = 100 (1 - x) and
        # pPrime2Mean = (30 x)^2, kinematic; the snapshots carry a different
        # profile, so the two averages must come out apart
        g = geom_of("y")
        C = S.write_fluid(self.tmp, g, [1, 2], lambda x, t: 999.0 * x * t)
        ax = C[:, g.axis]
        caseio.write_foam_field(os.path.join(self.tmp, "2", "pMean"), "pMean",
                                100.0 * (1 - ax) / 1.205)
        caseio.write_foam_field(os.path.join(self.tmp, "2", "pPrime2Mean"), "pPrime2Mean",
                                (30.0 * ax) ** 2 / 1.205 ** 2)
        pr = profiles.pressure_along_pipe(self.tmp, g, rho=1.205)
        np.testing.assert_allclose(pr["p_step_mean"], 100 * (1 - pr["x"]), rtol=1e-8)
        np.testing.assert_allclose(pr["p_step_rms"], 30 * pr["x"], rtol=1e-8)
        np.testing.assert_allclose(pr["p_mean"], 1.5 * 999 * pr["x"], rtol=1e-8)
        # without the fieldAverage fields: None
        os.remove(os.path.join(self.tmp, "2", "pMean"))
        self.assertIsNone(profiles.pressure_along_pipe(self.tmp, g)["p_step_mean"])


if __name__ == "__main__":
    import unittest
    unittest.main()
