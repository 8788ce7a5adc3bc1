#include "fix_couple_granular.h"

#include "atom.h"
#include "error.h"
#include "fix_property_atom.h"
#include "modify.h"
#include "update.h"

#include <algorithm>
#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;
using namespace FixConst;

FixCoupleGranular::FixCoupleGranular(LAMMPS *lmp, int narg, char **arg)
    : Fix(lmp, narg, arg), property(nullptr), dragProperty(nullptr),
      held(nullptr), ftotalFlag(0), inSetup(false) {
  std::strcpy(propertyName, "cfdForce");
  dragName[0] = '\0';
  heldName[0] = '\0';
  int iarg = 3;
  while (iarg < narg) {
    char *target = nullptr;
    if (std::strcmp(arg[iarg], "property") == 0)
      target = propertyName;
    else if (std::strcmp(arg[iarg], "drag") == 0)
      target = dragName;
    else if (std::strcmp(arg[iarg], "held") == 0)
      target = heldName;
    if (target) {
      if (iarg + 1 >= narg || std::strlen(arg[iarg + 1]) >= 64) {
        char msg[256];
        std::snprintf(msg, sizeof(msg),
                      "Illegal fix couple/granular command: keyword '%s' "
                      "needs a name (< 64 characters)",
                      arg[iarg]);
        error->all(FLERR, msg);
      }
      std::strcpy(target, arg[iarg + 1]);
      iarg += 2;
    } else {
      char msg[256];
      std::snprintf(msg, sizeof(msg),
                    "Illegal fix couple/granular command: unknown keyword "
                    "'%s' (allowed: property, drag, held)",
                    arg[iarg]);
      error->all(FLERR, msg);
    }
  }
  vector_flag = 1;
  size_vector = 3;
  global_freq = 1;
  extvector = 1;
  for (int k = 0; k < 3; ++k)
    ftotal[k] = flast[k] = 0.0;
}

int FixCoupleGranular::setmask() { return POST_FORCE; }

void FixCoupleGranular::init() {
  int ifix = modify->find_fix(propertyName);
  if (ifix < 0)
    error->all(FLERR, "fix couple/granular: fix property/atom given by "
                      "keyword 'property' does not exist");
  property = dynamic_cast<FixPropertyAtom *>(modify->fix[ifix]);
  if (!property)
    error->all(FLERR, "fix couple/granular: keyword 'property' must name a "
                      "fix property/atom");
  dragProperty = nullptr;
  if (dragName[0]) {
    ifix = modify->find_fix(dragName);
    if (ifix >= 0)
      dragProperty = dynamic_cast<FixPropertyAtom *>(modify->fix[ifix]);
    if (!dragProperty || dragProperty->get_nvalues() != 10)
      error->all(FLERR, "fix couple/granular: keyword 'drag' must name a "
                        "fix property/atom vector of 10 values");
  }
  held = nullptr;
  if (heldName[0]) {
    ifix = modify->find_fix(heldName);
    if (ifix >= 0)
      held = dynamic_cast<FixPropertyAtom *>(modify->fix[ifix]);
    if (!held || held->get_nvalues() != 7)
      error->all(FLERR, "fix couple/granular: keyword 'held' must name a "
                        "fix property/atom vector of 7 values");
  }
}

void FixCoupleGranular::setup(int vflag) {
  // The set-up's force only starts the first half-kick: a continuing run
  // takes that from the last DEM step, whose impulse is counted there
  inSetup = true;
  post_force(vflag);
  inSetup = false;
  if (!held)
    return;
  // Fixes that add forces come before this one (the coupling creates it
  // after the input script), so the held totals replace all of them
  double **f = atom->f;
  double **t = atom->torque;
  double **h = held->array_atom;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (h[i][6] == 0.0)
      continue;
    for (int k = 0; k < 3; ++k) {
      f[i][k] = h[i][k];
      if (t)
        t[i][k] = h[i][3 + k];
    }
    // once: a later set-up without a hold (a new input command) recomputes;
    // a set-up of zero steps keeps them for the run that follows
    if (update->nsteps > 0)
      h[i][6] = 0.0;
  }
}

void FixCoupleGranular::hold() {
  if (!property)
    init();
  if (!held)
    error->all(FLERR, "fix couple/granular: hold needs keyword 'held'");
  double **f = atom->f;
  double **t = atom->torque;
  double **h = held->array_atom;
  for (int i = 0; i < atom->nlocal; ++i) {
    for (int k = 0; k < 3; ++k) {
      h[i][k] = f[i][k];
      h[i][3 + k] = t ? t[i][k] : 0.0;
    }
    h[i][6] = 1.0;
  }
}

double **FixCoupleGranular::force() {
  if (!property)
    init();
  return property->array_atom;
}

void FixCoupleGranular::post_force(int) {
  double **f = atom->f;
  double **v = atom->v;
  double **fc = property->array_atom;
  double **d = dragProperty ? dragProperty->array_atom : nullptr;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double dt = update->dt;
  double sum[3] = {0.0, 0.0, 0.0};
  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & groupbit))
      continue;
    double fi[3] = {fc[i][0], fc[i][1], fc[i][2]};
    if (d && d[i][0] != 0.0) {
      // SPEC eq. (1): drag from the velocity of this DEM step
      for (int k = 0; k < 3; ++k) {
        const double fd = d[i][0] * (d[i][1 + k] - v[i][k]);
        fi[k] += fd;
        if (!inSetup)
          d[i][7 + k] += dt * fd;
      }
    }
    for (int k = 0; k < 3; ++k) {
      f[i][k] += fi[k];
      sum[k] += fi[k];
    }
  }
  for (int k = 0; k < 3; ++k)
    flast[k] = sum[k];
  ftotalFlag = 0;
}

double **FixCoupleGranular::drag() {
  if (!property)
    init();
  return dragProperty ? dragProperty->array_atom : nullptr;
}

double FixCoupleGranular::maxRelaxation() const {
  double local = 0.0, global = 0.0;
  if (dragProperty) {
    double **d = dragProperty->array_atom;
    const double *m = atom->rmass;
    for (int i = 0; i < atom->nlocal; ++i)
      if (m && m[i] > 0.0)
        local = std::max(local, d[i][0] * update->dt / m[i]);
  }
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_MAX, world);
  return global;
}

void FixCoupleGranular::pending(double p[3]) const {
  double local[3] = {0.0, 0.0, 0.0};
  if (dragProperty) {
    double **d = dragProperty->array_atom;
    for (int i = 0; i < atom->nlocal; ++i)
      for (int k = 0; k < 3; ++k)
        local[k] += d[i][4 + k] - d[i][7 + k];
  }
  MPI_Allreduce(local, p, 3, MPI_DOUBLE, MPI_SUM, world);
}

double FixCoupleGranular::compute_vector(int n) {
  // the coupling force of the last DEM step (held part and drag)
  if (!ftotalFlag) {
    MPI_Allreduce(flast, ftotal, 3, MPI_DOUBLE, MPI_SUM, world);
    ftotalFlag = 1;
  }
  return ftotal[n];
}
