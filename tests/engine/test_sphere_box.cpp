// The exact divided void fraction's geometry (sphereBoxOverlap.H): the
// volume of a sphere inside axis-aligned boxes against closed forms, a fine
// independent integration, the tiling sum and continuity in position.
#include "sphereBoxOverlap.H"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace Foam::granular::sphereBox;

namespace {

const double V1 = 4.0 / 3.0 * pi;

// Independent reference: midpoint rule along x of the exact slice area
double reference(double a, double b, double c, double R, long n) {
  const double top = std::min(a, R);
  if (top <= -R)
    return 0;
  const double h = (top + R) / n;
  double v = 0;
  for (long i = 0; i < n; ++i) {
    const double x = -R + (i + 0.5) * h;
    v += quadrant(b, c, std::sqrt(R * R - x * x)) * h;
  }
  return v;
}

// Independent of quadrant(): a 2-D midpoint grid of the sphere's z extent
double bruteForce(double a, double b, double c, int n) {
  const double h = 2.0 / n;
  double v = 0;
  for (int i = 0; i < n; ++i) {
    const double x = -1 + (i + 0.5) * h;
    if (x >= a)
      break;
    for (int j = 0; j < n; ++j) {
      const double y = -1 + (j + 0.5) * h;
      if (y >= b)
        break;
      const double r2 = 1 - x * x - y * y;
      if (r2 <= 0)
        continue;
      const double zt = std::sqrt(r2);
      const double top = std::min(zt, c);
      if (top > -zt)
        v += (top + zt) * h * h;
    }
  }
  return v;
}

} // namespace

TEST(SphereBox, DiscAreasClosedForms) {
  EXPECT_NEAR(segment(0, 2), 2 * pi, 1e-14);
  EXPECT_NEAR(segment(-3, 2), 0, 1e-14);
  EXPECT_NEAR(quadrant(0, 0, 1), pi / 4, 1e-14);
  EXPECT_NEAR(quadrant(5, 5, 1), pi, 1e-14);
  // a corner outside the disc: {y < -0.8, z < -0.8} is empty, {y < 0.8,
  // z < 0.8} is the disc minus two disjoint segments
  EXPECT_NEAR(quadrant(-0.8, -0.8, 1), 0, 1e-14);
  EXPECT_NEAR(quadrant(0.8, 0.8, 1), 2 * segment(0.8, 1) - pi, 1e-13);
}

TEST(SphereBox, CapsAndHalves) {
  EXPECT_NEAR(octant(0, 9, 9, 1), V1 / 2, 1e-14);
  EXPECT_NEAR(octant(0, 0, 9, 1), V1 / 4, 1e-14);
  EXPECT_NEAR(octant(0, 0, 0, 1), V1 / 8, 1e-7);
  // two planes off the centre against a three-plane evaluation with the
  // third plane just inside the sphere's pole
  EXPECT_NEAR(octant(0.3, -0.5, 9, 1), octant(0.3, -0.5, 1 - 1e-12, 1), 1e-7);
  // cap of height h = 0.4: pi h^2 (3R - h)/3
  EXPECT_NEAR(octant(-0.6, 9, 9, 1), pi * 0.16 * 2.6 / 3, 1e-14);
  // the same cap on each axis
  EXPECT_NEAR(octant(9, -0.6, 9, 1), octant(9, 9, -0.6, 1), 1e-15);
  EXPECT_NEAR(octant(2, 2, 2, 1.5), 4.0 / 3.0 * pi * 3.375, 1e-12);
}

TEST(SphereBox, AgainstFineIntegration) {
  // two planes: closed form; three: quadrature, 3e-7 of the sphere's
  // volume at worst (the header)
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  for (int t = 0; t < 300; ++t) {
    const double a = u(gen), b = u(gen), c = (t % 3 == 0) ? 5 : u(gen);
    EXPECT_NEAR(octant(a, b, c, 1), reference(a, b, c, 1, 200000), 1e-6 * V1)
        << a << ' ' << b << ' ' << c;
  }
  // the slice areas themselves against a 2-D grid (grid error ~3e-4)
  for (int t = 0; t < 20; ++t) {
    const double a = u(gen), b = u(gen), c = u(gen);
    EXPECT_NEAR(octant(a, b, c, 1), bruteForce(a, b, c, 2000), 1e-3 * V1);
  }
}

TEST(SphereBox, TilingAddsUpToTheSphere) {
  // 5 x 5 x 5 boxes of 0.7 R (smaller than the sphere) around random
  // centres: the volumes sum to the sphere's to round-off
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-0.35, 0.35);
  for (int t = 0; t < 200; ++t) {
    const double cx = u(gen), cy = u(gen), cz = u(gen);
    double sum = 0;
    for (int i = -2; i <= 2; ++i)
      for (int j = -2; j <= 2; ++j)
        for (int k = -2; k <= 2; ++k) {
          const double lo[3] = {0.7 * i - 0.35 - cx, 0.7 * j - 0.35 - cy,
                                0.7 * k - 0.35 - cz};
          const double hi[3] = {lo[0] + 0.7, lo[1] + 0.7, lo[2] + 0.7};
          const double v = boxVolume(lo, hi, 1);
          // a sliver's quadrature error may leave it just below zero
          EXPECT_GE(v, -1e-6 * V1);
          sum += v;
        }
    EXPECT_NEAR(sum, V1, 1e-13);
  }
}

TEST(SphereBox, ContinuousInPosition) {
  // a sphere moved across a box's corner in steps of 1.5e-4 R: the box's
  // volume never changes by more than the largest cross-section sweeps,
  // pi R^2 per unit of travel (a sampled sphere jumps by 1/32 of V)
  const double step = 3.0 / 20000;
  const double travel = step * std::sqrt(1 + 0.3 * 0.3);
  double prev = -1, largest = 0;
  for (int s = 0; s <= 20000; ++s) {
    const double x = -1.5 + s * step;
    const double lo[3] = {-x, -0.3 * x, -9}, hi[3] = {9 - x, 9 - 0.3 * x, 9};
    const double v = boxVolume(lo, hi, 1);
    if (prev >= 0)
      largest = std::max(largest, std::fabs(v - prev));
    prev = v;
  }
  EXPECT_LT(largest, 1.01 * pi * travel);
}
