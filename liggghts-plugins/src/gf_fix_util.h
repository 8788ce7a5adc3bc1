// Particle-particle contacts shared by the contact-based plugin styles.
#ifndef GF_FIX_UTIL_H
#define GF_FIX_UTIL_H

#include <cmath>

namespace LAMMPS_NS {
class Fix;
class LAMMPS;
class NeighList;
} // namespace LAMMPS_NS

namespace gfPlugins {

// From Fix::init(). With newton_pair off the pair style's half list holds
// every pair of an owned atom, so it is shared at no extra build cost
// (returns true); otherwise a full list of the fix's own is requested
// (torques and contact memory on ghosts are not summed back). Nothing is
// requested when the fix does not look at particle pairs.
bool requestContactList(LAMMPS_NS::LAMMPS *lmp, LAMMPS_NS::Fix *fix,
                        bool particles);
// Requests a full list of the fix's own (neighbor->request from init()).
void requestFullList(LAMMPS_NS::LAMMPS *lmp, LAMMPS_NS::Fix *fix);
// The list to loop: the pair style's or the fix's own (may be NULL).
LAMMPS_NS::NeighList *contactList(LAMMPS_NS::LAMMPS *lmp, bool usePairList,
                                  LAMMPS_NS::NeighList *own);

// A touching pair i, j: unit normal from j toward i and the overlap
// (sum of radii minus distance); false when apart or coincident.
inline bool touching(double **x, const double *radius, int i, int j, double *n,
                     double &overlap) {
  const double d[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
  const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  const double rsum = radius[i] + radius[j];
  if (r2 >= rsum * rsum || r2 <= 0.0)
    return false;
  const double r = std::sqrt(r2);
  for (int k = 0; k < 3; ++k)
    n[k] = d[k] / r;
  overlap = rsum - r;
  return true;
}

} // namespace gfPlugins

#endif
