// Where the pieces of a broken particle go. Pure geometry, unit-tested.
//
// The pieces (shrunk mother + chip, or fragments on a simple cubic lattice
// of pitch d_s) are laid out with a tiny positive gap so they never overlap
// each other (and do not count as new impacts on each other). Their
// enclosing sphere, radius Renc >= R, is placed internally tangent to the
// mother's former sphere on the -n side, i.e. centred at c + (Renc - R) n:
// toward a partner on that side no piece reaches further than the mother
// did. Beyond the former sphere the pieces protrude by up to 2 (Renc - R);
// fix breakage/ghadiri therefore tries several axes n and only inserts a
// layout whose overlap with its surroundings stays within overlap_max.
#ifndef GF_PLACEMENT_H
#define GF_PLACEMENT_H

#include "gf_laws.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace gfPlugins {
namespace law {

struct Piece {
  double x[3]; // offset from the mother's former centre
  double d;    // diameter
};

const double kGap = 1e-6; // relative gap between pieces (of d_s)

inline void orthoBasis(const double n[3], double e1[3], double e2[3]) {
  // any vector not parallel to n
  double a[3] = {1.0, 0.0, 0.0};
  if (std::fabs(n[0]) > 0.9) {
    a[0] = 0.0;
    a[1] = 1.0;
  }
  e1[0] = n[1] * a[2] - n[2] * a[1];
  e1[1] = n[2] * a[0] - n[0] * a[2];
  e1[2] = n[0] * a[1] - n[1] * a[0];
  const double l = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
  for (int k = 0; k < 3; ++k)
    e1[k] /= l;
  e2[0] = n[1] * e1[2] - n[2] * e1[1];
  e2[1] = n[2] * e1[0] - n[0] * e1[2];
  e2[2] = n[0] * e1[1] - n[1] * e1[0];
}

// Pieces of r (mother diameter d0) in a local frame whose third axis is the
// layout axis, centred on their enclosing sphere; returns its radius Renc.
// pieces[0] is the one that keeps the mother's identity.
inline double localLayout(const BreakResult &r, double d0,
                          std::vector<Piece> &local) {
  const double n[3] = {0.0, 0.0, 1.0};
  const double R = 0.5 * d0;
  double renc = R;
  local.clear();
  if (r.mode == CHIPPING) {
    const double r1 = 0.5 * r.dMother;
    if (r.nPieces == 1) {
      const double r2 = 0.5 * r.dSmall;
      const double gap = kGap * r.dSmall;
      // enclosing sphere of two touching spheres on a line: centre r2 from
      // the mother's centre, radius r1 + r2
      local.push_back({{-(r2 + 0.5 * gap) * n[0], -(r2 + 0.5 * gap) * n[1],
                        -(r2 + 0.5 * gap) * n[2]},
                       r.dMother});
      local.push_back({{(r1 + 0.5 * gap) * n[0], (r1 + 0.5 * gap) * n[1],
                        (r1 + 0.5 * gap) * n[2]},
                       r.dSmall});
      renc = r1 + r2 + 0.5 * gap;
    } else {
      local.push_back({{0.0, 0.0, 0.0}, r.dMother});
      renc = r1;
    }
  } else if (r.mode == FRAGMENTATION) {
    const int count = r.nPieces + (r.dRemainder > 0.0 ? 1 : 0);
    if (count == 0)
      return renc;
    const double pitch = r.dSmall * (1.0 + kGap);
    const double e1[3] = {1.0, 0.0, 0.0}, e2[3] = {0.0, 1.0, 0.0};
    const int K = static_cast<int>(std::ceil(std::cbrt(double(count)))) + 2;
    const double offsets[4][3] = {
        {0, 0, 0}, {0.5, 0.5, 0.5}, {0.5, 0, 0}, {0.5, 0.5, 0}};
    double best = 1e300;
    std::vector<std::array<double, 4>> bestSites;
    for (const auto &o : offsets) {
      std::vector<std::array<double, 4>> sites;
      for (int a = -K; a <= K; ++a)
        for (int b = -K; b <= K; ++b)
          for (int c = -K; c <= K; ++c) {
            const double u = (a + o[0]) * pitch, v = (b + o[1]) * pitch,
                         w = (c + o[2]) * pitch;
            sites.push_back({u, v, w, std::sqrt(u * u + v * v + w * w)});
          }
      std::stable_sort(
          sites.begin(), sites.end(),
          [](const std::array<double, 4> &p, const std::array<double, 4> &q) {
            return p[3] < q[3];
          });
      sites.resize(count);
      const double e = sites.back()[3] + 0.5 * r.dSmall;
      if (e < best) {
        best = e;
        bestSites = sites;
      }
    }
    for (int s = 0; s < count; ++s) {
      const auto &p = bestSites[s];
      Piece pc;
      for (int k = 0; k < 3; ++k)
        pc.x[k] = p[0] * e1[k] + p[1] * e2[k] + p[2] * n[k];
      pc.d = (s < r.nPieces) ? r.dSmall : r.dRemainder;
      local.push_back(pc);
    }
    renc = best;
  }
  return renc;
}

// Turns a local layout so its axis is n (unit, pointing away from the
// partner) and shifts it so the enclosing sphere is internally tangent to
// the mother's former sphere on the -n side. Returns Renc - R.
inline double orientLayout(const std::vector<Piece> &local, double renc,
                           double d0, const double n[3],
                           std::vector<Piece> &pieces) {
  pieces.clear();
  const double shift = renc - 0.5 * d0;
  double e1[3], e2[3];
  orthoBasis(n, e1, e2);
  for (const Piece &q : local) {
    Piece p;
    for (int k = 0; k < 3; ++k)
      p.x[k] = q.x[0] * e1[k] + q.x[1] * e2[k] + q.x[2] * n[k] + shift * n[k];
    p.d = q.d;
    pieces.push_back(p);
  }
  return shift;
}

inline double layoutPieces(const BreakResult &r, double d0, const double n[3],
                           std::vector<Piece> &pieces) {
  std::vector<Piece> local;
  const double renc = localLayout(r, d0, local);
  if (local.empty()) {
    pieces.clear();
    return 0.0;
  }
  return orientLayout(local, renc, d0, n, pieces);
}

// Planar layout for pseudo-2D slab scenes (fix breakage/ghadiri keyword
// 'plane'): every piece centre lies in the plane through the mother's centre
// normal to axis (0 x, 1 y, 2 z), and the whole layout fits in the disk of
// radius rc (the mother's section in that plane) around it. The pieces, of
// their true diameters, are packed without touching each other: chip beside
// the shrunk mother on the in-plane direction u (unit, normal to the axis;
// the chip on +u); fragments on a hexagonal lattice of pitch d_s (1 + kGap),
// the count nearest sites of the best of three lattice offsets. Their
// enclosing circle, radius E, is centred on the mother; when E > rc the
// layout (positions and diameters) is scaled by s = rc / E, so no piece
// reaches outside the mother's sphere and none touches another. Returns s
// (<= 1); pieces[k].d is the true diameter, the inserted one is s d.
inline double planarLayout(const BreakResult &r, double rc, int axis,
                           const double u[3], std::vector<Piece> &pieces) {
  pieces.clear();
  double w[3] = {0.0, 0.0, 0.0};
  {
    const double a[3] = {axis == 0 ? 1.0 : 0.0, axis == 1 ? 1.0 : 0.0,
                         axis == 2 ? 1.0 : 0.0};
    w[0] = a[1] * u[2] - a[2] * u[1];
    w[1] = a[2] * u[0] - a[0] * u[2];
    w[2] = a[0] * u[1] - a[1] * u[0];
  }
  // local 2-D sites (along u, along w) and diameters
  std::vector<std::array<double, 3>> loc;
  double enc = 0.0;
  if (r.mode == CHIPPING) {
    const double r1 = 0.5 * r.dMother;
    if (r.nPieces == 1) {
      const double r2 = 0.5 * r.dSmall;
      const double gap = kGap * r.dSmall;
      loc.push_back({-(r2 + 0.5 * gap), 0.0, r.dMother});
      loc.push_back({r1 + 0.5 * gap, 0.0, r.dSmall});
      enc = r1 + r2 + 0.5 * gap;
    } else {
      loc.push_back({0.0, 0.0, r.dMother});
      enc = r1;
    }
  } else if (r.mode == FRAGMENTATION) {
    const int count = r.nPieces + (r.dRemainder > 0.0 ? 1 : 0);
    if (count == 0)
      return 1.0;
    const double pitch = r.dSmall * (1.0 + kGap);
    const double h = 0.5 * std::sqrt(3.0);
    const int K = static_cast<int>(std::ceil(std::sqrt(double(count)))) + 2;
    // a site, the centroid of a triangle, the middle of an edge
    const double offsets[3][2] = {{0.0, 0.0}, {0.5, h / 3.0}, {0.5, 0.0}};
    double best = 1e300;
    for (const auto &o : offsets) {
      std::vector<std::array<double, 3>> sites;
      for (int a = -K; a <= K; ++a)
        for (int b = -K; b <= K; ++b) {
          const double x = (a + 0.5 * b - o[0]) * pitch;
          const double y = (b * h - o[1]) * pitch;
          sites.push_back({x, y, std::sqrt(x * x + y * y)});
        }
      std::stable_sort(
          sites.begin(), sites.end(),
          [](const std::array<double, 3> &p, const std::array<double, 3> &q) {
            return p[2] < q[2];
          });
      sites.resize(count);
      const double e = sites.back()[2] + 0.5 * r.dSmall;
      if (e < best) {
        best = e;
        loc.clear();
        for (int k = 0; k < count; ++k)
          loc.push_back({sites[k][0], sites[k][1],
                         k < r.nPieces ? r.dSmall : r.dRemainder});
      }
    }
    enc = best;
  } else {
    return 1.0;
  }
  const double s = enc > rc ? rc / enc : 1.0;
  for (const auto &q : loc) {
    Piece p;
    for (int k = 0; k < 3; ++k)
      p.x[k] = s * (q[0] * u[k] + q[1] * w[k]);
    p.x[axis] = 0.0; // exactly in the plane
    p.d = q[2];
    pieces.push_back(p);
  }
  return s;
}

} // namespace law
} // namespace gfPlugins

#endif
