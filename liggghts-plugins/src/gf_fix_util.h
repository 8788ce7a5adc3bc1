// Particle-particle contact list shared by the contact-based plugin styles.
#ifndef GF_FIX_UTIL_H
#define GF_FIX_UTIL_H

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

} // namespace gfPlugins

#endif
