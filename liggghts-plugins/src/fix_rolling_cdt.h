/* ----------------------------------------------------------------------
   granularFlows plugin for LIGGGHTS 3.8 (registered at run time)

   fix rolling/cdt: constant directional torque rolling resistance of
   SPEC section 1, mu_r a length, per particle-particle and particle-wall
   contact, clamped so it cannot reverse a rotation within one step.
   law own (default): against the particle's own w_i (the study's form);
   law relative: against the tangential part of w_i - w_j.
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

  enum Law { OWN = 0, RELATIVE = 1 }; // order of the 'law' keyword's words

private:
  int law_;
  double muR_;
  double kn_, knWall_;
  bool knFromPair_;
  bool particles_;
  gfPlugins::WallSet *walls_;
  class NeighList *list_;
  bool usePairList_; // reuse the pair style's half list (newton_pair off)
  class FixPropertyGlobal *knProp_;
  // k_n of every type pair, (ntypes+1)^2 from the property at setup (or
  // kn_ / knWall_): no per-contact virtual call into the property fix
  std::vector<double> knTable_;
  int knStride_;
  // law own: sum of |f_cn| over the contacts of each owned atom and their
  // number, applied once per atom along -w_i after all contacts are seen
  std::vector<double> sumFcn_;
  std::vector<int> nContacts_;
  double stats_[2], statsAll_[2];
  bool reduced_;
  void fillKnTable();
  void applyOwn(int nlocal, double dt);
};

} // namespace LAMMPS_NS

#endif
#endif
