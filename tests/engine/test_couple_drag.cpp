// fix couple/granular's drag that follows the particle (SPEC eq. 1 on each
// DEM step), through demEngine as the coupling drives it: one sphere in a
// uniform gas velocity, no other force.
#include "demEngine.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <gtest/gtest.h>
#include <string>
#include <unistd.h>

namespace {

const double kD = 2.8e-3, kRho = 1123.0, kDt = 5e-6;

std::string writeInput() {
  char name[] = "/tmp/gfCoupleDragXXXXXX";
  const int fd = mkstemp(name);
  close(fd);
  std::ofstream in(name);
  in << "atom_style granular\natom_modify map array\nboundary f f f\n"
        "newton off\ncommunicate single vel yes\nunits si\n"
        "region box block -0.05 0.05 -0.01 0.01 -0.01 0.01 units box\ncreate_box 1 box\n"
        "neighbor 0.001 bin\n"
        "fix m1 all property/global kn peratomtypepair 1 5000\n"
        "fix m2 all property/global kt peratomtypepair 1 5000\n"
        "fix m3 all property/global gamman_abs peratomtypepair 1 0\n"
        "fix m4 all property/global gammat_abs peratomtypepair 1 0\n"
        "fix m5 all property/global coefficientFriction peratomtypepair 1 0.3\n"
        "pair_style gran model hooke/stiffness tangential history "
        "absolute_damping on\npair_coeff * *\n"
        "create_atoms 1 single 0 0 0 units box\n"
        "set atom 1 diameter "
     << kD << " density " << kRho
     << "\nvelocity all set 0 0 0 units box\n"
        "fix integr all nve/sphere\ntimestep "
     << kDt << "\nthermo_style custom step\nthermo 1000000\n";
  return name;
}

struct Sphere : ::testing::Test {
  std::string input = writeInput();
  gfCoupling::demEngine dem{MPI_COMM_WORLD, {"-log", "none", "-screen", "none"}};
  double m = 0.0;
  void SetUp() override {
    dem.file(input);
    // (which sets up LIGGGHTS once: values written before the first set-up
    // were lost, the first coupling step's force of the validation cases)
    dem.enableCoupling();
    m = dem.rmass()[0];
  }
  void TearDown() override { std::remove(input.c_str()); }
  // beta, gas velocity (ux, 0, 0), the impulse the fluid took over n steps
  void give(double beta, double ux, long n) {
    double *d = dem.cfdDrag()[0];
    const double v0 = dem.v()[0][0];
    d[0] = beta;
    d[1] = ux;
    d[2] = d[3] = 0.0;
    d[4] = beta * (ux - v0) * n * kDt;
    d[5] = d[6] = 0.0;
    d[7] = d[8] = d[9] = 0.0;
    for (int k = 0; k < 3; ++k)
      dem.cfdForce()[0][k] = 0.0;
  }
};

// The velocity relaxes towards the gas as the exact exponential to the
// integrator's O(dt) (beta dt/m = 1e-3 here), where a force held at its
// value of the step's start overshoots by (t/tau)^2/2 of the slip
TEST_F(Sphere, FollowsTheExponential) {
  const double tau = 5e-3; // m / beta
  const double beta = m / tau, ux = 10.0;
  const long n = 400; // t = 2e-3 s = 0.4 tau
  give(beta, ux, n);
  dem.run(n);
  const double t = n * kDt;
  const double exact = ux * (1.0 - std::exp(-t / tau));
  const double held = ux * t / tau;
  EXPECT_NEAR(dem.v()[0][0], exact, 2e-3 * exact);
  EXPECT_GT(std::fabs(held - exact), 50 * std::fabs(dem.v()[0][0] - exact));
  EXPECT_NEAR(dem.maxDragRelaxation(), beta * kDt / m, 1e-15);
}

// The impulse the fix counts is the momentum the particle received, up to
// the half-kicks at the ends (velocity Verlet: the set-up's force starts
// the first step, the last step's force also starts the next run); the
// owed impulse is promised minus received
TEST_F(Sphere, CountsTheImpulseItApplied) {
  const double beta = m / 5e-3, ux = 10.0;
  const long n = 200;
  give(beta, ux, n);
  const double fSetup = beta * ux; // at rest
  dem.run(n);
  const double *d = dem.cfdDrag()[0];
  double fLast[3];
  dem.lastCouplingForce(fLast);
  const double dp = m * dem.v()[0][0];
  EXPECT_NEAR(d[7] - 0.5 * kDt * (fLast[0] - fSetup), dp, 1e-12 * dp);
  double owed[3];
  dem.pendingImpulse(owed);
  EXPECT_NEAR(owed[0], d[4] - d[7], 1e-15 * d[4]);
  EXPECT_GT(owed[0], 0.0); // the particle sped up: it received less
  // a continuing run (no set-up) starts with the last step's force
  give(beta, ux, n);
  const double v1 = dem.v()[0][0];
  dem.run(n);
  const double dp2 = m * (dem.v()[0][0] - v1);
  double fLast2[3];
  dem.lastCouplingForce(fLast2);
  EXPECT_NEAR(dem.cfdDrag()[0][7] - 0.5 * kDt * (fLast2[0] - fLast[0]), dp2,
              1e-12 * dp2);
}

// beta = 0 adds the held force only, as before the drag followed the
// particle
TEST_F(Sphere, HeldForceUnchanged) {
  give(0.0, 0.0, 100);
  dem.cfdForce()[0][0] = 1e-4;
  dem.run(100);
  EXPECT_NEAR(dem.v()[0][0], 1e-4 * 100 * kDt / m, 1e-12);
  EXPECT_EQ(dem.cfdDrag()[0][7], 0.0);
}

} // namespace

int main(int argc, char **argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  const int rc = RUN_ALL_TESTS();
  MPI_Finalize();
  return rc;
}
