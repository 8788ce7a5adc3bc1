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
    : Fix(lmp, narg, arg), property(nullptr), ftotalFlag(0) {
  std::strcpy(propertyName, "cfdForce");
  int iarg = 3;
  while (iarg < narg) {
    if (std::strcmp(arg[iarg], "property") == 0) {
      if (iarg + 1 >= narg || std::strlen(arg[iarg + 1]) >= 64)
        error->all(FLERR, "Illegal fix couple/granular command: keyword "
                          "'property' needs a name (< 64 characters)");
      std::strcpy(propertyName, arg[iarg + 1]);
      iarg += 2;
    } else {
      char msg[256];
      std::snprintf(msg, sizeof(msg),
                    "Illegal fix couple/granular command: unknown keyword "
                    "'%s' (allowed: property)",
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
}

void FixCoupleGranular::setup(int vflag) { post_force(vflag); }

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
