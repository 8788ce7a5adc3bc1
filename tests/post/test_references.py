"""Reference solutions of the validation cases (python/granularpost/
references.py) against closed forms and hand calculations, so that a
target the solver is judged by is itself checked."""
import math
import os
import sys
import unittest

from tests.post import _util

from granularpost import references as R

# 1 mm glass in water (the liquid bed), 2.8 mm polypropylene in air
GLASS = (1e-3, 2500.0, 1000.0, 1e-3)
PP = (2.8e-3, 1123.0, 1.2, 1.8e-5)


def dallavalle_terminal(d, rho_p, rho, mu):
    """Closed form: with sqrt(Cd) = 0.63 + 4.8/sqrt(Re) (SPEC eq. 7) the
    balance Cd Re^2 = 4 Ar / 3 is a quadratic in x = sqrt(Re):
    0.63 x^2 + 4.8 x - sqrt(4 Ar / 3) = 0."""
    ar = d ** 3 * rho * (rho_p - rho) * R.G / mu ** 2
    s = math.sqrt(4 * ar / 3)
    x = (-4.8 + math.sqrt(4.8 ** 2 + 4 * 0.63 * s)) / (2 * 0.63)
    return x * x * mu / (rho * d)


class ReferencesTest(unittest.TestCase):
    def test_chi_peak(self):
        # SPEC eq. (8): chi = 3.7 - 0.65 at log10 Re = 1.5
        self.assertAlmostEqual(R.di_felice_chi(10 ** 1.5), 3.05, places=12)

    def test_terminal_slip_closed_form(self):
        for case in (GLASS, PP):
            vt = R.terminal_slip(*case)
            self.assertAlmostEqual(vt / dallavalle_terminal(*case), 1.0, places=9)

    def test_ergun_hand_value(self):
        # 150 mu (1-e)^2 U/(e^3 d^2) = 8437.5, 1.75 rho (1-e) U^2/(e^3 d) = 1640.625
        self.assertAlmostEqual(R.ergun_dp_per_length(0.01, 0.4, 1e-3, 1000.0, 1e-3),
                               10078.125, places=6)

    def test_bed_balance_carries_weight(self):
        d, rp, rho, mu = GLASS
        w = (rp - rho) * math.pi * d ** 3 / 6 * R.G
        for us in (0.01, 0.03, 0.05):
            e = R.homogeneous_bed_porosity(us, *GLASS)
            f = R.di_felice_force(d / 2, e, us / e, rho, mu, "B")
            self.assertAlmostEqual(f / w, 1.0, places=9)
            # drag alone (A without grad p) needs a denser bed: more drag
            self.assertLess(R.bed_porosity_drag_only(us, *GLASS), e)

    def test_richardson_zaki_exponents(self):
        d, rp, rho, mu = GLASS
        vt = R.terminal_slip(*GLASS)
        re = rho * vt * d / mu
        _, n_rowe, _ = R.richardson_zaki_porosity(0.02, *GLASS, correlation="Rowe")
        _, n_54, _ = R.richardson_zaki_porosity(0.02, *GLASS)
        self.assertAlmostEqual(n_54, 4.45 * re ** -0.1, places=12)
        self.assertAlmostEqual(n_rowe, (4.7 + 0.41 * re ** 0.75) / (1 + 0.175 * re ** 0.75),
                               places=12)
        # us = vt eps^n is what both return
        e, n, vt2 = R.richardson_zaki_porosity(0.03, *GLASS, correlation="RZ1954")
        self.assertAlmostEqual(vt2 * e ** n, 0.03, places=12)
        # Rowe's fit tends to RZ's creeping-flow 4.7 and to 0.41/0.175 = 2.34;
        # RZ 1954 below Re 0.2 is 4.65 (a tiny, slow sphere: Re ~ 1e-4)
        _, n_small, _ = R.richardson_zaki_porosity(1e-6, 1e-5, 2500.0, 1000.0, 1e-3,
                                                   correlation="RZ1954")
        self.assertEqual(n_small, 4.65)

    def test_unknown_correlation_names_valid_ones(self):
        with self.assertRaises(ValueError) as cm:
            R.richardson_zaki_porosity(0.02, *GLASS, correlation="Garside")
        self.assertIn("Rowe, RZ1954", str(cm.exception))


if __name__ == "__main__":
    unittest.main()
