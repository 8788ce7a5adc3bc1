/* ----------------------------------------------------------------------
   granularFlows plugin for LIGGGHTS 3.8 (registered at run time)

   fix breakage/ghadiri: Ghadiri impact attrition (SPEC section 6, eqs.
   13-14) at the onset of each particle-particle and particle-wall contact,
   with exact mass bookkeeping, fines removal and an event log.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS

FixStyle(breakage / ghadiri, FixBreakageGhadiri)

#else

#ifndef GF_FIX_BREAKAGE_GHADIRI_H
#define GF_FIX_BREAKAGE_GHADIRI_H

#include "fix.h"
#include "gf_laws.h"
#include "gf_placement.h"
#include "gf_walls.h"

#include <cstdio>
#include <string>
#include <unordered_map>
#include <vector>

namespace LAMMPS_NS {

class FixBreakageGhadiri : public Fix {
public:
  FixBreakageGhadiri(class LAMMPS *, int, char **);
  ~FixBreakageGhadiri();
  int setmask();
  void init();
  void init_list(int, class NeighList *);
  void setup(int);
  void end_of_step();
  void pre_exchange();
  double compute_vector(int);
  void write_restart(FILE *);
  void grow_arrays(int);
  void copy_arrays(int, int, int);
  void set_arrays(int);
  void restart(char *);

private:
  struct Event {
    int i, tag, partner;
    double vs, n[3];
    double onsetStep;
    double waitSince; // >= 0: separated, waiting for room since that step
  };
  struct Body {
    double x[3], r;
    int tag;
  };
  // Contacts of each owned atom at the last detection, as a per-atom array
  // (carried through sorting and deletion by the grow/copy callbacks):
  // partner > 0 is an atom tag, partner < 0 is wall -(1 + index).
  static const int kMaxPartners = 24;
  int *npart_;
  int **part_;
  std::vector<int> ncur_, cur_; // this step's contacts, by local index
  bool hasContact(int i, int p) const;
  void addPartner(int i, int p);

  gfPlugins::law::GhadiriParams p_;
  std::string fileName_;
  FILE *fp_;
  bool restarted_;
  bool particles_;
  gfPlugins::WallSet *walls_;
  class NeighList *list_;
  bool usePairList_;
  bool contactsKnown_;
  // Impacts detected at contact onset, keyed by the mother's tag; the
  // breakage itself is carried out when that contact ends (see .cpp).
  std::unordered_map<int, Event> impacts_;
  std::vector<Event> pending_;
  std::vector<gfPlugins::WallContact> wc_;
  // running counts, see compute_vector()
  // LIGGGHTS does not restore the simulation time from a restart file
  double restartTime_, restartStep_;
  double simTime() const;
  double nChip_, nFrag_, nInserted_, finesMass_, nDeleted_, maxProtrusion_;

  double overlapMax_; // bound on overlap / smaller diameter at insertion
  int waitMax_;       // steps an event may wait for room before it is dropped
  double nBlocked_;
  std::vector<Body> bodies_;
  double placementScore(const std::vector<gfPlugins::law::Piece> &pcs,
                        const double *c, const std::vector<int> &near);
  void detect(bool record);
  void openLog();
};

} // namespace LAMMPS_NS

#endif
#endif
