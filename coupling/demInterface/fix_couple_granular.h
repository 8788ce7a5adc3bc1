/* ----------------------------------------------------------------------
   fix couple/granular: adds the fluid force of the last coupling step to
   every particle on every DEM step until the next exchange, in two parts:

   - held (keyword property, 3 values): added unchanged on each DEM step
     (pressure gradient, buoyancy, an explicitly coupled drag);
   - drag (keyword drag, 10 values: beta, u_f(3), promised impulse(3),
     received impulse(3)): the drag beta (u_f - v) of SPEC eq. (1)
     re-evaluated on every DEM step from the particle's current velocity,
     so that a particle relaxing towards the gas within a coupling step
     feels its drag fall (CFDEMcoupling's implicit force scheme). Held
     constant, the drag's error grows with the coupling step (the trade
     study's +5.4 % flow rate at 1e-4 s). The fix sums the impulse each
     particle actually received; the coupling gives the fluid the
     difference to what it promised at the next step, so the two phases
     exchange exactly opposite impulses.

   Both are fix property/atom vectors, so they migrate with their atom,
   survive re-sorting and are written to restart files; atoms created
   after the exchange (breakage daughters) start at zero.

   A run that continues without set-up starts its first half-kick with the
   total force and torque of the previous step's end; a set-up recomputes
   them (with full-step velocities in the damping, the new fluid force and
   no history update), so a restarted run would differ from one that went
   on. hold() keeps the total force and torque in a fix property/atom
   (keyword held, 7 values: force, torque, a flag) that the next set-up
   puts back for the atoms that carry one, restarted or not.

   Syntax: fix ID group couple/granular [property NAME] [drag NAME]
           [held NAME]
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

  double **force(); // per-atom held force, nlocal x 3
  double **drag();  // per-atom drag data, nlocal x 10 (nullptr without)
  // Keeps the total force and torque of every local atom for the next
  // set-up (before write_restart, which may move atoms between ranks
  // without their forces)
  void hold();

  // Largest beta dt / m over all atoms and ranks: the explicit drag update
  // overshoots the gas velocity beyond 1. Collective.
  double maxRelaxation() const;

  // Sum over all ranks of promised minus received drag impulse [N s].
  // Collective.
  void pending(double p[3]) const;

private:
  char propertyName[64];
  char dragName[64];
  char heldName[64];
  class FixPropertyAtom *property;
  class FixPropertyAtom *dragProperty;
  class FixPropertyAtom *held;
  double flast[3]; // this rank's coupling force of the last DEM step
  double ftotal[3];
  int ftotalFlag;
  bool inSetup;
};

} // namespace LAMMPS_NS

#endif
#endif
