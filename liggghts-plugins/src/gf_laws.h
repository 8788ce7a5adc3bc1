// Pure formulas of the plugin styles, kept free of LAMMPS types so the unit
// tests can check them against hand-derived values without a simulation.
#ifndef GF_LAWS_H
#define GF_LAWS_H

#include <algorithm>
#include <cmath>

namespace gfPlugins {
namespace law {

const double kPi = 3.14159265358979323846;
// Coulomb constant 1/(4 pi eps0) in SI, for SPEC section 5's Q^2/(4 pi eps0
// r^2).
const double kCoulomb = 8.9875517923e9;

// SPEC eq. 12: |f_Ew| = Lambda m g.
inline double wallForceMagnitude(double lambda, double mass, double g) {
  return lambda * mass * g;
}

// Two-wall / cylinder law (the vertical pipe of doc/physics.md section 5):
// each wall pulls like a line charge (~1/d), so the net pull toward the
// NEARER wall is Lambda m g d_ref (1/d1 - 1/d2), d1 the near and d2 the far
// distance. Distances are clipped at the particle radius because a centre
// cannot come closer to a wall than that and the 1/d singularity would
// otherwise blow up on overlap.
inline double lineChargeNet(double lambda, double mass, double g, double dref,
                            double dNear, double dFar, double radius) {
  const double d1 = std::max(dNear, radius);
  const double d2 = std::max(dFar, radius);
  return lambda * mass * g * dref * (1.0 / d1 - 1.0 / d2);
}

// Signed force along the axis for walls at lo < hi (positive = toward hi).
inline double twoWallsAxialForce(double lambda, double mass, double g,
                                 double dref, double lo, double hi, double s,
                                 double radius) {
  // Pull toward hi minus pull toward lo; written this way the sign is right
  // on both sides of the mid-plane and vanishes exactly on it.
  const double d1 = std::max(s - lo, radius);
  const double d2 = std::max(hi - s, radius);
  return lambda * mass * g * dref * (1.0 / d2 - 1.0 / d1);
}

// Radial (outward positive) force in a round pipe of radius R at distance r
// from the axis: near wall at R - r, far side of the wall at R + r.
inline double cylinderRadialForce(double lambda, double mass, double g,
                                  double dref, double R, double r,
                                  double radius) {
  return lineChargeNet(lambda, mass, g, dref, R - r, R + r, radius);
}

// SPEC section 5: like charges repel with Q^2/(4 pi eps0 r^2).
inline double coulombForce(double q1, double q2, double r) {
  return kCoulomb * q1 * q2 / (r * r);
}

// Rolling friction (doc/physics.md section 1): torque magnitude mu_r |f_cn|
// with mu_r a length, clamped so that the torque alone cannot drive the
// rate |w| it brakes through zero within one step dt (I_eff the inertia
// that rate sees: law own I_i; law relative I for a wall contact,
// I_i I_j/(I_i + I_j) for two particles).
inline double rollingTorque(double muR, double fcn, double wRel, double iEff,
                            double dt) {
  const double t = muR * std::fabs(fcn);
  const double stop = iEff * std::fabs(wRel) / dt;
  return std::min(t, stop);
}

// SPEC section 1, law relative ("relative rolling"), one contact with unit
// normal n: w_r = w_i - w_j (w_i at a wall) without its part along n,
// torque on i of magnitude rollingTorque(mu_r, f_cn, |w_r,t|, I_eff, dt)
// against w_r,t; j gets the opposite. Writes the torque on i into out and
// returns its magnitude, or -1 when w_r,t = 0 (nothing applied).
inline double relativeRollingTorque(double muR, double fcn, const double *wr,
                                    const double *n, double iEff, double dt,
                                    double *out) {
  const double wn = wr[0] * n[0] + wr[1] * n[1] + wr[2] * n[2];
  const double wt[3] = {wr[0] - wn * n[0], wr[1] - wn * n[1],
                        wr[2] - wn * n[2]};
  const double wmag = std::sqrt(wt[0] * wt[0] + wt[1] * wt[1] + wt[2] * wt[2]);
  if (wmag <= 0.0)
    return -1.0;
  const double t = rollingTorque(muR, fcn, wmag, iEff, dt);
  for (int k = 0; k < 3; ++k)
    out[k] = -(t * wt[k] / wmag);
  return t;
}

// SPEC section 1, law own (the study's form): the contacts of particle i,
// with elastic normal forces summing to fcnSum, each give mu_r |f_cn|
// against i's own angular velocity w_i (w_i itself, all parallel), clamped
// as a sum with i's own inertia I_i so that w_i cannot pass through zero
// within a step. Writes the torque on i into out and returns its magnitude,
// or -1 when w_i = 0.
inline double ownRollingTorque(double muR, double fcnSum, const double *w,
                               double inertia, double dt, double *out) {
  const double wmag = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  if (wmag <= 0.0)
    return -1.0;
  const double t = rollingTorque(muR, fcnSum, wmag, inertia, dt);
  for (int k = 0; k < 3; ++k)
    out[k] = -(t * w[k] / wmag);
  return t;
}

// Deceleration of a solid sphere rolling without slip under a constant
// resisting torque mu_r m g (I = 0.4 m R^2): a = 5 mu_r g / (7 R).
inline double rollingDeceleration(double muR, double g, double R) {
  return 5.0 * muR * g / (7.0 * R);
}

enum BreakMode { NO_BREAK = 0, CHIPPING = 1, FRAGMENTATION = 2 };

struct GhadiriParams {
  double vChip = 4.0;  // m/s, SPEC section 6 lower threshold
  double vFrag = 13.0; // m/s, SPEC section 6 upper threshold
  double coeff = 2e-4; // SPEC eq. 13/14 coefficient
  double dCut = 1e-4;  // m, fines cut size of the source study
};

inline BreakMode breakMode(const GhadiriParams &p, double vs) {
  if (vs >= p.vFrag)
    return FRAGMENTATION;
  if (vs >= p.vChip)
    return CHIPPING;
  return NO_BREAK;
}

// SPEC eq. 13: d_s = (c rho v^2 d0^4)^(1/3).
inline double chipDiameter(const GhadiriParams &p, double rho, double vs,
                           double d0) {
  return std::cbrt(p.coeff * rho * vs * vs * std::pow(d0, 4));
}

// SPEC eq. 14: 2 ln(d_s/d0) = ln(c rho v^2 d0)  =>  d_s = d0 sqrt(c rho v^2
// d0).
inline double fragmentDiameter(const GhadiriParams &p, double rho, double vs,
                               double d0) {
  return d0 * std::sqrt(p.coeff * rho * vs * vs * d0);
}

inline double sphereVolume(double d) { return kPi * d * d * d / 6.0; }
inline double diameterOfVolume(double v) { return std::cbrt(6.0 * v / kPi); }

// What one impact does to a mother of diameter d0: the sizes of the pieces
// that stay in the simulation, and the volume removed as fines. Volumes are
// bookkept so that the pieces and the fines add up to the mother's volume.
struct BreakResult {
  BreakMode mode = NO_BREAK;
  double dSmall = 0.0;   // d_s from eq. 13 or 14 (before any cut)
  double dMother = 0.0;  // chipping: the shrunk mother; fragmentation: 0
  int nPieces = 0;       // fragmentation: number of d_s fragments kept
  double dRemainder = 0; // fragmentation: leftover sphere (< d_s), 0 if none
  double vFines = 0.0;   // volume taken out as fines
};

// Chipping: one chip of d_s leaves the mother. The chip is capped at half the
// mother's volume so the "mother" stays the larger part, as eq. 13 assumes.
// Fragmentation: the mother splits into floor((d0/d_s)^3) fragments of d_s
// plus one remainder sphere that carries the leftover volume. Pieces below
// the cut are fines. A fragment size >= d0 (eq. 14 outside its range) means
// no breakage.
inline BreakResult ghadiriBreak(const GhadiriParams &p, double rho, double vs,
                                double d0) {
  BreakResult r;
  const BreakMode m = breakMode(p, vs);
  const double v0 = sphereVolume(d0);
  if (m == CHIPPING) {
    double ds = chipDiameter(p, rho, vs, d0);
    ds = std::min(ds, diameterOfVolume(0.5 * v0));
    r.mode = CHIPPING;
    r.dSmall = ds;
    const double vChip = sphereVolume(ds);
    r.dMother = diameterOfVolume(v0 - vChip);
    if (ds < p.dCut) {
      r.vFines = vChip;
      r.nPieces = 0;
    } else {
      r.nPieces = 1;
    }
  } else if (m == FRAGMENTATION) {
    const double ds = fragmentDiameter(p, rho, vs, d0);
    if (ds >= d0)
      return r;
    r.mode = FRAGMENTATION;
    r.dSmall = ds;
    const double vs1 = sphereVolume(ds);
    const int n = static_cast<int>(std::floor(v0 / vs1));
    const double vRest = v0 - n * vs1;
    if (ds < p.dCut) {
      r.nPieces = 0;
      r.vFines = v0;
      return r;
    }
    r.nPieces = n;
    const double dRest = vRest > 0.0 ? diameterOfVolume(vRest) : 0.0;
    if (dRest >= p.dCut) {
      r.dRemainder = dRest;
    } else {
      r.vFines = vRest;
    }
  }
  return r;
}

} // namespace law
} // namespace gfPlugins

#endif
