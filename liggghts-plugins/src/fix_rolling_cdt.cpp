#include "fix_rolling_cdt.h"

#include "atom.h"
#include "error.h"
#include "fix_property_global.h"
#include "force.h"
#include "gf_args.h"
#include "gf_fix_util.h"
#include "gf_laws.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <mpi.h>

using namespace LAMMPS_NS;
using namespace FixConst;
using gfPlugins::Range;

FixRollingCdt::FixRollingCdt(LAMMPS *lmp, int narg, char **arg)
    : Fix(lmp, narg, arg), muR_(-1.0), kn_(-1.0), knWall_(-1.0),
      knFromPair_(false), particles_(true), walls_(new gfPlugins::WallSet(lmp)),
      list_(nullptr), usePairList_(false), knProp_(nullptr), reduced_(false) {
  gfPlugins::ArgParser args(error, style);
  args.real("mu_r", muR_, Range::atLeast(0.0)).required().info("a length, m");
  args.real("kn", kn_, Range::above(0.0))
      .required()
      .info("N/m")
      .orWord("pair", knFromPair_);
  args.real("kn_wall", knWall_, Range::above(0.0)).info("N/m");
  walls_->addKeywords(args);
  args.yesNo("particles", particles_);
  args.parse(narg, arg);
  if (knFromPair_ && args.given("kn_wall"))
    args.fail("keywords 'kn pair' and 'kn_wall' contradict (pair stiffness "
              "is used for walls too)");
  if (knWall_ < 0.0)
    knWall_ = kn_;
  vector_flag = 1;
  size_vector = 2;
  global_freq = 1;
  extvector = 1;
  stats_[0] = stats_[1] = statsAll_[0] = statsAll_[1] = 0.0;
}

FixRollingCdt::~FixRollingCdt() { delete walls_; }

int FixRollingCdt::setmask() { return POST_FORCE; }

void FixRollingCdt::init() {
  if (!atom->rmass_flag || !atom->radius_flag || !atom->omega_flag ||
      !atom->torque_flag)
    error->all(FLERR, "Fix rolling/cdt needs atom_style sphere");
  if (knFromPair_) {
    const int nt = atom->ntypes;
    knProp_ = static_cast<FixPropertyGlobal *>(modify->find_fix_property(
        "kn", "property/global", "peratomtypepair", nt, nt, style, false));
    if (!knProp_)
      error->all(FLERR, "Fix rolling/cdt: 'kn pair' needs fix property/global "
                        "kn peratomtypepair (pair style hooke/stiffness)");
  }
  walls_->init();
  usePairList_ = gfPlugins::requestContactList(lmp, this, particles_);
}

void FixRollingCdt::init_list(int, NeighList *ptr) { list_ = ptr; }

void FixRollingCdt::setup(int vflag) { post_force(vflag); }

double FixRollingCdt::knOf(int itype, int jtype) const {
  if (knProp_)
    return knProp_->compute_array(itype - 1, jtype - 1);
  return kn_;
}

void FixRollingCdt::post_force(int) {
  namespace L = gfPlugins::law;
  double **x = atom->x;
  double **omega = atom->omega;
  double **torque = atom->torque;
  double *radius = atom->radius;
  double *rmass = atom->rmass;
  int *mask = atom->mask;
  int *type = atom->type;
  const int nlocal = atom->nlocal;
  const double dt = update->dt;
  reduced_ = false;
  stats_[0] = stats_[1] = 0.0;

  // SPEC section 1: torque mu_r |f_cn| against the tangential part of the
  // relative rotation; |f_cn| = k_n delta_n, the elastic normal force that
  // LIGGGHTS' own cdt model also uses (damping excluded so that a resting
  // contact carries exactly its weight).
  auto apply = [&](int i, double wr[3], const double *n, double fcn,
                   double iEff) {
    const double wn = wr[0] * n[0] + wr[1] * n[1] + wr[2] * n[2];
    double wt[3] = {wr[0] - wn * n[0], wr[1] - wn * n[1], wr[2] - wn * n[2]};
    const double wmag =
        std::sqrt(wt[0] * wt[0] + wt[1] * wt[1] + wt[2] * wt[2]);
    if (wmag <= 0.0)
      return;
    const double t = L::rollingTorque(muR_, fcn, wmag, iEff, dt);
    for (int k = 0; k < 3; ++k)
      torque[i][k] -= t * wt[k] / wmag;
    stats_[0] += 1.0;
    stats_[1] += t;
  };

  NeighList *nl = gfPlugins::contactList(lmp, usePairList_, list_);
  if (particles_ && nl) {
    for (int ii = 0; ii < nl->inum; ++ii) {
      const int i = nl->ilist[ii];
      if (!(mask[i] & groupbit))
        continue;
      const int *jlist = nl->firstneigh[i];
      const double ii_ = 0.4 * rmass[i] * radius[i] * radius[i];
      for (int jj = 0; jj < nl->numneigh[i]; ++jj) {
        const int j = jlist[jj] & NEIGHMASK;
        if (!(mask[j] & groupbit))
          continue;
        double n[3], overlap;
        if (!gfPlugins::touching(x, radius, i, j, n, overlap))
          continue;
        const double fcn = knOf(type[i], type[j]) * overlap;
        const double ij_ = 0.4 * rmass[j] * radius[j] * radius[j];
        double wr[3] = {omega[i][0] - omega[j][0], omega[i][1] - omega[j][1],
                        omega[i][2] - omega[j][2]};
        apply(i, wr, n, fcn, ii_ * ij_ / (ii_ + ij_));
        // a half list holds the pair once: the owner of j gets its side
        // here (ghost j is handled by its own processor's list)
        if (usePairList_ && j < nlocal) {
          double wrj[3] = {-wr[0], -wr[1], -wr[2]};
          const double nj[3] = {-n[0], -n[1], -n[2]};
          apply(j, wrj, nj, fcn, ii_ * ij_ / (ii_ + ij_));
        }
      }
    }
  }

  // a wall does not rotate: w_r = w_i (SPEC section 1, wall contacts)
  if (walls_->count() > 0)
    walls_->forEachContact(groupbit, [&](int i,
                                         const gfPlugins::WallContact &c) {
      // a wall has its own type in the pair table (the fix's own planes
      // have none: the particle's type stands in)
      const double kn =
          knProp_ ? knOf(type[i], c.type > 0 ? c.type : type[i]) : knWall_;
      double wr[3] = {omega[i][0], omega[i][1], omega[i][2]};
      apply(i, wr, c.n, kn * c.overlap, 0.4 * rmass[i] * radius[i] * radius[i]);
    });
}

double FixRollingCdt::compute_vector(int n) {
  if (!reduced_) {
    MPI_Allreduce(stats_, statsAll_, 2, MPI_DOUBLE, MPI_SUM, world);
    reduced_ = true;
  }
  return statsAll_[n];
}
