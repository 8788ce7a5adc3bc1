/* ----------------------------------------------------------------------
   granularFlows plugin for LIGGGHTS 3.8 (registered at run time)

   fix rolling/cdt: constant directional torque rolling resistance of
   SPEC section 1, mu_r a length, per particle-particle and particle-wall
   contact, clamped so it cannot reverse a rotation within one step.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS

FixStyle(rolling / cdt, FixRollingCdt)

#else

#ifndef GF_FIX_ROLLING_CDT_H
#define GF_FIX_ROLLING_CDT_H

#include "fix.h"
#include "gf_walls.h"

#include <vector>

namespace LAMMPS_NS {

class FixRollingCdt : public Fix {
public:
  FixRollingCdt(class LAMMPS *, int, char **);
  ~FixRollingCdt();
  int setmask();
  void init();
  void init_list(int, class NeighList *);
  void setup(int);
  void post_force(int);
  double compute_vector(int);

private:
  double muR_;
  double kn_, knWall_;
  bool knFromPair_;
  bool particles_;
  gfPlugins::WallSet *walls_;
  class NeighList *list_;
  bool usePairList_; // reuse the pair style's half list (newton_pair off)
  class FixPropertyGlobal *knProp_;
  double stats_[2], statsAll_[2];
  bool reduced_;
  double knOf(int itype, int jtype) const;
};

} // namespace LAMMPS_NS

#endif
#endif
