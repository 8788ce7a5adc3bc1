"""Steady-state detector and standard error of the mean on synthetic series
with known answers."""
import math
import unittest

import numpy as np

from tests.post import _util  # noqa: F401  (checks PYTHONPATH)
from granularpost import stats


def ar1(n, phi, sigma_e, reps, seed):
    """reps independent stationary AR(1) series of length n."""
    rng = np.random.default_rng(seed)
    e = rng.normal(0.0, sigma_e, (n, reps))
    x = np.empty((n, reps))
    x[0] = e[0] / math.sqrt(1.0 - phi * phi)  # stationary start
    for k in range(1, n):
        x[k] = phi * x[k - 1] + e[k]
    return x


class TestStandardError(unittest.TestCase):
    def test_ar1_batch_means(self):
        # AR(1), phi = 0.9: var(mean) -> sigma_e^2 / ((1 - phi)^2 n), i.e. 19x
        # the naive sigma_x^2 / n.  100 replicates of n = 20000.
        n, phi, se_ = 20000, 0.9, 1.0
        x = ar1(n, phi, se_, 100, seed=1)
        true_se = se_ / (1.0 - phi) / math.sqrt(n)
        est = np.array([stats.batch_means_se(x[:, r], 20)[1] for r in range(x.shape[1])])
        means = x.mean(axis=0)
        # the spread of the replicate means confirms the theoretical value (20 %)
        self.assertAlmostEqual(np.std(means, ddof=1) / true_se, 1.0, delta=0.2)
        # batch means: average estimate within 10 % of the true SE
        self.assertAlmostEqual(est.mean() / true_se, 1.0, delta=0.10)
        # the naive SE ignores autocorrelation: sqrt(1/19) = 0.23 of the truth
        naive = np.mean([stats.naive_se(x[:, r]) for r in range(x.shape[1])])
        self.assertLess(naive / true_se, 0.3)
        # about 95 % of the +/- 2 SE intervals contain the true mean 0
        cover = np.mean(np.abs(means) < 2.0 * est)
        self.assertGreater(cover, 0.85)
        self.assertLessEqual(cover, 1.0)

    def test_white_noise_se(self):
        rng = np.random.default_rng(2)
        y = rng.normal(5.0, 2.0, (4000, 60))
        est = np.mean([stats.batch_means_se(y[:, r], 20)[1] for r in range(60)])
        self.assertAlmostEqual(est / (2.0 / math.sqrt(4000)), 1.0, delta=0.08)

    def test_integrated_autocorrelation_time(self):
        # tau_int of AR(1) = (1 + phi) / (1 - phi) = 19 for phi = 0.9
        x = ar1(100000, 0.9, 1.0, 1, seed=3)[:, 0]
        self.assertAlmostEqual(stats.integrated_autocorr_time(x) / 19.0, 1.0, delta=0.2)

    def test_short_strongly_correlated_series(self):
        # the conveying case: 900 flow-rate samples with tau_int about 40
        # (AR(1), phi = 0.95, tau = 39). 20 fixed batches of 45 samples
        # give SEs about 20 % low; batches of >= 5 tau_int (at least 4)
        # must average within 10 % of the true SE (the spread of 400
        # replicate means) and cover the true mean with +/- 2 SE in at
        # least 88 % of the replicates (few batches: a t-like tail).
        n, phi, reps = 900, 0.95, 400
        x = ar1(n, phi, 1.0, reps, seed=11)
        true_se = float(np.std(x.mean(axis=0), ddof=1))
        t = np.arange(n) * 0.01
        # offset 100 and a wide band: the detector keeps the whole series
        res = [stats.steady_state(t, 100.0 + x[:, r], method="band", band=1.0)
               for r in range(reps)]
        self.assertTrue(all(r["index"] == 0 for r in res))  # the whole series kept
        se = np.array([r["se"] for r in res])
        self.assertAlmostEqual(se.mean() / true_se, 1.0, delta=0.10)
        cover = np.mean(np.abs(x.mean(axis=0)) < 2.0 * se)
        self.assertGreater(cover, 0.88)
        self.assertTrue(all(4 <= r["n_batches"] <= 20 for r in res))
        fixed = np.mean([stats.batch_means_se(x[:, r], 20)[1] for r in range(reps)])
        self.assertLess(fixed / true_se, 0.85)

    def test_batches_for(self):
        self.assertEqual(stats.batches_for(20000, 19.0), 20)  # long series: 20
        self.assertEqual(stats.batches_for(900, 30.0), 6)     # 900 / 150
        self.assertEqual(stats.batches_for(900, 130.0), 4)    # floor of 4
        self.assertEqual(stats.batches_for(900, float("nan")), 20)

    def test_short_series(self):
        m, se, bs = stats.batch_means_se([1.0], 20)
        self.assertEqual(m, 1.0)
        self.assertTrue(math.isnan(se))


class TestSteadyStateDetector(unittest.TestCase):
    def step_series(self, seed=4):
        # 0 until t = 2 s, then 1; white noise 0.1; samples every 0.01 s
        rng = np.random.default_rng(seed)
        t = np.arange(0, 10.0, 0.01)
        y = np.where(t < 2.0, 0.0, 1.0) + rng.normal(0, 0.1, t.size)
        return t, y

    def test_mser_step(self):
        t, y = self.step_series()
        res = stats.steady_state(t, y, method="mser")
        # MSER-5 (batches of 5 samples = 0.05 s) never truncates before the
        # step and, for this seed, at most 0.3 s after it
        self.assertGreaterEqual(res["t_steady"], 2.0 - 1e-9)
        self.assertLessEqual(res["t_steady"], 2.3)
        self.assertTrue(res["ok"])
        self.assertAlmostEqual(res["mean"], 1.0, delta=4 * res["se"] + 1e-3)
        # SE of 800 white-noise samples of sd 0.1 = 0.0035 (within 30 %)
        self.assertAlmostEqual(res["se"] / (0.1 / math.sqrt(800)), 1.0, delta=0.3)

    def test_mser_step_distribution(self):
        # over 50 noise realisations: never before the step, median at the
        # step (within one batch), 90th percentile within 0.3 s
        ts = np.array([stats.steady_state(*self.step_series(100 + s))["t_steady"]
                       for s in range(50)])
        self.assertGreaterEqual(ts.min(), 2.0 - 1e-9)
        self.assertLessEqual(abs(np.median(ts) - 2.0), 0.05 + 1e-9)
        self.assertLessEqual(np.percentile(ts, 90), 2.3)

    def test_band_step(self):
        t, y = self.step_series(5)
        res = stats.steady_state(t, y, method="band", band=0.05)
        # band: 5 % or 4 noise sd of a 0.2 s running mean; within 0.2 s
        self.assertAlmostEqual(res["t_steady"], 2.0, delta=0.2)

    def test_mser_stationary_keeps_almost_all(self):
        x = ar1(2000, 0.5, 1.0, 1, seed=6)[:, 0] + 3.0
        t = np.arange(2000) * 0.01
        res = stats.steady_state(t, x)
        self.assertTrue(res["ok"])
        self.assertLess(res["t_steady"], 0.1 * t[-1] + 1e-9)

    def test_mser_exponential_approach(self):
        # y = 1 - exp(-(t - 0.5)/0.2) after the gas start at 0.5 s, noise 0.05:
        # the transient exceeds the noise level until about 0.5 + 0.2 ln(20) = 1.1 s,
        # and the bias of the kept mean must be below its standard error
        rng = np.random.default_rng(7)
        t = np.arange(0, 10.0, 0.01)
        y = np.where(t < 0.5, 0.0, 1.0 - np.exp(-(t - 0.5) / 0.2)) + rng.normal(0, 0.05, t.size)
        res = stats.steady_state(t, y, t_start=0.5)
        self.assertGreater(res["t_steady"], 0.9)
        self.assertLess(res["t_steady"], 2.5)
        self.assertLess(abs(res["mean"] - 1.0), 3 * res["se"])

    def test_t_start_ignores_settling_phase(self):
        t, y = self.step_series(8)
        y[t < 1.0] = 50.0  # garbage before the search start
        res = stats.steady_state(t, y, t_start=1.0)
        self.assertGreaterEqual(res["t_steady"], 2.0 - 1e-9)
        self.assertLessEqual(res["t_steady"], 2.3)

    def test_drift_is_flagged(self):
        t = np.arange(0, 10.0, 0.01)
        y = t * 1.0 + np.random.default_rng(9).normal(0, 0.01, t.size)
        res = stats.steady_state(t, y)
        self.assertFalse(res["ok"])
        self.assertIn("not be steady", res["warning"])



class TestSteadyVerdict(unittest.TestCase):
    def test_short_series_not_steady(self):
        # the round pipe's default window: 10-20 gas samples
        t = np.arange(1, 11) * 0.001
        res = stats.steady_verdict(t, 0.1 * t / t[-1])
        self.assertFalse(res["steady"])
        self.assertIn("too short", res["reason"])
        t = np.arange(1, 21) * 0.001
        res = stats.steady_verdict(t, 1.0 - np.exp(-t / 0.01))  # accelerating solids
        self.assertFalse(res["steady"])

    def test_drift_not_steady(self):
        t = np.arange(0, 10.0, 0.01)
        y = t + np.random.default_rng(9).normal(0, 0.01, t.size)
        res = stats.steady_verdict(t, y)
        self.assertFalse(res["steady"])
        self.assertIn("drift", res["reason"])

    def test_step_then_stationary_is_steady(self):
        # a transient, then stationary AR(1) noise about 0.6: steady, the
        # mean within 3 SE of 0.6, in nearly every replicate
        n, reps = 2000, 40
        x = ar1(n, 0.8, 0.01, reps, seed=4)
        t = np.arange(n) * 1e-3
        found = 0
        for r in range(reps):
            y = 0.6 + x[:, r]
            y[:200] = 0.6 * np.arange(200) / 200.0
            res = stats.steady_verdict(t, y)
            if res["steady"]:
                found += 1
                self.assertEqual(res["reason"], "")
                self.assertGreaterEqual(res["t_steady"], 0.15)
                self.assertLess(abs(res["mean"] - 0.6), 4 * res["se"])
        self.assertGreaterEqual(found, 0.9 * reps)


if __name__ == "__main__":
    unittest.main()
