#include "gf_fix_util.h"

#include "force.h"
#include "lammps.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "pair.h"

namespace gfPlugins {

bool requestContactList(LAMMPS_NS::LAMMPS *lmp, LAMMPS_NS::Fix *fix,
                        bool particles) {
  const bool usePair =
      particles && lmp->force->pair && !lmp->force->newton_pair;
  if (particles && !usePair)
    requestFullList(lmp, fix);
  return usePair;
}

void requestFullList(LAMMPS_NS::LAMMPS *lmp, LAMMPS_NS::Fix *fix) {
  LAMMPS_NS::Neighbor *nb = lmp->neighbor;
  const int irequest = nb->request(fix);
  nb->requests[irequest]->pair = 0;
  nb->requests[irequest]->fix = 1;
  nb->requests[irequest]->half = 0;
  nb->requests[irequest]->full = 1;
}

LAMMPS_NS::NeighList *contactList(LAMMPS_NS::LAMMPS *lmp, bool usePairList,
                                  LAMMPS_NS::NeighList *own) {
  return usePairList ? lmp->force->pair->list : own;
}

} // namespace gfPlugins
