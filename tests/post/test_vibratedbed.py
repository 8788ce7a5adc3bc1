"""The vibrated bed's measures (granularpost.vibratedbed, SPEC 7 F) on
synthetic data with known answers: each test states its tolerance and why."""
import json
import math
import os
import subprocess
import unittest

import numpy as np

from tests.post import _util

from granularpost import caseio, references
from granularpost import vibratedbed as vb


class WindowVolume(unittest.TestCase):
    R = 0.5e-3

    def test_full_sphere(self):
        # a window holding the whole sphere: 4/3 pi r^3 to rounding
        v = vb.cap_volume(0.0, self.R, -1e-3, 1e-3)
        self.assertLess(abs(v / (4 / 3 * math.pi * self.R ** 3) - 1), 1e-14)

    def test_caps_against_closed_form(self):
        # a cap of height h: pi h^2 (3 r - h) / 3; from both sides
        for h in np.linspace(0, 2 * self.R, 11):
            cap = math.pi * h * h * (3 * self.R - h) / 3
            top = vb.cap_volume(0.0, self.R, self.R - h, 5e-3)
            bottom = vb.cap_volume(0.0, self.R, -5e-3, -self.R + h)
            self.assertLess(abs(top - cap), 1e-15 * self.R ** 3 + 1e-13 * cap)
            self.assertLess(abs(bottom - cap), 1e-15 * self.R ** 3 + 1e-13 * cap)

    def test_inner_slab_and_partition(self):
        # slab |s| < a through the centre: pi (2 a r^2 - 2 a^3 / 3)
        a = 0.3e-3
        v = vb.cap_volume(1e-3, self.R, 1e-3 - a, 1e-3 + a)
        self.assertLess(abs(v / (math.pi * (2 * a * self.R ** 2 - 2 * a ** 3 / 3)) - 1), 1e-13)
        # 2 mm slices of random spheres add up to the spheres' volume
        rng = np.random.default_rng(0)
        z = rng.uniform(2e-3, 18e-3, (3, 50))
        st = vb.space_time(z, np.full(50, self.R), np.arange(0, 0.0201, 2e-3), 0.02, 1e-3)
        solid = st.sum(axis=1) * 2e-3 * 0.02 * 1e-3
        np.testing.assert_allclose(solid, 50 * 4 / 3 * math.pi * self.R ** 3, rtol=1e-12)

    def test_space_time_against_every_cut(self):
        # the diagram evaluates only the edges a sphere reaches: the same
        # as cutting every sphere with every slice (to 1e-12), spheres
        # sticking out of the range included, unequal slices, two radii
        rng = np.random.default_rng(1)
        z = rng.uniform(-2e-3, 22e-3, (7, 60))
        r = np.where(np.arange(60) % 2, self.R, 1.6 * self.R)
        edges = np.array([0, 1e-3, 2.5e-3, 4e-3, 6e-3, 8e-3, 10e-3, 12e-3, 15e-3, 20e-3])
        st = vb.space_time(z, r, edges, 0.02, 1e-3, chunk=3)
        brute = np.array([[vb.cap_volume(z[f], r, a, b).sum() for a, b in zip(edges[:-1],
                                                                            edges[1:])]
                          for f in range(7)]) / (np.diff(edges) * 0.02 * 1e-3)
        np.testing.assert_allclose(st, brute, rtol=1e-12, atol=1e-14)

    def test_window_fraction_and_velocity(self):
        # one bead centred in a 2 mm x 2 cm x 1 mm window: phi = V_p / 4e-8
        # m^3; the velocity is the volume-weighted mean of the beads cut
        z = np.array([[0.05, 0.05 + 1e-3]])  # second bead: half inside
        vz = np.array([[0.1, -0.3]])
        phi, v = vb.window_series(z, vz, np.full(2, self.R), 0.049, 0.051, 0.02, 1e-3)
        vp = 4 / 3 * math.pi * self.R ** 3
        self.assertAlmostEqual(phi[0], 1.5 * vp / 4e-8, delta=1e-13)
        self.assertAlmostEqual(v[0], (0.1 * vp - 0.3 * vp / 2) / (1.5 * vp), delta=1e-13)
        phi, v = vb.window_series(z, vz, np.full(2, self.R), 0.2, 0.202, 0.02, 1e-3)
        self.assertEqual(phi[0], 0.0)
        self.assertTrue(np.isnan(v[0]))


def periodic(theta):
    return 0.4 + 0.05 * np.sin(theta) + 0.02 * np.sin(2 * theta + 1.0)


class PhaseAverage(unittest.TestCase):
    def check(self, f, phase, seed):
        # 5 s of start-up (a decaying offset that matching must leave out),
        # then the periodic signal in white noise of sd 0.05, sampled every
        # 0.01 s; 20 windows of 3 s
        rng = np.random.default_rng(seed)
        t = np.arange(0, 70, 0.01)
        th = 2 * math.pi * f * t + phase
        y = periodic(th) + 0.3 * np.exp(-t) * (t < 5) + rng.normal(0, 0.05, len(t))
        pa = vb.phase_average(t, y, f, phase, t_discard=5.0)
        self.assertEqual(pa["n_windows"], 20)
        np.testing.assert_allclose(np.diff(pa["starts"]), pa["length"], rtol=1e-12)
        # every window starts at drive phase 0
        self.assertLess(np.max(np.abs(np.sin(2 * math.pi * f * pa["starts"] + phase))), 1e-9)
        truth = periodic(pa["phase"])
        zs = (pa["mean"] - truth) / pa["se"]
        # the SE is that of 20 windows: the z-scores are about N(0, 1) (t
        # with 19 dof: sd 1.05): rms within 0.8-1.3 over the 300 phases,
        # none beyond 5; the SE itself near 0.05 / sqrt(20)
        self.assertLess(abs(np.sqrt(np.mean(zs ** 2)) - 1.05), 0.25)
        self.assertLess(np.max(np.abs(zs)), 5.0)
        if pa["method"] == "samples":
            self.assertLess(abs(np.median(pa["se"]) / (0.05 / math.sqrt(20)) - 1), 0.1)
        else:
            # interpolation between two noisy samples averages them: the SE
            # is lower (w^2 + (1 - w)^2 of the variance, 2/3 on average)
            self.assertLess(abs(np.median(pa["se"]) / (0.05 * math.sqrt(2 / 3) / math.sqrt(20))
                                - 1), 0.1)
        return pa

    def test_samples_at_2hz(self):
        pa = self.check(2.0, 0.7, 1)
        self.assertEqual(pa["method"], "samples")
        self.assertAlmostEqual(pa["length"], 3.0, places=12)

    def test_samples_at_3hz(self):
        # the period (1/3 s) is not a whole number of samples, 3 s is
        self.assertEqual(self.check(3.0, 2.0, 2)["method"], "samples")

    def test_interpolated_at_2p1hz(self):
        # 6 periods = 2.857 s: not a whole number of samples
        pa = self.check(2.1, 0.0, 3)
        self.assertEqual(pa["method"], "interp")

    def test_unmatched_would_fail(self):
        # the test can fail: the same windows against the wrong phase (a
        # quarter period off) give an rms z-score of about 5, not 1
        rng = np.random.default_rng(4)
        t = np.arange(0, 70, 0.01)
        y = periodic(2 * math.pi * 2 * t) + rng.normal(0, 0.05, len(t))
        pa = vb.phase_average(t, y, 2.0, 0.0, 5.0)
        zs = (pa["mean"] - periodic(pa["phase"] + math.pi / 2)) / pa["se"]
        self.assertGreater(np.sqrt(np.mean(zs ** 2)), 3)

    def test_too_short(self):
        t = np.arange(0, 8, 0.01)
        with self.assertRaises(ValueError):
            vb.phase_average(t, np.sin(t), 2.0, 0.0, 5.0)


class Spectrum(unittest.TestCase):
    def test_harmonics_and_an_alien(self):
        # drive 2 Hz: amplitudes 0.05, 0.02, 0.01 at 1-3 f, and 0.03 at
        # 7.1 Hz (not a harmonic, clear of the harmonics' Hann lobes), white
        # noise 0.01 (PSD 2e-6 /Hz against 1e-4 at the weakest harmonic's
        # peak); 20 windows of 3 s:
        # df = 1/3 Hz. Peaks at n f to a tenth of df (all on bins), each
        # peak's power (three bins, background removed) within 10 % of a^2/2
        rng = np.random.default_rng(5)
        f = 2.0
        t = np.arange(0, 65, 0.01)
        th = 2 * math.pi * f * t
        y = (0.05 * np.sin(th) + 0.02 * np.sin(2 * th + 1) + 0.01 * np.sin(3 * th)
             + 0.03 * np.sin(2 * math.pi * 7.1 * t) + rng.normal(0, 0.01, len(t)))
        pa = vb.phase_average(t, y, f, 0.0, 5.0)
        sp = vb.power_spectrum(pa["rows"], 0.01)
        self.assertAlmostEqual(sp["df"], 1 / 3, places=12)
        # Parseval: the PSD integrates to the variance (within the spread of
        # 20 segments' variance estimates, 5 %)
        var = np.mean(np.var(pa["rows"], axis=1))
        self.assertLess(abs(np.sum(sp["psd"]) * sp["df"] / var - 1), 0.05)
        pk = vb.spectral_peaks(sp, f)
        by_n = {p["harmonic"]: p for p in pk}
        for n, a in ((1, 0.05), (2, 0.02), (3, 0.01)):
            self.assertIn(n, by_n)
            self.assertLess(abs(by_n[n]["frequency"] - n * f), 0.1 * sp["df"])
            self.assertLess(abs(by_n[n]["power"] / (a * a / 2) - 1), 0.1)
        alien = [p for p in pk if abs(p["frequency"] - 7.1) < sp["df"]]
        self.assertEqual(len(alien), 1)
        self.assertIsNone(alien[0]["harmonic"])
        self.assertEqual(pk[0]["harmonic"], 1)

    def test_noise_alone_has_no_peak(self):
        rng = np.random.default_rng(6)
        sp = vb.power_spectrum(rng.normal(0, 1, (20, 300)), 0.01)
        self.assertEqual(vb.spectral_peaks(sp, 2.0), [])


class Temperature(unittest.TestCase):
    def field(self, groups=None, seed=7):
        # 500 frames of 400 beads uniform over a 2 cm x 2 cm region: 10 x
        # 20 cells of 2 mm x 1 mm, about 1000 samples a cell. Cell means
        # vary with position; the fluctuations are Gaussian with sd growing
        # with height
        rng = np.random.default_rng(seed)
        nf, n = 500, 400
        x = rng.uniform(0, 0.02, (nf, n))
        z = rng.uniform(0, 0.02, (nf, n))
        su, sv = 0.01 * (1 + 50 * z), 0.02 * (1 + 50 * z)
        u = 0.05 * np.sin(300 * x) + su * rng.normal(size=(nf, n))
        v = 0.1 * z / 0.02 + sv * rng.normal(size=(nf, n))
        if groups is not None:
            v = v + 0.08 * np.cos(2 * math.pi * (groups[:, None] + 0.5) / 8)
        return x, z, u, v

    def expected(self, xe, ze):
        zc = 0.5 * (ze[1:] + ze[:-1])
        # cell-average of (su^2 + sv^2)/2 over the cell's height
        z0, z1 = ze[:-1], ze[1:]

        def mean_sq(c):  # mean of (c (1 + 50 z))^2 over [z0, z1]
            return c * c * ((1 + 50 * z1) ** 3 - (1 + 50 * z0) ** 3) / (150 * (z1 - z0))
        return 0.5 * (mean_sq(0.01) + mean_sq(0.02)), zc

    def test_known_fluctuations(self):
        x, z, u, v = self.field()
        xe, ze = np.arange(0, 0.02001, 1e-3), np.arange(0, 0.02001, 2e-3)
        gt = vb.granular_temperature(x, z, u, v, xe, ze, n_min=20)
        self.assertEqual(gt["T"].shape, (10, 20))
        T0, _ = self.expected(xe, ze)
        # the cell-dependent means inside one cell (u varies by up to 0.015
        # m/s across a 1 mm cell, v by 0.01 m/s over 2 mm) add their own
        # variance: known, (du^2 + dv^2)/24 for a linear ramp of width du
        dv = 0.1 / 0.02 * 2e-3
        xc = gt["xc"]
        du = 0.05 * 300 * np.cos(300 * xc) * 1e-3
        Texp = T0[:, None] + 0.5 * (du[None, :] ** 2 + dv ** 2) / 12
        Texp *= 1 - 1 / gt["N"]
        # relative SE of T from N samples of two Gaussian components of sd
        # ratio 1:2: sqrt(2 (1 + 16) / (25 N)); every cell within 4.5 SE,
        # rms z within 0.7-1.3
        se = Texp * np.sqrt(2 * (1 + 16) / 25 / gt["N"])
        zs = (gt["T"] - Texp) / se
        self.assertLess(np.max(np.abs(zs)), 4.5)
        self.assertLess(abs(np.sqrt(np.mean(zs ** 2)) - 1), 0.3)
        # the height profile pools the row
        row = np.sum(gt["T"] * gt["N"], axis=1) / np.sum(gt["N"], axis=1)
        np.testing.assert_allclose(gt["T_height"], row, rtol=1e-12)
        # about the global mean instead, T would be far higher: the cell
        # means matter (the test can fail)
        glob_T = 0.5 * (np.var(u) + np.var(v))
        self.assertGreater(glob_T, 1.5 * np.max(Texp))

    def test_mask(self):
        x, z, u, v = self.field()
        xe, ze = np.arange(0, 0.02001, 1e-3), np.arange(0, 0.02001, 2e-3)
        gt = vb.granular_temperature(x[:5], z[:5], u[:5], v[:5], xe, ze, n_min=12)
        self.assertTrue(np.all(np.isnan(gt["T"][gt["N"] < 12])))
        self.assertTrue(np.all(np.isfinite(gt["T"][gt["N"] >= 12])))
        self.assertGreater(np.sum(gt["N"] < 12), 10)

    def test_phase_groups(self):
        # a mean vertical velocity oscillating with the drive: 8 phase bins
        # take it out; without them it adds the oscillation's variance
        # (0.08^2/2 on v, /2 for T)
        groups = np.arange(500) % 8
        x, z, u, v = self.field(groups=groups.astype(float))
        xe, ze = np.arange(0, 0.02001, 1e-3), np.arange(0, 0.02001, 2e-3)
        with_g = vb.granular_temperature(x, z, u, v, xe, ze, groups=groups)
        without = vb.granular_temperature(x, z, u, v, xe, ze)
        osc = 0.5 * np.mean(0.08 ** 2 * np.cos(2 * math.pi * (np.arange(8) + 0.5) / 8) ** 2)
        base = vb.granular_temperature(*self.field(), xe, ze)
        # grouped equals the field without the oscillation within 3 % (the
        # estimator's (N - 8)/N and the 8 group means' noise, rows of 20000
        # samples); ungrouped is higher by osc within 4 SE of the
        # oscillation-noise cross term, sd_osc sd_v / sqrt(N_row)
        np.testing.assert_allclose(with_g["T_height"], base["T_height"], rtol=0.03)
        se = math.sqrt(2 * osc) * 0.02 * (1 + 50 * base["zc"]) / np.sqrt(base["N_height"])
        self.assertTrue(np.all(np.abs(without["T_height"] - base["T_height"] - osc) < 4 * se))


class Bands(unittest.TestCase):
    def wave(self, lam, f, up=True, seed=8, noise=0.03):
        rng = np.random.default_rng(seed)
        dz, dt = 2e-3, 0.01
        z = (np.arange(50) + 0.5) * dz  # 10 cm of bed
        t = np.arange(0, 6, dt)
        s = 1 if up else -1
        phi = (0.5 - 0.2 * z[None, :] + 0.08 * np.cos(2 * math.pi * (z[None, :] / lam
                                                                    - s * f * t[:, None]))
               + rng.normal(0, noise, (len(t), len(z))))
        return phi, dz, dt

    def test_travelling_up(self):
        # lambda 17 mm (5.9 bands in 10 cm), 2 Hz, upward; a static
        # density gradient and noise: lambda within 1 %, f within 1 %
        phi, dz, dt = self.wave(0.017, 2.0)
        bw = vb.band_wavelength(phi, dz, dt)
        self.assertLess(abs(bw["wavelength"] / 0.017 - 1), 0.01)
        self.assertLess(abs(bw["frequency"] / 2.0 - 1), 0.01)
        self.assertEqual(bw["direction"], "up")
        self.assertGreater(bw["up_fraction"], 0.95)
        self.assertLess(abs(bw["speed"] / (0.017 * 2.0) - 1), 0.02)

    def test_travelling_down(self):
        phi, dz, dt = self.wave(0.031, 3.0, up=False)
        bw = vb.band_wavelength(phi, dz, dt)
        self.assertLess(abs(bw["wavelength"] / 0.031 - 1), 0.01)
        self.assertEqual(bw["direction"], "down")
        self.assertLess(bw["speed"], 0)

    def test_wavenumber_scale(self):
        # L = sqrt(A v_t / (rho_p g)) with the Di Felice terminal velocity
        # of the repository's reference (1 mm glass in water)
        L, vt = vb.scaling_length(1e-3, 2500, 1000, 1e-3, g=9.81)
        self.assertAlmostEqual(vt, references.terminal_slip(1e-3, 2500, 1000, 1e-3, g=9.81),
                               places=14)
        self.assertAlmostEqual(L, math.sqrt(0.05 * vt / (2500 * 9.81)), places=15)
        self.assertAlmostEqual(vb.wavenumber(0.01, 1e-3, 2500, 1000, 1e-3, g=9.81),
                               2 * math.pi * L / 0.01, places=12)


class Dispersion(unittest.TestCase):
    DS = (2e-7, 5e-7, 1e-6)

    def walks(self, seed, n_per=100, dt=0.01, T=30.0):
        # three groups of Gaussian random walks of known D, started 10 cm
        # apart (5, 15, 25 cm): over 30 s the rms excursion is at most
        # sqrt(2 D T) = 0.8 cm, so a group's walkers stay in their 10 cm
        # starting-height bin
        rng = np.random.default_rng(seed)
        nf = int(round(T / dt)) + 1
        cols = []
        for k, D in enumerate(self.DS):
            steps = rng.normal(0, math.sqrt(2 * D * dt), (nf - 1, n_per))
            z0 = 0.05 + 0.1 * k + rng.uniform(-0.01, 0.01, n_per)
            cols.append(z0 + np.vstack([np.zeros(n_per), np.cumsum(steps, axis=0)]))
        return np.hstack(cols), dt

    def test_known_d_per_height(self):
        zscores = []
        for seed in range(6):
            z, dt = self.walks(seed)
            md = vb.msd_by_height(z, dt, [0, 0.1, 0.2, 0.3], max_lag=3.0, fit_lags=(0.5, 2.0),
                                  origin_every=0.1, n_boot=200, seed=seed)
            np.testing.assert_allclose(md["centres"], [0.05, 0.15, 0.25])
            zscores += list((md["D"] - np.array(self.DS)) / md["D_se"])
            # within 4 bootstrap SE each time
            self.assertTrue(np.all(np.abs(md["D"] - self.DS) < 4 * md["D_se"]), (md["D"],
                                                                                  md["D_se"]))
            # the bootstrap SE is a few per cent of D, not 0, not all of it
            self.assertTrue(np.all((md["D_se"] > 0.005 * np.array(self.DS))
                                   & (md["D_se"] < 0.2 * np.array(self.DS))))
        # over 18 estimates the bootstrap SE is the right size: rms z-score
        # within 0.5-1.6 (the chi distribution of 18 dof spans 0.7-1.3)
        self.assertLess(abs(np.sqrt(np.mean(np.square(zscores))) - 1), 0.55)

    def test_msd_linear_and_origin(self):
        z, dt = self.walks(11)
        md = vb.msd_by_height(z, dt, [0, 0.1, 0.2, 0.3], 3.0, (0.5, 2.0), 0.1, n_boot=20)
        self.assertEqual(md["msd"][0, 0], 0.0)
        # MSD(3 s) about 2 D 3 s within 15 % (the MSD at one lag is noisier)
        np.testing.assert_allclose(md["msd"][:, -1], 2 * np.array(self.DS) * 3.0, rtol=0.15)

    def test_empty_bin(self):
        z, dt = self.walks(12, n_per=20)
        md = vb.msd_by_height(z, dt, [0, 0.1, 0.2, 0.3, 0.4], 1.0, (0.2, 1.0), 0.5, n_boot=10)
        self.assertTrue(np.isnan(md["D"][3]))
        self.assertEqual(md["n_particles"][3], 0)


class Localisation(unittest.TestCase):
    def test_caged_circle(self):
        # a bead circling at radius a: R_g = a for whole turns
        t = np.arange(0, 6, 0.01)
        a = 0.7e-3
        rg = vb.radius_of_gyration(0.01 + a * np.cos(2 * math.pi * t), 0.03 + a *
                                   np.sin(2 * math.pi * t))
        self.assertAlmostEqual(float(rg), a, delta=1e-12)

    def test_random_walk(self):
        # E[R_g^2] = 2 D T / 3 (D in each direction); 400 walkers over
        # 6 and 60 s: the mean R_g^2 within 10 % (its relative SE is about
        # 3 %), and the 60 s / 6 s ratio of the rms R_g near sqrt(10)
        rng = np.random.default_rng(13)
        D, dt = 1e-6, 0.01
        n = 6001
        x = np.cumsum(rng.normal(0, math.sqrt(2 * D * dt), (n, 400)), axis=0)
        z = np.cumsum(rng.normal(0, math.sqrt(2 * D * dt), (n, 400)), axis=0)
        r6 = vb.radius_of_gyration(x[:601], z[:601])
        r60 = vb.radius_of_gyration(x, z)
        self.assertLess(abs(np.mean(r6 ** 2) / (2 * D * 6 / 3) - 1), 0.1)
        self.assertLess(abs(np.mean(r60 ** 2) / (2 * D * 60 / 3) - 1), 0.1)
        self.assertLess(abs(math.sqrt(np.mean(r60 ** 2) / np.mean(r6 ** 2)) / math.sqrt(10) - 1),
                        0.1)


class BaseDrive(unittest.TestCase):
    def record(self, f, A, phase, noise, seed=0, T=65.0):
        t = np.arange(0, T, 0.01)
        rng = np.random.default_rng(seed)
        return t, 0.004 + A * np.sin(2 * math.pi * f * t + phase) + rng.normal(0, noise, len(t))

    def test_clean(self):
        # the acceptance: frequency and amplitude to 1e-6 relative (measured
        # about 1e-15); also off the sampling grid's harmonics (2.37 Hz)
        for f in (1.0, 2.0, 3.0, 2.37):
            t, z = self.record(f, 1.5e-3, 0.9, 0.0)
            r = vb.fit_harmonic(t, z)
            self.assertLess(abs(r["frequency"] / f - 1), 1e-6)
            self.assertLess(abs(r["amplitude"] / 1.5e-3 - 1), 1e-6)
            self.assertLess(abs(r["mean"] - 0.004), 1e-9)
            self.assertLess(abs((r["phase"] - 0.9 + math.pi) % (2 * math.pi) - math.pi), 1e-6)

    def test_noisy(self):
        # white noise of 15 um (1 % of A) on 65 s at 100 Hz: the fit's SEs
        # are the Cramer-Rao bounds (f: 7e-7 relative, A: 1.8e-4), and the
        # errors over 20 records match them (rms z within 0.6-1.4)
        zf, za = [], []
        for seed in range(20):
            t, z = self.record(2.0, 1.5e-3, 0.3, 15e-6, seed)
            r = vb.fit_harmonic(t, z)
            N, T = len(t), t[-1] - t[0]
            crlb_f = math.sqrt(6) * 15e-6 / (math.pi * 1.5e-3 * T * math.sqrt(N))
            self.assertLess(abs(r["frequency_se"] / crlb_f - 1), 0.1)
            self.assertLess(abs(r["amplitude_se"] / (15e-6 * math.sqrt(2 / N)) - 1), 0.1)
            zf.append((r["frequency"] - 2.0) / r["frequency_se"])
            za.append((r["amplitude"] - 1.5e-3) / r["amplitude_se"])
        for zs in (zf, za):
            self.assertLess(abs(math.sqrt(np.mean(np.square(zs))) - 1), 0.4)
            self.assertLess(np.max(np.abs(zs)), 4)

    def test_chain_on_the_base(self):
        # the base's record through the same chain as the windows: the
        # phase average is the sinusoid, the spectrum's strongest peak the
        # fundamental, no harmonic above the background
        t, z = self.record(3.0, 1.5e-3, 0.0, 0.0)
        r = vb.fit_harmonic(t, z)
        pa = vb.phase_average(t, z, r["frequency"], r["phase"], 5.0)
        amp = vb.harmonic_amplitudes(pa["tau"], pa["mean"], r["frequency"])
        self.assertLess(abs(amp[0][0] / 1.5e-3 - 1), 1e-9)
        self.assertLess(amp[1][0], 1e-9 * 1.5e-3)
        pk = vb.spectral_peaks(vb.power_spectrum(pa["rows"], 0.01), r["frequency"])
        self.assertEqual(pk[0]["harmonic"], 1)
        self.assertLess(abs(pk[0]["frequency"] - 3.0), 1e-6)


def synthetic_case(case, f=2.0, A=1.5e-3, T=8.0, n=120, base_file="base.dat"):
    """A small vibrated-bed case: n beads in a 2 cm x 1 mm channel, each
    oscillating with the base plus its own random walk, dumps every 0.01 s
    (DEM step 1e-4 s), the base's record as fix print writes it."""
    rng = np.random.default_rng(21)
    every = 100  # DEM steps of 1e-4 s a dump
    nf = int(round(T / 0.01)) + 1
    t = np.arange(nf) * 0.01
    x0 = rng.uniform(0.5e-3, 19.5e-3, n)
    z0 = rng.uniform(0.002, 0.12, n)
    walk = np.cumsum(rng.normal(0, math.sqrt(2 * 1e-6 * 0.01), (nf, n)), axis=0)
    zb = A * np.sin(2 * math.pi * f * t)
    post = os.path.join(case, "DEM", "post")
    os.makedirs(post)
    with open(os.path.join(case, "caseParameters"), "w") as fh:
        fh.write("d 1e-3;\nrhoP 2500;\nrhoF 1000;\nnuF 1e-6;\ndtFluid 2e-4;\nnDem 2;\n"
                 "baseFrequency %g;\nbaseAmplitude %g;\n" % (f, A))
    with open(os.path.join(post, base_file), "w") as fh:
        fh.write("# time zBase\n")
        for tt in np.arange(0, T + 1e-9, 1e-3):
            fh.write("%.10g %.10g\n" % (tt, A * np.sin(2 * math.pi * f * tt)))
    cols = ["id", "type", "x", "y", "z", "vx", "vy", "vz", "radius", "mass"]
    box = [[0, 0.02], [0, 1e-3], [-0.01, 0.3]]
    for k in range(nf):
        z = z0 + zb[k] + walk[k]
        vz = 2 * math.pi * f * A * math.cos(2 * math.pi * f * t[k]) + rng.normal(0, 0.01, n)
        data = np.column_stack([np.arange(1, n + 1), np.ones(n), x0, np.full(n, 5e-4), z,
                                rng.normal(0, 0.01, n), np.zeros(n), vz, np.full(n, 5e-4),
                                np.full(n, 1.3e-6)])
        caseio.write_dump(os.path.join(post, "dump.%d.txt" % (k * every)), k * every, box, cols,
                          data)
    return case


class CommandLine(_util.TmpDirCase):
    ARGS = ["--t-discard", "1", "--window", "1.5", "--n-windows", "4", "--heights",
            "0.01,0.05", "--fit-lags", "0.2,1.0", "--max-lag", "1.0"]

    def run_cli(self, case, *extra):
        return subprocess.run([_util.PY, "-m", "granularpost.vibratedbed", case, "-o",
                               os.path.join(self.tmp, "out")] + self.ARGS + list(extra),
                              capture_output=True, text=True, env=dict(os.environ))

    def test_runs_and_recovers_the_drive(self):
        case = synthetic_case(os.path.join(self.tmp, "case"))
        p = self.run_cli(case, "--dt", "1e-4")
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(os.path.join(self.tmp, "out", "metrics.json")) as fh:
            m = json.load(fh)["metrics"]
        self.assertLess(abs(m["baseFrequency"]["value"] / 2.0 - 1), 1e-6)
        self.assertLess(abs(m["baseAmplitude"]["value"] / 1.5e-3 - 1), 1e-6)
        self.assertEqual(m["windowsUsed"]["value"], 4)
        self.assertEqual(m["channel"]["value"], {"width": 0.02, "thickness": 0.001})
        for name in ("snapshots", "space_time", "windows", "temperature", "trajectories"):
            self.assertTrue(os.path.getsize(os.path.join(self.tmp, "out", name + ".png")) > 1000)
        # the beads' walks have D = 1e-6 m^2/s; the common oscillation's
        # share of the MSD has no slope over the whole periods of the fit
        self.assertLess(abs(m["dispersion"]["value"] / 1e-6 - 1), 5 * m["dispersion"]["se"] / 1e-6)
        # the beads' velocities: the base's, 2 pi f A cos(2 pi f t), plus
        # white noise of 0.01 m/s on vx and vz. About the cells' time
        # means T = (2 x 0.01^2 + (2 pi f A)^2 / 2) / 2 = 1.888e-4 m^2/s^2;
        # about 8 phase-bin means the heave leaves only its spread within
        # a bin (about 5 % of T): 1.0-1.1e-4 (whole bed pooled, 5 %)
        heave = (2 * math.pi * 2 * 1.5e-3) ** 2 / 2
        for key, lo, hi in (("temperatureHeight", 0.95 * (2e-4 + heave) / 2,
                             1.05 * (2e-4 + heave) / 2),
                            ("temperatureHeightPhase8", 0.95e-4, 1.1e-4)):
            T = np.array(m[key]["value"]["T"], dtype=float)
            N = np.array(m[key]["value"]["N"], dtype=float)
            ok = np.isfinite(T)
            pooled = np.sum(T[ok] * N[ok]) / np.sum(N[ok])
            self.assertTrue(lo < pooled < hi, (key, pooled))
        # the velocity window follows the base: amplitude 2 pi f A
        self.assertLess(abs(m["vzWindow10mmAmplitude1"]["value"] / (2 * math.pi * 2 * 1.5e-3)
                            - 1), 0.05)

    def test_missing_inputs_named(self):
        case = synthetic_case(os.path.join(self.tmp, "case"), T=2.0, n=10)
        os.remove(os.path.join(case, "DEM", "post", "base.dat"))
        p = self.run_cli(case)
        self.assertEqual(p.returncode, 1)
        self.assertIn("base.dat", p.stderr)
        self.assertIn("--base-file", p.stderr)
        with open(os.path.join(case, "caseParameters"), "w") as fh:
            fh.write("d 1e-3;\nrhoP 2500;\nnuF 1e-6;\n")
        p = self.run_cli(case)
        self.assertIn("keyword rhoF", p.stderr)
        self.assertIn("caseParameters", p.stderr)


if __name__ == "__main__":
    unittest.main()
