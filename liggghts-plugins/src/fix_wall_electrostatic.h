/* ----------------------------------------------------------------------
   granularFlows plugin for LIGGGHTS 3.8 (registered at run time)

   fix wall/electrostatic: SPEC eq. 12 wall force Lambda m g in three
   geometries, plus optional particle-particle Coulomb repulsion.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS

FixStyle(wall / electrostatic, FixWallElectrostatic)

#else

#ifndef GF_FIX_WALL_ELECTROSTATIC_H
#define GF_FIX_WALL_ELECTROSTATIC_H

#include "fix.h"

namespace LAMMPS_NS {

class FixWallElectrostatic : public Fix {
public:
  FixWallElectrostatic(class LAMMPS *, int, char **);
  int setmask();
  void init();
  void init_list(int, class NeighList *);
  void setup(int);
  void post_force(int);
  double compute_vector(int);

private:
  enum Mode { CONSTANT, TWOWALLS, CYLINDER };
  Mode mode_;
  double lambda_;
  double g_;
  bool gFromGravity_;
  double dir_[3];     // constant: unit direction
  int axis_;          // twowalls: 0,1,2
  double lo_, hi_;    // twowalls: wall positions
  double point_[3];   // cylinder: a point on the axis
  double axisDir_[3]; // cylinder: unit axis
  double radius_;     // cylinder: pipe radius
  double dref_;
  bool drefGiven_;
  bool coulomb_;
  double charge_, cutoff_;
  class NeighList *list_;
  double ftotal_[6], ftotalAll_[6];
  bool reduced_;
};

} // namespace LAMMPS_NS

#endif
#endif
