// Unit tests of the plugin formulas (gf_laws.h, gf_placement.h); the
// reference numbers were computed by hand from SPEC eqs. 12-14.
#include "gf_laws.h"
#include "gf_placement.h"

#include <gtest/gtest.h>

#include <cmath>

namespace L = gfPlugins::law;

namespace {
const double kD0 = 2.8e-3, kRho = 1123.0, kG = 9.81;
const double kM = 1123.0 * L::kPi / 6.0 * 2.8e-3 * 2.8e-3 * 2.8e-3;
} // namespace

TEST(WallElectrostatic, ConstantMagnitudeIsLambdaMg) {
  EXPECT_DOUBLE_EQ(L::wallForceMagnitude(2.5, 1e-5, 9.81), 2.5 * 1e-5 * 9.81);
  EXPECT_EQ(L::wallForceMagnitude(0.0, kM, kG), 0.0);
}

TEST(WallElectrostatic, TwoWallsReferenceValue) {
  // walls at 0 and 0.04, particle at 0.005: d1 = 0.005, d2 = 0.035,
  // d_ref = 0.01, Lambda = 2: 2 m g 0.01 (1/0.005 - 1/0.035) toward x = 0
  const double f =
      L::twoWallsAxialForce(2.0, kM, kG, 0.01, 0.0, 0.04, 0.005, 1.4e-3);
  EXPECT_NEAR(f, -4.341448780519755e-4, 1e-15);
}

TEST(WallElectrostatic, TwoWallsSymmetry) {
  EXPECT_EQ(L::twoWallsAxialForce(1.0, kM, kG, 0.01, -0.02, 0.02, 0.0, 1.4e-3),
            0.0);
  for (double s : {0.001, 0.007, 0.015, 0.0199}) {
    const double fp =
        L::twoWallsAxialForce(1.0, kM, kG, 0.01, -0.02, 0.02, s, 1.4e-3);
    const double fm =
        L::twoWallsAxialForce(1.0, kM, kG, 0.01, -0.02, 0.02, -s, 1.4e-3);
    EXPECT_GT(fp, 0.0) << "pulls toward the nearer (hi) wall";
    EXPECT_DOUBLE_EQ(fp, -fm);
  }
}

TEST(WallElectrostatic, DistancesClippedAtRadius) {
  const double at = L::lineChargeNet(1.0, kM, kG, 0.01, 1.4e-3, 0.03, 1.4e-3);
  const double inside =
      L::lineChargeNet(1.0, kM, kG, 0.01, 0.2e-3, 0.03, 1.4e-3);
  EXPECT_DOUBLE_EQ(at, inside);
  EXPECT_TRUE(std::isfinite(
      L::lineChargeNet(1.0, kM, kG, 0.01, -1.0e-3, 0.03, 1.4e-3)));
}

TEST(WallElectrostatic, CylinderZeroOnAxisAndOutward) {
  EXPECT_EQ(L::cylinderRadialForce(3.0, kM, kG, 0.01, 0.02, 0.0, 1.4e-3), 0.0);
  double prev = 0.0;
  for (double r : {0.002, 0.008, 0.014, 0.018}) {
    const double f = L::cylinderRadialForce(3.0, kM, kG, 0.01, 0.02, r, 1.4e-3);
    EXPECT_GT(f, prev) << "grows toward the wall";
    prev = f;
  }
  // d1 = R - r, d2 = R + r
  EXPECT_NEAR(L::cylinderRadialForce(1.0, 1.0, 1.0, 1.0, 2.0, 1.0, 0.1),
              1.0 - 1.0 / 3.0, 1e-15);
}

TEST(WallElectrostatic, CoulombReference) {
  // 1 nC pair at 1 mm: 8.9875517923e9 * 1e-18 / 1e-6 N
  EXPECT_NEAR(L::coulombForce(1e-9, 1e-9, 1e-3), 8.9875517923e-3, 1e-15);
}

TEST(RollingFriction, TorqueIsMuRTimesNormalForce) {
  EXPECT_DOUBLE_EQ(L::rollingTorque(5e-5, 1.2e-4, 10.0, 1e-11, 1e-5),
                   5e-5 * 1.2e-4);
  EXPECT_DOUBLE_EQ(L::rollingTorque(5e-5, -1.2e-4, 10.0, 1e-11, 1e-5),
                   5e-5 * 1.2e-4);
}

TEST(RollingFriction, ClampNeverReversesWithinAStep) {
  const double I = 1e-11, dt = 1e-5, T0 = 5e-5 * 1.2e-4;
  for (double w : {1e-6, 1e-3, 1e-2, 1.0, 100.0}) {
    const double t = L::rollingTorque(5e-5, 1.2e-4, w, I, dt);
    EXPECT_LE(t, T0);
    EXPECT_GE(w - t * dt / I, -1e-15 * w) << "w = " << w;
  }
  EXPECT_EQ(L::rollingTorque(5e-5, 1.2e-4, 0.0, I, dt), 0.0);
}

// SPEC section 1, the two laws at a touching pair (normal n = x): sphere 1
// spins at w1 = (0, 24, 32) 1/s, sphere 2 at rest; f_cn = k_n delta =
// 5000 N/m x 1e-5 m, mu_r = 5e-5 m, so |T| = 2.5e-6 N m (clamp inactive:
// I |w| / dt = 4e-5 N m for I = 1e-11 kg m^2, dt = 1e-5 s).
TEST(RollingFriction, PairLawsClosedForm) {
  const double n[3] = {1.0, 0.0, 0.0}, nj[3] = {-1.0, 0.0, 0.0};
  const double w1[3] = {0.0, 24.0, 32.0}, w2[3] = {0.0, 0.0, 0.0};
  const double I = 1e-11, dt = 1e-5, fcn = 5000.0 * 1e-5, T = 2.5e-6;
  double t1[3], t2[3];
  // own: only the spinning sphere is braked, -T w1/|w1|
  EXPECT_NEAR(L::ownRollingTorque(5e-5, fcn, w1, I, dt, t1), T, 1e-20);
  EXPECT_NEAR(t1[0], 0.0, 1e-20);
  EXPECT_NEAR(t1[1], -T * 0.6, 1e-20);
  EXPECT_NEAR(t1[2], -T * 0.8, 1e-20);
  EXPECT_EQ(L::ownRollingTorque(5e-5, fcn, w2, I, dt, t2), -1.0);
  // relative: both, equal and opposite (w_r = w1 - w2 on 1, w2 - w1 on 2)
  const double wr[3] = {w1[0] - w2[0], w1[1] - w2[1], w1[2] - w2[2]};
  const double wrj[3] = {-wr[0], -wr[1], -wr[2]};
  EXPECT_NEAR(L::relativeRollingTorque(5e-5, fcn, wr, n, I / 2, dt, t1), T,
              1e-20);
  EXPECT_NEAR(L::relativeRollingTorque(5e-5, fcn, wrj, nj, I / 2, dt, t2), T,
              1e-20);
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(t1[k], -t2[k]) << k;
  EXPECT_NEAR(t1[1], -T * 0.6, 1e-20);
  EXPECT_NEAR(t1[2], -T * 0.8, 1e-20);
}

// The documented difference: own takes w_i itself, relative its part
// tangential to the contact (w = (2, 3, 6) with n = x: (0, 3, 6)/sqrt(45)).
TEST(RollingFriction, OwnUsesWItselfRelativeItsTangentialPart) {
  const double n[3] = {1.0, 0.0, 0.0}, w[3] = {2.0, 3.0, 6.0};
  const double T = 2.5e-6;
  double to[3], tr[3];
  L::ownRollingTorque(5e-5, 0.05, w, 1e-11, 1e-5, to);
  L::relativeRollingTorque(5e-5, 0.05, w, n, 1e-11, 1e-5, tr);
  EXPECT_NEAR(to[0], -T * 2.0 / 7.0, 1e-20);
  EXPECT_NEAR(to[1], -T * 3.0 / 7.0, 1e-20);
  EXPECT_NEAR(to[2], -T * 6.0 / 7.0, 1e-20);
  EXPECT_EQ(tr[0], 0.0);
  EXPECT_NEAR(tr[1], -T * 3.0 / std::sqrt(45.0), 1e-20);
  EXPECT_NEAR(tr[2], -T * 6.0 / std::sqrt(45.0), 1e-20);
}

// A rigidly rotating cluster (w_i = w_j): relative gives nothing, own
// n_c mu_r |f_cn| against w (a triangle: two contacts per sphere).
TEST(RollingFriction, RigidClusterClosedForm) {
  const double w[3] = {0.0, 0.0, 40.0};
  const double n[3] = {0.5, std::sqrt(0.75), 0.0};
  const double wr[3] = {w[0] - w[0], w[1] - w[1], w[2] - w[2]};
  double t[3];
  EXPECT_EQ(L::relativeRollingTorque(5e-5, 0.05, wr, n, 5e-12, 1e-5, t), -1.0);
  EXPECT_NEAR(L::ownRollingTorque(5e-5, 2 * 0.05, w, 1e-11, 1e-5, t), 5e-6,
              1e-20);
  EXPECT_NEAR(t[2], -5e-6, 1e-20);
}

// Never past zero within a step, whatever the torque: own with the summed
// normal force of many contacts and I_i; relative with I_eff =
// I_i I_j / (I_i + I_j) for the pair's relative rate.
TEST(RollingFriction, ClampNeverReversesEitherLaw) {
  const double Ii = 1e-11, Ij = 3e-11, dt = 1e-5;
  const double n[3] = {0.0, 0.0, 1.0};
  for (double wz : {1e-6, 1e-2, 1.0, 30.0}) {
    for (double fsum : {0.05, 0.5, 50.0}) {
      const double w[3] = {wz, -0.5 * wz, 0.0};
      double t[3];
      L::ownRollingTorque(5e-5, fsum, w, Ii, dt, t);
      for (int k = 0; k < 2; ++k)
        EXPECT_GE((w[k] + dt * t[k] / Ii) * w[k], -1e-15 * w[k] * w[k])
            << "own, w = " << wz << ", f = " << fsum;
      const double wi[3] = {wz, 0.0, 0.0}, wj[3] = {-0.3 * wz, 0.0, 0.0};
      const double wr[3] = {wi[0] - wj[0], 0.0, 0.0};
      const double iEff = Ii * Ij / (Ii + Ij);
      L::relativeRollingTorque(5e-5, fsum, wr, n, iEff, dt, t);
      const double wi1 = wi[0] + dt * t[0] / Ii, wj1 = wj[0] - dt * t[0] / Ij;
      EXPECT_GE((wi1 - wj1) * wr[0], -1e-15 * wr[0] * wr[0])
          << "relative, w = " << wz << ", f = " << fsum;
    }
  }
}

TEST(RollingFriction, SphereDeceleration) {
  EXPECT_NEAR(L::rollingDeceleration(5e-5, 9.81, 1.4e-3), 0.25025510204081636,
              1e-15);
}

TEST(Ghadiri, Thresholds) {
  L::GhadiriParams p;
  EXPECT_EQ(L::breakMode(p, 3.999), L::NO_BREAK);
  EXPECT_EQ(L::breakMode(p, 4.0), L::CHIPPING);
  EXPECT_EQ(L::breakMode(p, 12.999), L::CHIPPING);
  EXPECT_EQ(L::breakMode(p, 13.0), L::FRAGMENTATION);
  p.vChip = 2.0;
  p.vFrag = 6.0;
  EXPECT_EQ(L::breakMode(p, 3.0), L::CHIPPING);
  EXPECT_EQ(L::breakMode(p, 7.0), L::FRAGMENTATION);
}

TEST(Ghadiri, ChipReference) {
  L::GhadiriParams p;
  // (2e-4 * 1123 * 8^2 * 0.0028^4)^(1/3)
  EXPECT_NEAR(L::chipDiameter(p, kRho, 8.0, kD0), 9.595640094292816e-4, 1e-15);
}

TEST(Ghadiri, FragmentSatisfiesEq14) {
  L::GhadiriParams p;
  EXPECT_NEAR(L::fragmentDiameter(p, kRho, 15.0, kD0), 1.0532541573618401e-3,
              1e-15);
  for (double v : {13.0, 17.0, 25.0}) {
    const double ds = L::fragmentDiameter(p, kRho, v, kD0);
    EXPECT_NEAR(2.0 * std::log(ds / kD0), std::log(2e-4 * kRho * v * v * kD0),
                1e-12);
  }
}

TEST(Ghadiri, VolumeBookkeepingCloses) {
  L::GhadiriParams p;
  const double v0 = L::sphereVolume(kD0);
  for (double v = 0.5; v < 60.0; v += 0.37) {
    const L::BreakResult r = L::ghadiriBreak(p, kRho, v, kD0);
    double vol = r.vFines;
    if (r.mode == L::CHIPPING) {
      vol += L::sphereVolume(r.dMother) + r.nPieces * L::sphereVolume(r.dSmall);
    } else if (r.mode == L::FRAGMENTATION) {
      vol +=
          r.nPieces * L::sphereVolume(r.dSmall) + L::sphereVolume(r.dRemainder);
    } else {
      vol = v0;
    }
    EXPECT_NEAR(vol, v0, 1e-13 * v0) << "v = " << v;
  }
}

TEST(Ghadiri, FinesAndLimits) {
  L::GhadiriParams p;
  // a small mother: its chip is below the 0.1 mm cut and leaves as fines
  const L::BreakResult c = L::ghadiriBreak(p, kRho, 5.0, 0.3e-3);
  EXPECT_EQ(c.mode, L::CHIPPING);
  EXPECT_LT(c.dSmall, p.dCut);
  EXPECT_EQ(c.nPieces, 0);
  EXPECT_NEAR(c.vFines, L::sphereVolume(c.dSmall), 1e-30);
  // fragments below the cut: everything is fines
  const L::BreakResult f = L::ghadiriBreak(p, kRho, 14.0, 0.25e-3);
  EXPECT_EQ(f.mode, L::FRAGMENTATION);
  EXPECT_EQ(f.nPieces, 0);
  EXPECT_DOUBLE_EQ(f.vFines, L::sphereVolume(0.25e-3));
  // eq. 14 outside its range (d_s >= d0) breaks nothing
  EXPECT_EQ(L::ghadiriBreak(p, kRho, 45.0, kD0).mode, L::NO_BREAK);
}

TEST(Placement, NoMutualOverlapAndBoundHolds) {
  L::GhadiriParams p;
  const double n[3] = {0.0, 0.6, 0.8};
  const double R = 0.5 * kD0;
  for (double v : {5.0, 8.0, 12.0, 13.0, 15.0, 20.0, 30.0}) {
    const L::BreakResult r = L::ghadiriBreak(p, kRho, v, kD0);
    std::vector<L::Piece> pcs;
    const double prot = L::layoutPieces(r, kD0, n, pcs);
    ASSERT_FALSE(pcs.empty());
    EXPECT_GE(prot, 0.0);
    const double renc = R + prot;
    for (size_t a = 0; a < pcs.size(); ++a) {
      // inside the enclosing sphere centred at c + prot n
      double dc = 0.0, h = 0.0;
      for (int k = 0; k < 3; ++k) {
        dc += std::pow(pcs[a].x[k] - prot * n[k], 2);
        h += pcs[a].x[k] * n[k];
      }
      EXPECT_LE(std::sqrt(dc) + 0.5 * pcs[a].d, renc * (1 + 1e-12));
      // toward the impact partner nothing passes the mother's old surface
      EXPECT_GE(h - 0.5 * pcs[a].d, -R * (1 + 1e-12));
      for (size_t b = a + 1; b < pcs.size(); ++b) {
        double d2 = 0.0;
        for (int k = 0; k < 3; ++k)
          d2 += std::pow(pcs[a].x[k] - pcs[b].x[k], 2);
        EXPECT_GT(std::sqrt(d2), 0.5 * (pcs[a].d + pcs[b].d)) << "v = " << v;
      }
    }
  }
}

// Planar layout (fix breakage/ghadiri keyword 'plane'): at the inserted
// scale every piece is in the plane, inside the disk of radius rc and
// touches no other piece; the true diameters carry the whole volume.
TEST(Placement, PlanarInPlaneInsideAndApart) {
  L::GhadiriParams p;
  const double R = 0.5 * kD0;
  for (int axis = 0; axis < 3; ++axis) {
    double u[3] = {0.0, 0.0, 0.0};
    u[(axis + 1) % 3] = 0.6;
    u[(axis + 2) % 3] = -0.8;
    for (double rc : {R, 0.6 * R}) {
      for (double v : {5.0, 8.0, 12.0, 13.0, 14.0, 15.0, 20.0, 30.0}) {
        const L::BreakResult r = L::ghadiriBreak(p, kRho, v, kD0);
        std::vector<L::Piece> pcs;
        const double s = L::planarLayout(r, rc, axis, u, pcs);
        ASSERT_FALSE(pcs.empty());
        EXPECT_GT(s, 0.0);
        EXPECT_LE(s, 1.0);
        double vol = 0.0;
        for (size_t a = 0; a < pcs.size(); ++a) {
          EXPECT_EQ(pcs[a].x[axis], 0.0);
          const double dc =
              std::sqrt(pcs[a].x[0] * pcs[a].x[0] + pcs[a].x[1] * pcs[a].x[1] +
                        pcs[a].x[2] * pcs[a].x[2]);
          EXPECT_LE(dc + 0.5 * s * pcs[a].d, rc * (1 + 1e-12)) << "v " << v;
          vol += L::sphereVolume(pcs[a].d);
          for (size_t b = a + 1; b < pcs.size(); ++b) {
            double d2 = 0.0;
            for (int k = 0; k < 3; ++k)
              d2 += std::pow(pcs[a].x[k] - pcs[b].x[k], 2);
            EXPECT_GT(std::sqrt(d2), 0.5 * s * (pcs[a].d + pcs[b].d))
                << "v = " << v;
          }
        }
        EXPECT_NEAR(vol + r.vFines, L::sphereVolume(kD0),
                    1e-12 * L::sphereVolume(kD0));
      }
    }
  }
}
