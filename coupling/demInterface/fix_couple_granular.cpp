#include "fix_couple_granular.h"

#include "atom.h"
#include "error.h"
#include "fix_property_atom.h"
#include "modify.h"

#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;
using namespace FixConst;

FixCoupleGranular::FixCoupleGranular(LAMMPS *lmp, int narg, char **arg)
    : Fix(lmp, narg, arg), property(nullptr), held(nullptr), ftotalFlag(0) {
  std::strcpy(propertyName, "cfdForce");
  heldName[0] = '\0';
  int iarg = 3;
  while (iarg < narg) {
    const bool isProperty = std::strcmp(arg[iarg], "property") == 0;
    if (isProperty || std::strcmp(arg[iarg], "held") == 0) {
      if (iarg + 1 >= narg || std::strlen(arg[iarg + 1]) >= 64) {
        char msg[256];
        std::snprintf(msg, sizeof(msg),
                      "Illegal fix couple/granular command: keyword '%s' "
                      "needs a name (< 64 characters)",
                      arg[iarg]);
        error->all(FLERR, msg);
      }
      std::strcpy(isProperty ? propertyName : heldName, arg[iarg + 1]);
      iarg += 2;
    } else {
      char msg[256];
      std::snprintf(msg, sizeof(msg),
                    "Illegal fix couple/granular command: unknown keyword "
                    "'%s' (allowed: property, held)",
                    arg[iarg]);
      error->all(FLERR, msg);
    }
  }
  vector_flag = 1;
  size_vector = 3;
  global_freq = 1;
  extvector = 1;
  ftotal[0] = ftotal[1] = ftotal[2] = 0.0;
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
  post_force(vflag);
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
    // once: a later set-up without a hold (a new input command) recomputes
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

void FixCoupleGranular::zero() {
  double **fc = force();
  for (int i = 0; i < atom->nlocal; ++i)
    fc[i][0] = fc[i][1] = fc[i][2] = 0.0;
}

void FixCoupleGranular::post_force(int) {
  double **f = atom->f;
  double **fc = property->array_atom;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; ++i) {
    if (mask[i] & groupbit) {
      f[i][0] += fc[i][0];
      f[i][1] += fc[i][1];
      f[i][2] += fc[i][2];
    }
  }
  ftotalFlag = 0;
}

double FixCoupleGranular::compute_vector(int n) {
  if (!ftotalFlag) {
    double local[3] = {0.0, 0.0, 0.0};
    double **fc = property->array_atom;
    for (int i = 0; i < atom->nlocal; ++i)
      for (int k = 0; k < 3; ++k)
        local[k] += fc[i][k];
    MPI_Allreduce(local, ftotal, 3, MPI_DOUBLE, MPI_SUM, world);
    ftotalFlag = 1;
  }
  return ftotal[n];
}
