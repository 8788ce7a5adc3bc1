/* ----------------------------------------------------------------------
   fix couple/granular: adds the fluid force that the CFD side computed at
   the last coupling step to every particle on every DEM step until the
   next exchange. The force lives in a fix property/atom (cfdForce) so that
   it migrates with its atom between processors and survives re-sorting;
   atoms created after the exchange (breakage daughters) start at zero.

   A run that continues without set-up starts its first half-kick with the
   total force and torque of the previous step's end, which carried the
   previous interval's fluid force; a set-up recomputes them (with full-step
   velocities in the damping, the new fluid force and no history update),
   so a restarted run would differ from one that went on. hold() keeps the
   total force and torque in a fix property/atom (keyword held, 7 values:
   force, torque, a flag) that migrates, sorts and is written to restart
   files with its atom; the next set-up puts them back for the atoms that
   carry one, restarted or not.

   Syntax: fix ID group couple/granular [property NAME] [held NAME]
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
  // Keeps the total force and torque of every local atom for the next
  // set-up (before write_restart, which may move atoms between ranks
  // without their forces)
  void hold();

private:
  char propertyName[64];
  char heldName[64];
  class FixPropertyAtom *property;
  class FixPropertyAtom *held;
  double ftotal[3];
  int ftotalFlag;
};

} // namespace LAMMPS_NS

#endif
#endif
