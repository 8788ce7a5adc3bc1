"""The bulk-attrition diffusion model (granularpost.attrition, SPEC eqs.
(15)-(17)): W' against its closed-form limits, both summed forms against
independent sums and the literal series, the stated precision, the
finite-difference solution of (15) against (16) and (17), the fit of D on
synthetic noisy data (recovery, interval coverage), Gwyn's K t^m on exact
power-law data, and the command line with good and bad input."""
import json
import math
import os
import subprocess
import sys
import unittest

import numpy as np

from tests.post import _util
from granularpost import attrition as A, csvio

PI2 = math.pi ** 2


def fourier_wp(tau, n_odd=4000):
    """Eq. (17) with its constant part summed (1/2), many terms, numpy only."""
    n = 2.0 * np.arange(n_odd) + 1.0
    return 0.5 - 4.0 / PI2 * np.sum(np.exp(-n * n * PI2 * tau) / (n * n))


def image_wp(tau, nj=60):
    """Image form of eq. (17), written out independently: the integral over
    x of sum_k [erfc((2k+1-x)/c) - erfc((2k+1+x)/c)], c = 2 sqrt(tau)."""
    c = 2.0 * math.sqrt(tau)

    def ie(z):
        return math.exp(-z * z) / math.sqrt(math.pi) - z * math.erfc(z)
    s = 0.0
    for k in range(nj):
        s += ie(2 * k / c) - 2.0 * ie((2 * k + 1) / c) + ie((2 * k + 2) / c)
    return c * s


class TestSeries(unittest.TestCase):
    def test_large_t_limit(self):
        # 1/2 - W' is the n = 1 term (4/pi^2) e^{-pi^2 tau} (n = 3 is e^{-8 pi^2}
        # smaller at tau = 1): to the series' precision 1e-12
        for tau in (1.0, 2.0, 3.0):
            w = float(A.wprime(tau, 1.0))
            self.assertAlmostEqual(0.5 - w, 4.0 / PI2 * math.exp(-PI2 * tau), delta=1e-12)
        for tau in (5.0, 100.0, 1e6):
            self.assertLessEqual(abs(float(A.wprime(tau / 1e-3, 1e-3)) - 0.5), 1e-12)
        self.assertEqual(float(A.wprime(0.0, 1.0)), 0.0)

    def test_short_time_law(self):
        # W' = 2 sqrt(tau/pi) - 4 sqrt(tau) ierfc(1/(2 sqrt(tau))) + ...: the law
        # holds to 1e-10 relative up to tau = 1e-2 and fails visibly beyond
        taus = np.logspace(-10, -2, 40)
        D = 3.7e-4
        w = A.wprime(taus / D, D)
        law = A.short_time(taus / D, D)
        np.testing.assert_allclose(law, 2.0 * np.sqrt(taus / math.pi), rtol=1e-15)
        self.assertLess(np.max(np.abs(w / law - 1.0)), 1e-10)
        tau = 0.05
        # the next two image terms, computed here from math.erfc
        z = 1.0 / (2.0 * math.sqrt(tau))
        ie = [math.exp(-(j * z) ** 2) / math.sqrt(math.pi) - j * z * math.erfc(j * z)
              for j in (1, 2)]
        corr = 4.0 * math.sqrt(tau) * (-ie[0] + ie[1])
        self.assertAlmostEqual(float(A.wprime(tau, 1.0) - A.short_time(tau, 1.0)), corr,
                               delta=1e-12)
        self.assertLess(float(A.wprime(0.1, 1.0) - A.short_time(0.1, 1.0)), -1e-3)

    def test_forms_against_independent_sums(self):
        taus = np.logspace(-5, 1, 61)
        w, info = A.wprime(taus, 1.0, terms=True)
        forms = {f for f, _ in info}
        self.assertEqual(forms, {"fourier", "image"})
        worst = 0.0
        for tau, x in zip(taus, w):
            if tau >= 1e-3:
                worst = max(worst, abs(x - fourier_wp(tau)))
            if tau <= 1.0:
                worst = max(worst, abs(x - image_wp(tau)))
        self.assertLess(worst, 2e-12)

    def test_literal_eq17(self):
        # eq. (17) as SPEC writes it, (1 - e)/n^2 summed to n = 2e6 - 1: short
        # of the limit by its tail sum_{n > N odd} 1/n^2 <= 1/(2N) at most
        n = 2.0 * np.arange(1_000_000) + 1.0
        N = n[-1]
        for tau in (1e-3, 0.05, 0.5):
            lit = 4.0 / PI2 * np.sum(-np.expm1(-n * n * PI2 * tau) / (n * n))
            gap = float(A.wprime(tau, 1.0)) - lit
            self.assertGreaterEqual(gap, -1e-12)
            self.assertLessEqual(gap, 4.0 / PI2 / (2.0 * N) + 1e-12)

    def test_precision_and_number_of_terms(self):
        taus = np.array([1e-6, 1e-3, 0.02, 0.08, 0.15, 0.4, 2.0, 40.0])
        ref = A.wprime(taus, 1.0, eps=1e-15)
        last = None
        for eps in (1e-4, 1e-6, 1e-9, 1e-12, 1e-15):
            w, info = A.wprime(taus, 1.0, eps=eps, terms=True)
            self.assertLessEqual(np.max(np.abs(w - ref)), eps)
            counts = np.array([c for _, c in info])
            for tau, (form, c) in zip(taus, info):
                b = A._bound_fourier_wp if form == "fourier" else A._bound_image_wp
                self.assertLessEqual(b(c, tau), eps)
                if c > 0:  # the fewest: one term less misses eps
                    self.assertGreater(b(c - 1, tau), eps)
            if last is not None:
                self.assertTrue(np.all(counts >= last))
            last = counts
        self.assertLessEqual(int(last.max()), 8)
        with self.assertRaises(ValueError):
            A.wprime(1.0, 1.0, eps=1e-16)

    def test_profile_eq16(self):
        x = np.linspace(0.0, 1.0, 101)
        n = np.arange(1, 3001, dtype=float)
        for tau in (1e-4, 1e-2, 0.05, 0.3, 1.0):
            W, (form, _) = A.profile(x, tau / 2e-3, 2e-3, terms=True)
            ref = x + 2.0 / math.pi * np.sin(np.pi * np.outer(x, n)) @ (
                np.where(n % 2 == 1, -1.0, 1.0) / n * np.exp(-n * n * PI2 * tau))
            self.assertLess(np.max(np.abs(W - ref)), 2e-12, (tau, form))
            self.assertEqual(W[0], 0.0)
            self.assertAlmostEqual(W[-1], 1.0, delta=1e-15)
            # eq. (17) is the integral of eq. (16) over x (Simpson, fine grid)
            xf = np.linspace(0.0, 1.0, 4001)
            Wf = A.profile(xf, tau / 2e-3, 2e-3)
            simpson = (Wf[0] + Wf[-1] + 4 * Wf[1:-1:2].sum() + 2 * Wf[2:-1:2].sum()) / (3 * 4000)
            self.assertAlmostEqual(simpson, float(A.wprime(tau / 2e-3, 2e-3)),
                                   delta=1e-9 if tau > 1e-3 else 1e-7)
        self.assertTrue(np.all(A.profile(x, 0.0, 1.0)[:-1] == 0.0))
        # eq. (16) term by term: (nearly) right inside, 0 instead of 1 at x = 1
        nn = np.arange(1, 1_000_001, dtype=float)
        for xx, tau in ((0.3, 0.02), (0.7, 0.2), (1.0, 0.2)):
            lit = 2.0 / math.pi * np.sum(np.where(nn % 2 == 1, -1.0, 1.0) / nn *
                                         np.expm1(-nn * nn * PI2 * tau) * np.sin(nn * math.pi * xx))
            ours = float(A.profile(np.array([xx]), tau, 1.0)[0])
            if xx < 1.0:
                self.assertAlmostEqual(lit, ours, delta=1e-5)
            else:
                self.assertLess(abs(lit), 1e-6)
                self.assertEqual(ours, 1.0)

    def test_derivative(self):
        for tau in (1e-5, 1e-3, 0.03, 0.12, 0.5, 2.0):
            h = 1e-5
            num = (float(A.wprime(tau * math.exp(h), 1.0, 1e-15))
                   - float(A.wprime(tau * math.exp(-h), 1.0, 1e-15))) / (2 * h)
            self.assertAlmostEqual(float(A.dwprime_dlnD(tau, 1.0)) / num, 1.0, delta=1e-6)


class TestFiniteDifferences(unittest.TestCase):
    D = 2e-3                                          # 1/s
    TAUS = np.array([0.005, 0.025, 0.1, 0.5, 1.5])

    def errors(self, nx):
        times = self.TAUS / self.D
        x, W = A.solve_fd(self.D, times, nx=nx, nt=nx)
        ew = max(np.max(np.abs(W[k] - A.profile(x, times[k], self.D))) for k in range(len(times)))
        ewp = np.max(np.abs(A.fd_wprime(x, W) - A.wprime(times, self.D)))
        return ew, ewp

    def test_grid_convergence(self):
        # second order in dx and dt (nt = nx): halving both divides the errors by 4;
        # at nx = nt = 400 the profile is within 1e-4 of eq. (16), W' within 2e-5
        # of eq. (17) (measured 8.1e-5 and 1.1e-5)
        e100, e200, e400 = self.errors(100), self.errors(200), self.errors(400)
        self.assertLess(e400[0], 1e-4)
        self.assertLess(e400[1], 2e-5)
        for a, b in ((e100, e200), (e200, e400)):
            for k in (0, 1):
                self.assertGreater(a[k] / b[k], 3.3)
                self.assertLess(a[k] / b[k], 4.7)

    def test_thomas_fallback_same(self):
        times = np.array([0.0, 3.0, 40.0])
        x, W1 = A.solve_fd(self.D, times, nx=40, nt=30)
        saved = sys.modules.get("scipy.linalg", "absent")
        sys.modules["scipy.linalg"] = None          # import raises ImportError
        try:
            _, W2 = A.solve_fd(self.D, times, nx=40, nt=30)
        finally:
            if saved == "absent":
                del sys.modules["scipy.linalg"]
            else:
                sys.modules["scipy.linalg"] = saved
        self.assertLess(np.max(np.abs(W1 - W2)), 1e-13)
        self.assertTrue(np.all(W1[0, :-1] == 0.0))


class TestFitDiffusion(unittest.TestCase):
    D = 1e-3                                   # 1/s
    T = np.linspace(0.0, 2000.0, 21)           # s, D t up to 2
    SIGMA = 0.005

    def data(self, seed):
        rng = np.random.default_rng(seed)
        W = A.wprime(self.T, self.D) + rng.normal(0.0, self.SIGMA, len(self.T))
        W[0] = 0.0
        return W

    def test_recovered_within_interval(self):
        # 21 points, noise 0.005: the spread of D is about 2.8 % (300 seeds), so
        # 10 % is 3.5 of it
        for seed in (1, 2, 3, 4, 5):
            f = A.fit_diffusion(self.T, self.data(seed))
            self.assertLess(abs(f["D"] / self.D - 1.0), 0.10, seed)
            self.assertTrue(f["ci"][0] < self.D < f["ci"][1], (seed, f["ci"]))
            self.assertTrue(f["ci_profile"][0] < self.D < f["ci_profile"][1], seed)
            self.assertTrue(f["ci"][0] < f["D"] < f["ci"][1])
            np.testing.assert_allclose(f["residuals"], self.data(seed) - A.wprime(self.T, f["D"]))

    def test_interval_coverage(self):
        # 95 % intervals over 300 seeds: the binomial spread is 1.3 %
        n, inside, inside_p, s = 300, 0, 0, []
        for seed in range(100, 100 + n):
            f = A.fit_diffusion(self.T, self.data(seed))
            inside += f["ci"][0] <= self.D <= f["ci"][1]
            inside_p += f["ci_profile"][0] <= self.D <= f["ci_profile"][1]
            s.append(f["s"])
        for c in (inside / n, inside_p / n):
            self.assertGreater(c, 0.915)
            self.assertLess(c, 0.985)
        # the residual standard error estimates the noise: 19 noisy residuals
        # (the t = 0 point is exact) over n - 1 = 20 give a mean of 0.96 sigma
        # (measured 0.970; the spread of the mean over 300 seeds is 0.009)
        self.assertAlmostEqual(np.mean(s) / self.SIGMA, 0.96, delta=0.03)

    def test_scale(self):
        # ln D is fitted: the same relative answer from 1e-9 to 1e4 1/s
        for D in (1e-9, 1e-3, 1e4):
            t = np.linspace(0.0, 2.0 / D, 15)
            f = A.fit_diffusion(t, A.wprime(t, D))
            self.assertAlmostEqual(f["D"] / D, 1.0, delta=1e-9)
            self.assertLess(f["ci"][1] / f["ci"][0] - 1.0, 1e-6)

    def test_short_series_only(self):
        # data on the short-time branch only: D = pi K^2 / 4 of the sqrt law
        t = np.linspace(1.0, 10.0, 10)
        W = 2.0 * np.sqrt(5e-5 * t / math.pi)
        self.assertAlmostEqual(A.fit_diffusion(t, W)["D"] / 5e-5, 1.0, delta=1e-9)

    def test_undetermined(self):
        with self.assertRaises(ValueError):
            A.fit_diffusion([0.0, 1.0], [0.0, 0.1])
        with self.assertRaises(ValueError):
            A.fit_diffusion([1.0, 2.0, 3.0], [0.5, 0.6, 0.7])


class TestGwyn(unittest.TestCase):
    def test_exact_power_law(self):
        t = np.linspace(0.0, 100.0, 11)
        for K, m in ((0.02, 0.4), (1e-4, 1.3), (0.3, 0.05)):
            g = A.fit_gwyn(t, K * t ** m)
            self.assertAlmostEqual(g["K"] / K, 1.0, delta=1e-10)
            self.assertAlmostEqual(g["m"], m, delta=1e-10)
            self.assertAlmostEqual(g["loglog"]["K"] / K, 1.0, delta=1e-10)
            self.assertAlmostEqual(g["loglog"]["m"], m, delta=1e-10)
            self.assertLess(g["rms"], 1e-12 * K * 100 ** m)

    def test_noisy_power_law_and_comparison(self):
        rng = np.random.default_rng(7)
        t = np.linspace(0.0, 400.0, 30)
        W = 0.01 * t ** 0.6 + rng.normal(0.0, 0.003, len(t))
        W[0] = 0.0
        g = A.fit_gwyn(t, W)
        self.assertTrue(g["ci_K"][0] < 0.01 < g["ci_K"][1])
        self.assertTrue(g["ci_m"][0] < 0.6 < g["ci_m"][1])
        d = A.fit_diffusion(t, W)
        self.assertEqual(A.compare(d, g)[0], "gwyn")
        # on diffusion data the diffusion model wins
        Wd = A.wprime(t, 2e-3) + rng.normal(0.0, 0.003, len(t))
        Wd[0] = 0.0
        self.assertEqual(A.compare(A.fit_diffusion(t, Wd), A.fit_gwyn(t, Wd))[0], "diffusion")


class TestTQuantile(unittest.TestCase):
    def test_table(self):
        table = {1: 12.7062, 2: 4.3027, 3: 3.1824, 5: 2.5706, 10: 2.2281, 30: 2.0423,
                 120: 1.9799}
        for nu, q in table.items():
            self.assertAlmostEqual(A.t_quantile(0.95, nu), q, delta=1e-4)
        try:
            from scipy.stats import t as student
        except ImportError:
            return
        # scipy's ppf is itself off by up to 8e-9 (nu = 40: its own cdf there
        # gives 0.9499999992, A&S and quadrature 0.95 to 2e-15)
        for nu in (1, 2, 3, 4, 7, 15, 40, 200):
            self.assertAlmostEqual(A.t_quantile(0.95, nu), student.ppf(0.975, nu), delta=2e-8)
            self.assertAlmostEqual(2.0 * student.cdf(A.t_quantile(0.95, nu), nu) - 1.0, 0.95,
                                   delta=1e-13)


def run_cli(*args, cwd=None):
    return subprocess.run([_util.PY, "-m", "granularpost.attrition"] + [str(a) for a in args],
                          capture_output=True, text=True, timeout=120, cwd=cwd)


class TestCommandLine(_util.TmpDirCase):
    def write(self, name, rows, units="time=min W=-", cols=("time", "W")):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as fh:
            fh.write("# synthetic W'(t)\n")
            if units:
                fh.write("# units: %s\n" % units)
            fh.write(",".join(cols) + "\n")
            for r in rows:
                fh.write(r + "\n")
        return path

    def test_fit(self):
        D = 2e-4
        tmin = np.linspace(0.0, 50.0, 26)          # minutes: the tool converts
        rng = np.random.default_rng(11)
        W = np.clip(A.wprime(60.0 * tmin, D) + rng.normal(0.0, 0.004, len(tmin)), 0.0, None)
        src = self.write("series.csv", ["%.6g,%.9g" % (a, b) for a, b in zip(tmin, W)])
        self.assertEqual(csvio.read_units(src)["time"], "min")
        png, js = os.path.join(self.tmp, "out", "fit.png"), os.path.join(self.tmp, "fit.json")
        r = run_cli("fit", src, "-o", png, "--json", js)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("D = ", r.stdout)
        self.assertIn("95 % interval", r.stdout)
        self.assertIn("Gwyn W' = K t^m", r.stdout)
        self.assertIn("better fit: diffusion model", r.stdout)
        self.assertIn("converted to s", r.stdout)
        with open(js) as fh:
            doc = json.load(fh)
        direct = A.fit_diffusion(60.0 * np.array([float("%.6g" % a) for a in tmin]),
                                 [float("%.9g" % b) for b in W])
        self.assertAlmostEqual(doc["diffusion"]["D"] / direct["D"], 1.0, delta=1e-9)
        lo, hi = doc["diffusion"]["ci"]
        self.assertTrue(lo < D < hi, (lo, hi))
        self.assertEqual(doc["units"]["D"], "1/s")
        self.assertEqual(len(doc["gwyn"]["residuals"]), len(tmin))
        self.assertEqual(doc["better"], "diffusion")
        self.assertGreater(os.path.getsize(png), 10000)

    def test_units(self):
        # the same series in s and fraction, in h and %, and without a units line
        t = np.linspace(0.0, 7200.0, 13)
        W = A.wprime(t, 3e-4)
        a = self.write("a.csv", ["%r,%r" % (x, y) for x, y in zip(t, W)], units="time=s W=-")
        b = self.write("b.csv", ["%r,%r" % (x / 3600.0, 100.0 * y) for x, y in zip(t, W)],
                       units="time=h W=%")
        c = self.write("c.csv", ["%r,%r" % (x, y) for x, y in zip(t, W)], units=None)
        out = []
        for src in (a, b, c):
            js = src + ".json"
            r = run_cli("fit", src, "--json", js)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            with open(js) as fh:
                out.append(json.load(fh)["diffusion"]["D"])
        for D in out:
            self.assertAlmostEqual(D / 3e-4, 1.0, delta=1e-9)
        self.assertIn("taken as s", r.stdout)

    def test_bad_input(self):
        good = ["0,0", "1,0.1", "2,0.15", "3,0.2"]
        cases = [
            ("missing file", None, [], ["nofile.csv", "no such file"]),
            ("missing column", good, ["--w-column", "Wx"], ["'Wx'", "--w-column", "time, W"]),
            ("missing time column", good, ["--time-column", "t"], ["'t'", "--time-column"]),
            ("two points", good[:2], [], ["2 data rows", "at least 3"]),
            ("negative time", ["-1,0", "1,0.1", "2,0.2"], [], ["'time'", "row 1", ">= 0"]),
            ("non-monotone", ["0,0", "2,0.1", "1,0.2"], [], ["'time'", "row 3", "increase"]),
            ("repeated time", ["0,0", "1,0.1", "1,0.2"], [], ["'time'", "increase"]),
            ("W = 1", ["0,0", "1,0.1", "2,1.0"], [], ["'W'", "row 3", "[0, 1)"]),
            ("W < 0", ["0,-0.01", "1,0.1", "2,0.2"], [], ["'W'", "row 1", "[0, 1)"]),
            ("not a number", ["0,0", "1,abc", "2,0.2"], [], ["'W'", "row 2", "'abc'"]),
            ("empty cell", ["0,0", "1,", "2,0.2"], [], ["'W'", "row 2"]),
            ("unknown unit", good, [], ["'furlong'", "'time'", "s, ms, min, h"]),
        ]
        for name, rows, extra, expect in cases:
            with self.subTest(name):
                d = os.path.join(self.tmp, name.replace(" ", "_"))
                os.makedirs(d)
                if rows is None:
                    src = os.path.join(d, "nofile.csv")
                else:
                    units = "time=furlong W=-" if name == "unknown unit" else "time=s W=-"
                    src = self.write(os.path.join(d, "in.csv"), rows, units=units)
                before = sorted(os.listdir(d))
                r = run_cli("fit", src, "-o", os.path.join(d, "fit.png"),
                            "--json", os.path.join(d, "fit.json"), *extra)
                self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
                self.assertEqual(r.stdout, "")
                self.assertIn(src, r.stderr)
                for e in expect:
                    self.assertIn(e, r.stderr)
                self.assertEqual(sorted(os.listdir(d)), before)

    def test_help(self):
        r = run_cli("fit", "--help")
        self.assertEqual(r.returncode, 0)
        self.assertIn("--time-column", r.stdout)


if __name__ == "__main__":
    unittest.main()
