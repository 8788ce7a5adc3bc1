/* ----------------------------------------------------------------------
   granularFlows plugin for LIGGGHTS 3.8 (registered at run time)

   fix breakage/ghadiri: Ghadiri impact attrition (SPEC section 6, eqs.
   13-14) at the onset of each particle-particle and particle-wall contact,
   with exact mass bookkeeping (particles, fines, an outlet), fines removal,
   an event log, a planar layout for pseudo-2D slabs and a start time.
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
  double memory_usage();

  // Mass that left the simulation elsewhere (an outlet of another fix or
  // of the coupling): added to the outlet counter of the mass balance.
  void addOutletMass(double m, int count = 1);
  // Global mass of the owned atoms of the group (all processors).
  double particleMass() const;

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

  // keyword 'plane': pieces centred in the plane x[planeAxis_] = planeZ0_
  int planeAxis_; // -1: 3-D layout
  double planeZ0_;
  double start_; // keyword 'start': no impacts are recorded before it (s)
  // keyword 'outlet': atoms of the group inside this region are removed
  // and their mass counted
  std::string outletId_;
  class Region *outlet_;
  double outletMass_, nOutlet_;
  double mass0_; // the mass balance's reference: mass at the first setup
  bool mass0Set_;
  // the original particles: the group's atoms present at the first setup
  // (tags up to tag0_; pieces get larger tags), their outlet mass and the
  // mass of those still present, so that the mass broken off them (the
  // attrited mass) is known wherever it went
  double tag0_, outletMass0_;
  // the largest tag ever given (tags of removed atoms are never reused)
  double tagHigh_;
  double particleMass(double tagMax) const;
  // Planar pieces are inserted shrunk (no overlap) and grow to their true
  // radius rTrue_ (0: not growing) at growSpeed_, paused while their
  // largest overlap / smaller diameter exceeds growMax_
  double growSpeed_, growMax_;
  double *rTrue_;
  std::vector<double> ovAtom_; // largest overlap ratio of each owned atom
  double maxGrowOverlap_, growSince_;
  double trueDiameter(int i) const;
  void grow();
  int removeAtOutlet(std::vector<int> &toDelete);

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
