"""Scenes C and D (issue 20), granularpost.electrostatics on synthetic data
with known answers: the flow map's zero crossing and its propagated
uncertainty, the wall-to-core ratio and its block standard error, the
steady-state time rule, the scene C regime rules, the twowalls law, the
momentum budget's residuals (and that a wrong electrostatic force fails
it); and the caseParameters key particleCharge: the pipe case's DEM line
gives two particles the force of Coulomb's law (granularDEM, skipped when
it is not built)."""
import math
import os
import shutil
import subprocess
import unittest

import numpy as np

from tests.post import _util
from granularpost import caseio, electrostatics as E, pipecase
from granularpost import synthetic as S

PARAMS = {"inclination": 45, "pipeLength": 1.0, "pipeWidth": 0.04, "d": 2.0e-3,
          "rhoP": 1000.0}


def geom(**kw):
    return caseio.Geometry(dict(PARAMS, **kw))


class TestZeroCrossing(unittest.TestCase):
    def test_linear_rate_gives_its_root(self):
        u = np.array([2, 3, 4, 5, 6, 8, 10.0])
        q = 0.1 * (u - 3.7)
        r = E.zero_crossing(u, q, np.zeros_like(q))
        self.assertEqual(r["status"], "crossing")
        self.assertAlmostEqual(r["u0"], 3.7, places=12)
        self.assertEqual(r["bracket"], [3.0, 4.0])
        self.assertEqual(r["se"], 0.0)

    def test_uncertainty_propagated(self):
        # u1 = 2, q1 = -0.1 (SE 0.01), u2 = 3, q2 = 0.3 (SE 0.02): u0 = 2.25,
        # s^2 = (u2-u1)^2 (q2^2 s1^2 + q1^2 s2^2)/(q2-q1)^4
        r = E.zero_crossing([3, 2], [0.3, -0.1], [0.02, 0.01])
        self.assertAlmostEqual(r["u0"], 2.25, places=14)
        expect = math.sqrt((0.09 * 1e-4 + 0.01 * 4e-4) / 0.4 ** 4)
        self.assertAlmostEqual(r["se"], expect, places=14)
        # the same by finite differences of u0(q1, q2)
        f = lambda a, b: 2 - a * 1.0 / (b - a)  # noqa: E731
        h = 1e-7
        d1 = (f(-0.1 + h, 0.3) - f(-0.1 - h, 0.3)) / (2 * h)
        d2 = (f(-0.1, 0.3 + h) - f(-0.1, 0.3 - h)) / (2 * h)
        self.assertAlmostEqual(r["se"], math.hypot(d1 * 0.01, d2 * 0.02), places=7)
        self.assertTrue(r["significant"])

    def test_no_sign_change_is_said(self):
        r = E.zero_crossing([2, 4, 6], [0.1, 0.2, 0.3], [0.01] * 3)
        self.assertEqual(r["status"], "forward everywhere")
        self.assertEqual(r["upper"], 2.0)
        r = E.zero_crossing([2, 4, 6], [-0.3, -0.2, -0.1], [0.01] * 3)
        self.assertEqual(r["status"], "backward everywhere")
        self.assertEqual(r["lower"], 6.0)

    def test_non_monotonic_takes_the_last_crossing_into_forward_flow(self):
        r = E.zero_crossing([2, 3, 4, 5, 6], [-0.2, 0.1, -0.1, 0.1, 0.3], [0.01] * 5)
        self.assertAlmostEqual(r["u0"], 4.5, places=12)
        self.assertEqual(r["other_crossings"], [2.0, 3.0])
        r = E.zero_crossing([2, 3, 4], [-0.2, 0.1, -0.1], [0.01] * 3)
        self.assertEqual(r["status"], "backward at the highest U")


class TestFlowMap(_util.TmpDirCase):
    def rows(self):
        out = []
        for lam, u0 in ((0.0, None), (1.0, 3.5), (5.0, 7.0)):
            for u in (2, 3, 4, 6, 8, 10):
                q = 0.3 if u0 is None else 0.05 * (u - u0)
                out.append({"wallLambda": str(lam), "Ugas": str(u), "Qstar": repr(q),
                            "Qstar_se": "0.001"})
        return out

    def test_each_lambda(self):
        fm = E.flow_map(self.rows())
        self.assertEqual([z["wallLambda"] for z in fm], [0.0, 1.0, 5.0])
        self.assertEqual(fm[0]["status"], "forward everywhere")
        self.assertAlmostEqual(fm[1]["u0"], 3.5, places=12)
        self.assertAlmostEqual(fm[2]["u0"], 7.0, places=12)
        md = "\n".join(E.flow_map_lines(fm))
        self.assertIn("no sign change in the range", md)
        E.plot_flow_map(fm, self.rows(), os.path.join(self.tmp, "m.png"),
                        os.path.join(self.tmp, "q.png"))
        self.assertTrue(os.path.getsize(os.path.join(self.tmp, "q.png")) > 1000)

    def test_refine_adds_the_midpoint_of_wide_brackets(self):
        # Lambda 1: bracket 3-4 (1 m/s): 3.5; Lambda 5: bracket 6-8: 7
        self.assertEqual([(l, round(u, 6)) for l, u in E.refine_points(self.rows())],
                         [(1.0, 3.5), (5.0, 7.0)])
        self.assertEqual(E.refine_points(self.rows(), min_gap=2.0), [])


class TestCoreAnnular(unittest.TestCase):
    def frames(self, nw, nc, k=12):
        g = geom(inclination=90)
        out = []
        for i in range(k):
            n_w = nw[i % len(nw)]
            # wall bands 0..8 mm and 32..40 mm, core 16..24 mm: centres 4 mm
            # from every band edge, so each sphere lies inside its band
            xa = np.concatenate([np.linspace(0.01, 0.99, n_w)] * 2 + [np.linspace(0.01, 0.99, nc)])
            xt = np.concatenate([np.full(n_w, 0.004), np.full(n_w, 0.036), np.full(nc, 0.02)])
            fr = S.make_frame(g, xa, xt, vaxial=1.0, step=i)
            fr.time = 0.1 * i
            out.append(fr)
        return g, out

    def test_ratio_is_the_count_ratio(self):
        g, fr = self.frames([60], 20)
        r = E.core_annular(fr, g, n_blocks=4)
        self.assertAlmostEqual(r["ratio"], 3.0, places=12)
        self.assertAlmostEqual(r["se"], 0.0, places=12)
        vp = math.pi / 6 * 2e-3 ** 3
        self.assertAlmostEqual(r["phi_core"], 20 * vp / (1.0 * 0.008 * 2e-3), places=12)

    def test_block_standard_error(self):
        # blocks of 3 frames: wall counts 40, 40, 40 | 80, 80, 80 ...
        g, fr = self.frames([40, 40, 40, 80, 80, 80], 20, k=12)
        r = E.core_annular(fr, g, n_blocks=4)
        rb = np.array([2.0, 4.0, 2.0, 4.0])
        self.assertAlmostEqual(r["ratio"], 3.0, places=12)
        self.assertAlmostEqual(r["se"], np.std(rb, ddof=1) / 2.0, places=12)


class TestSteadyTime(unittest.TestCase):
    def test_step_without_noise(self):
        t = np.arange(0, 10, 0.01)
        y = np.where(t < 2.0 - 1e-9, -1.0, 0.5)
        ts, info = E.steady_time(t, y, window=0.5)
        self.assertAlmostEqual(info["mean"], 0.5, places=14)
        self.assertAlmostEqual(ts, 2.0, places=9)   # the block [2, 2.5) s

    def test_noisy_step(self):
        rng = np.random.default_rng(3)
        t = np.arange(0, 10, 0.01)
        y = np.where(t < 2.0, -1.0, 0.5) + rng.normal(0, 0.05, len(t))
        ts, _ = E.steady_time(t, y, window=0.5)
        self.assertTrue(2.0 <= ts < 3.0, ts)

    def test_never_steady(self):
        t = np.arange(0, 10, 0.01)
        ts, info = E.steady_time(t, 0.1 * t, window=0.5)   # still drifting at the end
        self.assertTrue(math.isnan(ts))
        self.assertTrue(info["drift"])


class TestRegimeC(unittest.TestCase):
    def run_frames(self, xa, xt, v, k=6):
        g = geom()
        out = []
        for i in range(k):
            fr = S.make_frame(g, xa, xt, vaxial=v, step=i)
            fr.time = 0.1 * i
            out.append(fr)
        return g, out

    def layer(self, rows=3, per_row=400):
        xa = np.concatenate([np.linspace(0.001, 0.999, per_row) for _ in range(rows)])
        xt = np.concatenate([np.full(per_row, 0.001 + 0.002 * j) for j in range(rows)])
        return xa, xt

    def test_reversed(self):
        xa, xt = self.layer()
        g, fr = self.run_frames(xa, xt, -0.5)
        r = E.classify_c(fr, g, -0.2, 0.01)
        self.assertEqual(r["regime"], "reversed flow")

    def test_eroding_dunes_backflow_at_the_bottom(self):
        xa, xt = self.layer(rows=4)
        v = np.where(xt < 0.004, -0.2, 1.0)   # the two bottom rows move back
        g, fr = self.run_frames(xa, xt, v)
        r = E.classify_c(fr, g, 0.3, 0.01)
        self.assertEqual(r["regime"], "eroding dunes")
        # the bottom band y < W/4 = 10 mm holds all four rows, two moving back
        self.assertAlmostEqual(r["backflow_share"], 0.5, places=12)

    def test_moving_dunes(self):
        g = geom()
        xa, xt = [], []
        for c in (0.2, 0.6):   # two heaps
            for j in range(6):
                n = 40 - 6 * j
                xa += list(np.linspace(c - 0.002 * n / 2, c + 0.002 * n / 2, n))
                xt += [0.001 + 0.0018 * j] * n
        g, fr = self.run_frames(np.array(xa), np.array(xt), 0.5)
        r = E.classify_c(fr, g, 0.3, 0.01)
        self.assertEqual(r["regime"], "moving dunes")

    def test_uniform_layer_falls_back_to_the_horizontal_rules(self):
        xa, xt = self.layer()
        g, fr = self.run_frames(xa, xt, 0.5)
        r = E.classify_c(fr, g, 0.3, 0.01)
        self.assertEqual(r["regime"], "stratified")
        self.assertEqual(r["horizontal_label"], "stratified")


class TestLawsAndBudget(unittest.TestCase):
    def test_twowalls_law(self):
        lam, m, g, W = 5.0, 1e-5, 9.81, 0.04
        dref = W / 4
        self.assertEqual(E.twowalls_force(lam, m, g, dref, 0, W, W / 2, 1e-3), 0.0)
        f = E.twowalls_force(lam, m, g, dref, 0, W, 0.01, 1e-3)
        self.assertAlmostEqual(f, lam * m * g * dref * (1 / 0.03 - 1 / 0.01), places=18)
        self.assertLess(f, 0)  # toward the nearer wall, y = 0
        # clipped at the radius on overlap
        self.assertAlmostEqual(E.twowalls_force(lam, m, g, dref, 0, W, 0.0005, 1e-3),
                               lam * m * g * dref * (1 / (W - 0.0005) - 1 / 1e-3), places=18)

    def budget(self, lam=1.0, n=5, N=10, dt=1e-5, tamper=0.0):
        """Rows of an exact Verlet run with constant forces: wall, Lambda M g
        toward y = 0, fluid, gravity."""
        M, g = 0.1, (-6.9, -6.9, 0.0)
        gm = math.hypot(g[0], g[1])
        Fw, Fc = np.array([0.01, 0.4]), np.array([0.2, 0.05])
        Fel = np.array([0.0, -lam * M * gm])
        Ft = Fw + Fel + Fc + M * np.array(g[:2])
        b = {c: np.zeros(n) for c in E.COLUMNS}
        b["step"] = np.arange(n) * N + 100.0
        b["mass"][:] = M
        for k, ax in enumerate("xy"):
            b["P" + ax] = 0.3 + np.arange(n) * N * dt * Ft[k]
            for pre in ("", "a"):
                b[pre + "Ftot_" + ax][:] = Ft[k]
                b[pre + "Fwall_" + ax][:] = Fw[k]
                b[pre + "Fel_" + ax][:] = Fel[k] * (1 + tamper)
                b[pre + "Fc_" + ax][:] = Fc[k]
        return b, dt, N, g

    def test_exact_budget_closes_and_without_the_force_it_does_not(self):
        b, dt, N, g = self.budget()
        w = E.budget_windows(b, dt, N, g)
        self.assertEqual(len(w["step"]), 4)
        self.assertLess(np.max(w["budget_y"]), 1e-12)
        self.assertLess(np.max(w["verlet_y"]), 1e-12)
        self.assertAlmostEqual(float(np.max(w["no_el_y"])), 1.0, places=10)

    def test_a_wrong_electrostatic_force_fails(self):
        b, dt, N, g = self.budget(tamper=1e-8)
        w = E.budget_windows(b, dt, N, g)
        self.assertGreater(np.max(w["budget_y"]), E.TOL)

    def test_skipped_windows(self):
        b, dt, N, g = self.budget()
        w = E.budget_windows(b, dt, N, g, skip_steps={100})
        self.assertEqual(list(w["step"]), [120.0, 130.0, 140.0])


class TestCollect(_util.TmpDirCase):
    """collectElectrostatics.py on a synthetic run directory: the flow map
    from the sweep tables, the sensitivity and core-annular tables."""

    def write_stage(self, stage, rows, extra):
        import json
        d = os.path.join(self.tmp, "runs", "elec" + stage)
        cols = ["case", "status", "wallLambda", "Ugas", "Qstar", "Qstar_se"] + extra
        os.makedirs(d)
        with open(os.path.join(d, "sweep_results.csv"), "w") as fh:
            fh.write(",".join(cols) + "\n")
            for r, e in rows:
                fh.write(",".join(str(r.get(c, "")) for c in cols) + "\n")
                rd = os.path.join(d, r["case"], "results")
                os.makedirs(rd)
                with open(os.path.join(rd, "electrostatics.json"), "w") as jh:
                    json.dump(e, jh)

    def test_tables(self):
        prof = {"xi": [0.25, 0.75], "phi": [0.3, 0.1], "vaxial_over_Ugas": [-0.1, 0.2]}
        rows = []
        for lam in (0, 1):
            for u in (2, 4, 6):
                q = 0.1 * (u - 3) if lam else 0.2
                rows.append(({"case": "L%d_U%d" % (lam, u), "status": "done", "wallLambda": lam,
                              "Ugas": u, "Qstar": q, "Qstar_se": 0.01},
                             {"regime_c": {"regime": "moving dunes", "rule": "r",
                                           "backflow_share": 0.1}, "t_steady_band": 2.0,
                              "profile": prof, "force_scales": {"wall": 1e-4}}))
        self.write_stage("C", rows, [])
        self.write_stage("D", [({"case": "D%d" % lam, "status": "done", "wallLambda": lam,
                                 "Ugas": 13, "Qstar": 0.5, "Qstar_se": 0.01},
                                {"core_annular": {"ratio": 1 + lam, "se": 0.1, "phi_wall": 0.1,
                                                  "phi_core": 0.05}, "profile": prof})
                               for lam in (0, 5)], [])
        out = os.path.join(self.tmp, "out")
        r = subprocess.run([_util.PY, os.path.join(_util.ROOT, "tutorials", "pneumaticConveying",
                                                   "collectElectrostatics.py"),
                            os.path.join(self.tmp, "runs"), out], stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, universal_newlines=True)
        self.assertEqual(r.returncode, 0, r.stdout)
        from granularpost import csvio
        fm = csvio.read_rows(os.path.join(out, "flow_map.csv"), canonical=False)
        self.assertEqual(fm[0]["status"], "forward everywhere")
        self.assertAlmostEqual(float(fm[1]["u0"]), 3.0, places=12)
        for name in ("flow_map.png", "qstar_vs_ugas.png", "C_points.csv", "core_annular.md",
                     "core_annular.png", "D_points.csv", "profiles_C_U4.png",
                     "profiles_D_U13.png"):
            self.assertTrue(os.path.exists(os.path.join(out, name)), name)
        with open(os.path.join(out, "core_annular.md")) as fh:
            self.assertIn("| D | 5 | 13 | 0.01 | 6 | 0.1 |", fh.read())
        self.assertIn("stage Csens: no", r.stdout)


def granular_dem():
    exe = os.path.join(_util.ROOT, "platforms", "bin", "granularDEM")
    return exe if os.access(exe, os.X_OK) else None


@unittest.skipIf(granular_dem() is None, "granularDEM not built")
class TestPairCoulomb(_util.TmpDirCase):
    """particleCharge: the pipe case's own fix line (pipecase) on two
    particles in the pipe's slab, r = 1.5 d apart (no contact) and beyond
    the cut-off: each gets Q^2/(4 pi eps0 r^2) along the centre line."""

    def run_pair(self, q, r):
        p = {"d": 2.8e-3, "pipeWidth": 0.04, "pipeLength": 1.0, "wallLambda": 0.0,
             "particleCharge": q, "gravity": 9.81, "dtFluid": 5e-5, "nDem": 10,
             "settleTime": 0.0, "writeInterval": 0.1, "rhoP": 1123.0}
        lines = [l for l in pipecase.electrostatics(p).splitlines()
                 if l.startswith("fix             elec") or l.startswith("neighbor")]
        self.assertEqual(len(lines), 2 if q > 0 else 0)
        d = p["d"]
        inp = "\n".join([
            "atom_style granular", "atom_modify map array", "boundary p f f", "newton off",
            "communicate single vel yes", "units si",
            "region box block 0 1.0 0 0.04 0 %g units box" % d, "create_box 1 box",
            "neighbor %g bin" % d, "neigh_modify delay 0",
            "fix m1 all property/global kn peratomtypepair 1 5000",
            "fix m2 all property/global kt peratomtypepair 1 5000",
            "fix m3 all property/global gamman_abs peratomtypepair 1 0.2",
            "fix m4 all property/global gammat_abs peratomtypepair 1 0.2",
            "fix m5 all property/global coefficientFriction peratomtypepair 1 0.3",
            "pair_style gran model hooke/stiffness tangential history absolute_damping on "
            "tangential_damping on", "pair_coeff * *", "timestep 5e-6",
            "create_atoms 1 single 0.5 0.02 %g units box" % (d / 2),
            "create_atoms 1 single %.17g 0.02 %g units box" % (0.5 + r, d / 2),
            "set group all diameter %g density 1123" % d,
            "fix integr all nve/sphere"] + lines + [
            "dump f all custom 1 force.dump id x y z fx fy fz",
            "dump_modify f sort id format \"%d %.17g %.17g %.17g %.17g %.17g %.17g\"",
            "run 0"]) + "\n"
        with open(os.path.join(self.tmp, "in.pair"), "w") as fh:
            fh.write(inp)
        pr = subprocess.run([granular_dem(), "-in", "in.pair"], cwd=self.tmp,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            universal_newlines=True)
        self.assertEqual(pr.returncode, 0, pr.stdout[-2000:])
        fr = caseio.read_dump(os.path.join(self.tmp, "force.dump"))[-1]
        return fr.col("fx"), fr.col("fy")

    def test_two_particles_follow_coulombs_law(self):
        q, d = 2e-9, 2.8e-3
        r = 1.5 * d
        fx, fy = self.run_pair(q, r)
        expect = E.coulomb_force(q, r)
        self.assertAlmostEqual(fx[1] / expect, 1.0, places=12)   # pushed away (+x)
        self.assertAlmostEqual(fx[0] / -expect, 1.0, places=12)
        self.assertEqual(list(fy), [0.0, 0.0])
        # 8.99e9 (2e-9)^2 / (4.2e-3)^2 = 2.04e-3 N, 16 times the weight of one
        self.assertAlmostEqual(expect, 8.9875517923e9 * 4e-18 / r ** 2, places=18)

    def test_beyond_the_cutoff_and_uncharged_no_force(self):
        fx, _ = self.run_pair(2e-9, 4.5 * 2.8e-3)   # cut-off 4 d
        self.assertEqual(list(fx), [0.0, 0.0])
        fx, _ = self.run_pair(0.0, 1.5 * 2.8e-3)
        self.assertEqual(list(fx), [0.0, 0.0])


if __name__ == "__main__":
    unittest.main()
