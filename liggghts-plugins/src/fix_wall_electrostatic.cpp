#include "fix_wall_electrostatic.h"

#include "atom.h"
#include "error.h"
#include "fix_gravity.h"
#include "force.h"
#include "gf_args.h"
#include "gf_fix_util.h"
#include "gf_laws.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"

#include <cmath>
#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;
using namespace FixConst;
using gfPlugins::Range;

FixWallElectrostatic::FixWallElectrostatic(LAMMPS *lmp, int narg, char **arg)
    : Fix(lmp, narg, arg), mode_(CONSTANT), lambda_(-1.0), g_(9.81),
      gFromGravity_(false), axis_(-1), lo_(0), hi_(0), radius_(-1.0),
      dref_(0.0), drefGiven_(false), coulomb_(false), charge_(0.0),
      cutoff_(-1.0), list_(nullptr), reduced_(false) {
  dir_[0] = dir_[1] = dir_[2] = 0.0;
  point_[0] = point_[1] = point_[2] = 0.0;
  axisDir_[0] = axisDir_[1] = axisDir_[2] = 0.0;
  int mode = CONSTANT;

  gfPlugins::ArgParser args(error, style);
  args.real("lambda", lambda_, Range::atLeast(0.0))
      .required()
      .info("SPEC eq. 12 ratio f_Ew/(m g)");
  args.word("mode", mode, {"constant", "twowalls", "cylinder"}).required();
  args.reals("direction", dir_, 3, true).info("dx dy dz");
  // twowalls takes a Cartesian axis name, cylinder a direction vector
  args.reals("axis", axisDir_, 3, true)
      .info("ax ay az (cylinder)")
      .orWord({"x", "y", "z"}, axis_);
  args.real("lo", lo_).info("wall position");
  args.real("hi", hi_).info("wall position");
  args.reals("point", point_, 3).info("px py pz");
  args.real("radius", radius_, Range::above(0.0)).info("pipe radius");
  args.real("dref", dref_, Range::above(0.0)).info("length");
  args.real("g", g_, Range::above(0.0))
      .info("m/s^2")
      .orWord("gravity", gFromGravity_);
  args.yesNo("coulomb", coulomb_);
  args.real("charge", charge_).info("C per particle");
  args.real("cutoff", cutoff_, Range::above(0.0)).info("length");
  args.parse(narg, arg);
  mode_ = static_cast<Mode>(mode);
  drefGiven_ = args.given("dref");

  if (mode_ == CONSTANT) {
    args.needs("mode constant", {"direction"});
    args.excludes("mode constant (its geometry is keyword 'direction' only)",
                  {"axis", "lo", "hi", "point", "radius", "dref"});
  } else if (mode_ == TWOWALLS) {
    args.needs("mode twowalls", {"axis", "lo", "hi"});
    if (axis_ < 0)
      args.fail("mode twowalls needs keyword 'axis' x, y or z (not a vector)");
    args.excludes("mode twowalls", {"direction", "point", "radius"});
    if (!(hi_ > lo_))
      args.fail("keywords 'lo' and 'hi' must satisfy lo < hi");
    if (!drefGiven_)
      dref_ = 0.25 * (hi_ - lo_);
  } else {
    args.needs("mode cylinder", {"point", "axis", "radius"});
    if (axis_ >= 0)
      args.fail("mode cylinder needs keyword 'axis' ax ay az (a vector, not "
                "x, y or z)");
    args.excludes("mode cylinder", {"direction", "lo", "hi"});
    // the wall gap of a pipe is its diameter
    if (!drefGiven_)
      dref_ = 0.25 * (2.0 * radius_);
  }
  if (coulomb_)
    args.needs("'coulomb yes'", {"charge", "cutoff"});
  else
    args.excludes("'coulomb no' (charge and cutoff need 'coulomb yes')",
                  {"charge", "cutoff"});

  vector_flag = 1;
  size_vector = 6;
  global_freq = 1;
  extvector = 1;
  for (int k = 0; k < 6; ++k)
    ftotal_[k] = ftotalAll_[k] = 0.0;
}

int FixWallElectrostatic::setmask() { return POST_FORCE; }

void FixWallElectrostatic::init() {
  if (!atom->rmass_flag || !atom->radius_flag)
    error->all(FLERR, "Fix wall/electrostatic needs atom_style sphere "
                      "(per-atom radius and mass)");
  if (gFromGravity_) {
    int found = -1;
    for (int i = 0; i < modify->nfix; ++i)
      if (strcmp(modify->fix[i]->style, "gravity") == 0)
        found = i;
    if (found < 0)
      error->all(FLERR, "Fix wall/electrostatic: keyword 'g gravity' needs a "
                        "fix gravity");
    double gv[3];
    static_cast<FixGravity *>(modify->fix[found])->get_gravity(gv);
    g_ = std::sqrt(gv[0] * gv[0] + gv[1] * gv[1] + gv[2] * gv[2]);
  }
  if (coulomb_) {
    // A fix cannot reverse-communicate forces on ghosts after the pair
    // stage, so a full list lets each owner add only its own share.
    gfPlugins::requestFullList(lmp, this);
  }
}

void FixWallElectrostatic::init_list(int, NeighList *ptr) { list_ = ptr; }

void FixWallElectrostatic::setup(int vflag) {
  if (coulomb_ && cutoff_ > neighbor->cutneighmax)
    error->all(FLERR, "Fix wall/electrostatic: keyword 'cutoff' exceeds the "
                      "neighbor cutoff; raise the neighbor skin");
  post_force(vflag);
}

void FixWallElectrostatic::post_force(int) {
  double **x = atom->x;
  double **f = atom->f;
  double *rmass = atom->rmass;
  double *radius = atom->radius;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  reduced_ = false;
  for (int k = 0; k < 6; ++k)
    ftotal_[k] = 0.0;

  namespace L = gfPlugins::law;
  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & groupbit))
      continue;
    double fi[3] = {0.0, 0.0, 0.0};
    if (mode_ == CONSTANT) {
      const double mag = L::wallForceMagnitude(lambda_, rmass[i], g_);
      for (int k = 0; k < 3; ++k)
        fi[k] = mag * dir_[k];
    } else if (mode_ == TWOWALLS) {
      fi[axis_] = L::twoWallsAxialForce(lambda_, rmass[i], g_, dref_, lo_, hi_,
                                        x[i][axis_], radius[i]);
    } else {
      double d[3], rad[3];
      for (int k = 0; k < 3; ++k)
        d[k] = x[i][k] - point_[k];
      const double along =
          d[0] * axisDir_[0] + d[1] * axisDir_[1] + d[2] * axisDir_[2];
      for (int k = 0; k < 3; ++k)
        rad[k] = d[k] - along * axisDir_[k];
      const double r =
          std::sqrt(rad[0] * rad[0] + rad[1] * rad[1] + rad[2] * rad[2]);
      // on the axis the radial direction is undefined and symmetry gives 0
      if (r > 0.0) {
        const double fr = L::cylinderRadialForce(lambda_, rmass[i], g_, dref_,
                                                 radius_, r, radius[i]);
        for (int k = 0; k < 3; ++k)
          fi[k] = fr * rad[k] / r;
      }
    }
    for (int k = 0; k < 3; ++k) {
      f[i][k] += fi[k];
      ftotal_[k] += fi[k];
    }
  }

  if (!coulomb_ || !list_)
    return;
  const double rc2 = cutoff_ * cutoff_;
  for (int ii = 0; ii < list_->inum; ++ii) {
    const int i = list_->ilist[ii];
    if (!(mask[i] & groupbit))
      continue;
    const int *jlist = list_->firstneigh[i];
    for (int jj = 0; jj < list_->numneigh[i]; ++jj) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!(mask[j] & groupbit))
        continue;
      double d[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
      const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      if (r2 >= rc2 || r2 <= 0.0)
        continue;
      const double r = std::sqrt(r2);
      // SPEC section 5: like charges repel along the centre line
      const double fmag = L::coulombForce(charge_, charge_, r);
      for (int k = 0; k < 3; ++k) {
        f[i][k] += fmag * d[k] / r;
        ftotal_[3 + k] += fmag * d[k] / r;
      }
    }
  }
}

double FixWallElectrostatic::compute_vector(int n) {
  if (!reduced_) {
    MPI_Allreduce(ftotal_, ftotalAll_, 6, MPI_DOUBLE, MPI_SUM, world);
    reduced_ = true;
  }
  return ftotalAll_[n];
}
