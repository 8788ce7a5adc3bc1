/* ----------------------------------------------------------------------
   fix couple/granular: adds the fluid force that the CFD side computed at
   the last coupling step to every particle on every DEM step until the
   next exchange. The force lives in a fix property/atom (cfdForce) so that
   it migrates with its atom between processors and survives re-sorting;
   atoms created after the exchange (breakage daughters) start at zero.

   Syntax: fix ID group couple/granular [property NAME]
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
FixStyle(couple / granular, FixCoupleGranular)
#else

#ifndef LMP_FIX_COUPLE_GRANULAR_H
#define LMP_FIX_COUPLE_GRANULAR_H

#include "fix.h"

namespace LAMMPS_NS {

class FixCoupleGranular : public Fix {
public:
  FixCoupleGranular(class LAMMPS *, int, char **);
  int setmask();
  void init();
  void setup(int);
  void post_force(int);
  double compute_vector(int);

  double **force(); // per-atom storage, nlocal x 3
  void zero();

private:
  char propertyName[64];
  class FixPropertyAtom *property;
  double ftotal[3];
  int ftotalFlag;
};

} // namespace LAMMPS_NS

#endif
#endif
