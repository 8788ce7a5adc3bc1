#include "fix_wall_electrostatic.h"

#include "atom.h"
#include "error.h"
#include "fix_gravity.h"
#include "force.h"
#include "gf_fix_util.h"
#include "gf_laws.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"

#include <cmath>
#include <cstring>
#include <mpi.h>
#include <string>

using namespace LAMMPS_NS;
using namespace FixConst;
using gfPlugins::argReal;
using gfPlugins::fail;
using gfPlugins::needValues;

namespace {
const char *kStyle = "wall/electrostatic";

void normalise(double *v, Error *error, const char *keyword) {
  const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (len <= 0.0)
    fail(error,
         std::string("Illegal fix wall/electrostatic command: keyword '") +
             keyword + "' needs a non-zero vector");
  for (int k = 0; k < 3; ++k)
    v[k] /= len;
}
} // namespace

FixWallElectrostatic::FixWallElectrostatic(LAMMPS *lmp, int narg, char **arg)
    : Fix(lmp, narg, arg), mode_(CONSTANT), lambda_(-1.0), g_(9.81),
      gFromGravity_(false), axis_(-1), lo_(0), hi_(0), radius_(-1.0),
      dref_(0.0), drefGiven_(false), coulomb_(false), charge_(0.0),
      cutoff_(-1.0), list_(nullptr), reduced_(false) {
  dir_[0] = dir_[1] = dir_[2] = 0.0;
  point_[0] = point_[1] = point_[2] = 0.0;
  axisDir_[0] = axisDir_[1] = axisDir_[2] = 0.0;
  bool haveMode = false, haveDir = false, haveAxis = false, haveLo = false,
       haveHi = false, havePoint = false, haveRadius = false,
       haveCharge = false, haveCutoff = false;
  const char *modeName = "";

  for (int i = 3; i < narg;) {
    const char *k = arg[i];
    if (strcmp(k, "lambda") == 0) {
      needValues(error, kStyle, narg, i, 1, k, "one value (Lambda >= 0)");
      lambda_ = argReal(error, kStyle, k, arg[i + 1]);
      if (lambda_ < 0.0)
        fail(error, "Illegal fix wall/electrostatic command: keyword 'lambda' "
                    "must be >= 0 (SPEC eq. 12 ratio f_Ew/(m g))");
      i += 2;
    } else if (strcmp(k, "mode") == 0) {
      needValues(error, kStyle, narg, i, 1, k,
                 "one of 'constant', 'twowalls', 'cylinder'");
      modeName = arg[i + 1];
      if (strcmp(modeName, "constant") == 0)
        mode_ = CONSTANT;
      else if (strcmp(modeName, "twowalls") == 0)
        mode_ = TWOWALLS;
      else if (strcmp(modeName, "cylinder") == 0)
        mode_ = CYLINDER;
      else
        fail(error, std::string("Illegal fix wall/electrostatic command: "
                                "keyword 'mode' got '") +
                        modeName +
                        "'; allowed values are 'constant', 'twowalls', "
                        "'cylinder'");
      haveMode = true;
      i += 2;
    } else if (strcmp(k, "direction") == 0) {
      needValues(error, kStyle, narg, i, 3, k, "three values (dx dy dz)");
      for (int d = 0; d < 3; ++d)
        dir_[d] = argReal(error, kStyle, k, arg[i + 1 + d]);
      normalise(dir_, error, k);
      haveDir = true;
      i += 4;
    } else if (strcmp(k, "axis") == 0) {
      // twowalls takes a Cartesian axis name, cylinder a direction vector
      if (i + 1 < narg &&
          (strcmp(arg[i + 1], "x") == 0 || strcmp(arg[i + 1], "y") == 0 ||
           strcmp(arg[i + 1], "z") == 0)) {
        axis_ = arg[i + 1][0] - 'x';
        i += 2;
      } else {
        needValues(error, kStyle, narg, i, 3, k,
                   "'x', 'y' or 'z' (twowalls) or three values ax ay az "
                   "(cylinder)");
        for (int d = 0; d < 3; ++d)
          axisDir_[d] = argReal(error, kStyle, k, arg[i + 1 + d]);
        normalise(axisDir_, error, k);
        i += 4;
      }
      haveAxis = true;
    } else if (strcmp(k, "lo") == 0 || strcmp(k, "hi") == 0) {
      needValues(error, kStyle, narg, i, 1, k, "one value (wall position)");
      const double v = argReal(error, kStyle, k, arg[i + 1]);
      if (k[0] == 'l') {
        lo_ = v;
        haveLo = true;
      } else {
        hi_ = v;
        haveHi = true;
      }
      i += 2;
    } else if (strcmp(k, "point") == 0) {
      needValues(error, kStyle, narg, i, 3, k, "three values (px py pz)");
      for (int d = 0; d < 3; ++d)
        point_[d] = argReal(error, kStyle, k, arg[i + 1 + d]);
      havePoint = true;
      i += 4;
    } else if (strcmp(k, "radius") == 0) {
      needValues(error, kStyle, narg, i, 1, k, "one value (pipe radius > 0)");
      radius_ = argReal(error, kStyle, k, arg[i + 1]);
      if (radius_ <= 0.0)
        fail(error, "Illegal fix wall/electrostatic command: keyword "
                    "'radius' must be > 0");
      haveRadius = true;
      i += 2;
    } else if (strcmp(k, "dref") == 0) {
      needValues(error, kStyle, narg, i, 1, k, "one value (length > 0)");
      dref_ = argReal(error, kStyle, k, arg[i + 1]);
      if (dref_ <= 0.0)
        fail(error, "Illegal fix wall/electrostatic command: keyword 'dref' "
                    "must be > 0");
      drefGiven_ = true;
      i += 2;
    } else if (strcmp(k, "g") == 0) {
      needValues(error, kStyle, narg, i, 1, k,
                 "a value > 0 or 'gravity' (read from fix gravity)");
      if (strcmp(arg[i + 1], "gravity") == 0) {
        gFromGravity_ = true;
      } else {
        g_ = argReal(error, kStyle, k, arg[i + 1]);
        if (g_ <= 0.0)
          fail(error, "Illegal fix wall/electrostatic command: keyword 'g' "
                      "must be > 0 or 'gravity'");
      }
      i += 2;
    } else if (strcmp(k, "coulomb") == 0) {
      needValues(error, kStyle, narg, i, 1, k, "'yes' or 'no'");
      coulomb_ = gfPlugins::argYesNo(error, kStyle, k, arg[i + 1]);
      i += 2;
    } else if (strcmp(k, "charge") == 0) {
      needValues(error, kStyle, narg, i, 1, k, "one value (C per particle)");
      charge_ = argReal(error, kStyle, k, arg[i + 1]);
      haveCharge = true;
      i += 2;
    } else if (strcmp(k, "cutoff") == 0) {
      needValues(error, kStyle, narg, i, 1, k, "one value (length > 0)");
      cutoff_ = argReal(error, kStyle, k, arg[i + 1]);
      if (cutoff_ <= 0.0)
        fail(error, "Illegal fix wall/electrostatic command: keyword "
                    "'cutoff' must be > 0");
      haveCutoff = true;
      i += 2;
    } else {
      fail(error, std::string("Illegal fix wall/electrostatic command: "
                              "unknown keyword '") +
                      k +
                      "'; allowed keywords are lambda, mode, direction, "
                      "axis, lo, hi, point, radius, dref, g, coulomb, "
                      "charge, cutoff");
    }
  }

  if (lambda_ < 0.0)
    fail(error, "Illegal fix wall/electrostatic command: keyword 'lambda' is "
                "missing");
  if (!haveMode)
    fail(error, "Illegal fix wall/electrostatic command: keyword 'mode' is "
                "missing; allowed values are 'constant', 'twowalls', "
                "'cylinder'");
  if (mode_ == CONSTANT) {
    if (!haveDir)
      fail(error, "Illegal fix wall/electrostatic command: mode constant "
                  "needs keyword 'direction'");
    if (haveAxis || haveLo || haveHi || havePoint || haveRadius || drefGiven_)
      fail(error, "Illegal fix wall/electrostatic command: mode constant "
                  "takes only keyword 'direction' for its geometry (not "
                  "axis, lo, hi, point, radius, dref)");
  } else if (mode_ == TWOWALLS) {
    if (axis_ < 0 || !haveLo || !haveHi)
      fail(error, "Illegal fix wall/electrostatic command: mode twowalls "
                  "needs keywords 'axis' (x, y or z), 'lo' and 'hi'");
    if (haveDir || havePoint || haveRadius)
      fail(error, "Illegal fix wall/electrostatic command: mode twowalls does "
                  "not take keywords 'direction', 'point', 'radius'");
    if (!(hi_ > lo_))
      fail(error, "Illegal fix wall/electrostatic command: keywords 'lo' and "
                  "'hi' must satisfy lo < hi");
    if (!drefGiven_)
      dref_ = 0.25 * (hi_ - lo_);
  } else {
    if (!haveAxis || axis_ >= 0 || !havePoint || !haveRadius)
      fail(error, "Illegal fix wall/electrostatic command: mode cylinder "
                  "needs keywords 'point' px py pz, 'axis' ax ay az and "
                  "'radius' R");
    if (haveDir || haveLo || haveHi)
      fail(error, "Illegal fix wall/electrostatic command: mode cylinder does "
                  "not take keywords 'direction', 'lo', 'hi'");
    // the wall gap of a pipe is its diameter
    if (!drefGiven_)
      dref_ = 0.25 * (2.0 * radius_);
  }
  if (coulomb_ && (!haveCharge || !haveCutoff))
    fail(error, "Illegal fix wall/electrostatic command: 'coulomb yes' needs "
                "keywords 'charge' and 'cutoff'");
  if (!coulomb_ && (haveCharge || haveCutoff))
    fail(error, "Illegal fix wall/electrostatic command: keywords 'charge' "
                "and 'cutoff' need 'coulomb yes'");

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
    const int irequest = neighbor->request(this);
    neighbor->requests[irequest]->pair = 0;
    neighbor->requests[irequest]->fix = 1;
    neighbor->requests[irequest]->half = 0;
    neighbor->requests[irequest]->full = 1;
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
