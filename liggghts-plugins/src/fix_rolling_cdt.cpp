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
    : Fix(lmp, narg, arg), law_(OWN), muR_(-1.0), kn_(-1.0), knWall_(-1.0),
      knFromPair_(false), particles_(true), walls_(new gfPlugins::WallSet(lmp)),
      list_(nullptr), usePairList_(false), knProp_(nullptr), knStride_(0),
      reduced_(false) {
  gfPlugins::ArgParser args(error, style);
  args.word("law", law_, {"own", "relative"});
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

void FixRollingCdt::setup(int vflag) {
  fillKnTable();
  post_force(vflag);
}

// The stiffness of every type pair, read once per run (the pair style reads
// its kn at init as well); row 0 and column 0 are unused (types start at 1).
void FixRollingCdt::fillKnTable() {
  const int nt = atom->ntypes;
  knStride_ = nt + 1;
  knTable_.assign(knStride_ * knStride_, kn_);
  if (knProp_)
    for (int a = 1; a <= nt; ++a)
      for (int b = 1; b <= nt; ++b)
        knTable_[a * knStride_ + b] = knProp_->compute_array(a - 1, b - 1);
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
  const bool own = law_ == OWN;
  const double *knTab = knTable_.data();
  const int stride = knStride_;
  reduced_ = false;
  stats_[0] = stats_[1] = 0.0;
  if (own) {
    sumFcn_.assign(nlocal, 0.0);
    nContacts_.assign(nlocal, 0);
  }

  // law relative, SPEC section 1 ("relative rolling"): per contact a torque
  // mu_r |f_cn| against the tangential part of w_r = w_i - w_j (w_i at a
  // wall), clamped with the inertia I_eff that w_r sees; |f_cn| = k_n
  // delta_n, the elastic normal force that LIGGGHTS' own cdt model also uses
  // (damping excluded so that a resting contact carries exactly its weight).
  auto apply = [&](int i, const double *wr, const double *n, double fcn,
                   double iEff) {
    double tv[3];
    const double t = L::relativeRollingTorque(muR_, fcn, wr, n, iEff, dt, tv);
    if (t < 0.0)
      return;
    for (int k = 0; k < 3; ++k)
      torque[i][k] += tv[k];
    stats_[0] += 1.0;
    stats_[1] += t;
  };

  NeighList *nl = gfPlugins::contactList(lmp, usePairList_, list_);
  if (particles_ && nl) {
    const int *ilist = nl->ilist;
    const int *numneigh = nl->numneigh;
    int **firstneigh = nl->firstneigh;
    const int inum = nl->inum;
    // every atom is in group all
    const bool all = groupbit == 1;
    for (int ii = 0; ii < inum; ++ii) {
      const int i = ilist[ii];
      if (!all && !(mask[i] & groupbit))
        continue;
      const int *jlist = firstneigh[i];
      const int jnum = numneigh[i];
      const double *knRow = knTab + type[i] * stride;
      const double ii_ = 0.4 * rmass[i] * radius[i] * radius[i];
      const double *xi = x[i];
      const double ri = radius[i];
      for (int jj = 0; jj < jnum; ++jj) {
        const int j = jlist[jj] & NEIGHMASK;
        if (!all && !(mask[j] & groupbit))
          continue;
        // gfPlugins::touching, with the normal taken only where it is used
        const double d[3] = {xi[0] - x[j][0], xi[1] - x[j][1], xi[2] - x[j][2]};
        const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        const double rsum = ri + radius[j];
        if (r2 >= rsum * rsum || r2 <= 0.0)
          continue;
        const double r = std::sqrt(r2);
        const double fcn = knRow[type[j]] * (rsum - r);
        if (own) {
          // a half list holds the pair once: j's side is added here when
          // j is owned (a ghost j is counted by its own processor's list)
          sumFcn_[i] += fcn;
          ++nContacts_[i];
          if (usePairList_ && j < nlocal) {
            sumFcn_[j] += fcn;
            ++nContacts_[j];
          }
          continue;
        }
        const double n[3] = {d[0] / r, d[1] / r, d[2] / r};
        const double ij_ = 0.4 * rmass[j] * radius[j] * radius[j];
        const double wr[3] = {omega[i][0] - omega[j][0],
                              omega[i][1] - omega[j][1],
                              omega[i][2] - omega[j][2]};
        double tv[3];
        const double t = L::relativeRollingTorque(
            muR_, fcn, wr, n, ii_ * ij_ / (ii_ + ij_), dt, tv);
        if (t < 0.0)
          continue;
        for (int k = 0; k < 3; ++k)
          torque[i][k] += tv[k];
        stats_[0] += 1.0;
        stats_[1] += t;
        // a half list holds the pair once: the owner of j gets its side
        // here (ghost j is handled by its own processor's list). j's side,
        // with w_j - w_i and -n, is -tv exactly (negation commutes with
        // IEEE rounding), so it is not computed again.
        if (usePairList_ && j < nlocal) {
          for (int k = 0; k < 3; ++k)
            torque[j][k] -= tv[k];
          stats_[0] += 1.0;
          stats_[1] += t;
        }
      }
    }
  }

  // a wall does not rotate: w_r = w_i (SPEC section 1, wall contacts)
  if (walls_->count() > 0)
    walls_->forEachContactByWall(
        groupbit, [&](int i, const gfPlugins::WallContact &c) {
          // a wall has its own type in the pair table (the fix's own planes
          // have none: the particle's type stands in)
          const double kn =
              knProp_
                  ? knTab[type[i] * stride + (c.type > 0 ? c.type : type[i])]
                  : knWall_;
          if (own) {
            sumFcn_[i] += kn * c.overlap;
            ++nContacts_[i];
            return;
          }
          double wr[3] = {omega[i][0], omega[i][1], omega[i][2]};
          apply(i, wr, c.n, kn * c.overlap,
                0.4 * rmass[i] * radius[i] * radius[i]);
        });

  if (own)
    applyOwn(nlocal, dt);
}

// law own (SPEC section 1, the study's form): every contact of particle i
// adds mu_r |f_cn| against i's own angular velocity w_i itself (not its
// part tangential to the contact), so a cluster turning as one body is
// braked, and j gets its own torque, not i's reaction. All these torques
// are parallel to -w_i, so their sum is clamped once with I_i:
// |T_i| <= I_i |w_i| / dt cannot drive w_i through zero within a step,
// however many contacts the particle has.
void FixRollingCdt::applyOwn(int nlocal, double dt) {
  namespace L = gfPlugins::law;
  double **omega = atom->omega;
  double **torque = atom->torque;
  double *radius = atom->radius;
  double *rmass = atom->rmass;
  for (int i = 0; i < nlocal; ++i) {
    if (nContacts_[i] == 0)
      continue;
    const double inertia = 0.4 * rmass[i] * radius[i] * radius[i];
    double tv[3];
    const double t =
        L::ownRollingTorque(muR_, sumFcn_[i], omega[i], inertia, dt, tv);
    if (t < 0.0)
      continue;
    for (int k = 0; k < 3; ++k)
      torque[i][k] += tv[k];
    stats_[0] += nContacts_[i];
    stats_[1] += t;
  }
}

double FixRollingCdt::compute_vector(int n) {
  if (!reduced_) {
    MPI_Allreduce(stats_, statsAll_, 2, MPI_DOUBLE, MPI_SUM, world);
    reduced_ = true;
  }
  return statsAll_[n];
}
