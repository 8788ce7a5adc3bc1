#include "demEngine.h"

#include "atom.h"
#include "domain.h"
#include "fix.h"
#include "fix_couple_granular.h"
#include "fix_property_global.h"
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "neigh_list.h"
#include "pair.h"
#include "plugin_registry.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace {

// While quiet, LIGGGHTS's screen is this filter: it passes the lines of
// LIGGGHTS's Error class (which then may exit at once) and drops the rest
struct screenFilter {
  FILE *out;
  std::string line;
};

bool passes(const std::string &line) {
  return line.compare(0, 5, "ERROR") == 0 || line.compare(0, 7, "WARNING") == 0;
}

void forward(const screenFilter &f) {
  if (passes(f.line)) {
    std::fputs(f.line.c_str(), f.out);
    std::fflush(f.out);
  }
}

ssize_t filterWrite(void *cookie, const char *buf, size_t n) {
  screenFilter &f = *static_cast<screenFilter *>(cookie);
  for (size_t i = 0; i < n; ++i) {
    f.line += buf[i];
    if (buf[i] == '\n') {
      forward(f);
      f.line.clear();
    }
  }
  return static_cast<ssize_t>(n);
}

int filterClose(void *cookie) {
  screenFilter *f = static_cast<screenFilter *>(cookie);
  forward(*f);
  delete f;
  return 0;
}

} // namespace

namespace gfCoupling {

demEngine::demEngine(MPI_Comm comm, const std::vector<std::string> &args,
                     bool registerPlugins)
    : lmp_(nullptr), fix_(nullptr), ranOnce_(false), ownsMpi_(false) {
  // A serial OpenFOAM run never initialises MPI; LIGGGHTS always needs it.
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    MPI_Init(nullptr, nullptr);
    ownsMpi_ = true;
  }
  std::vector<std::string> store;
  store.push_back("liggghts");
  store.insert(store.end(), args.begin(), args.end());
  std::vector<char *> argv;
  for (auto &s : store)
    argv.push_back(&s[0]);
  argv.push_back(nullptr);
  // LIGGGHTS gets its own communicator so that none of its messages can
  // match a receive of OpenFOAM's on the same ranks.
  MPI_Comm_dup(comm, &comm_);
  lmp_ =
      new LAMMPS_NS::LAMMPS(static_cast<int>(store.size()), argv.data(), comm_);
  if (registerPlugins)
    gfPlugins::registerAll(lmp_);
  gfPlugins::registerFix<LAMMPS_NS::FixCoupleGranular>(lmp_, "couple/granular");
}

demEngine::~demEngine() {
  // LIGGGHTS closes its screen unless it is stdout
  quiet(false);
  if (filter_)
    std::fclose(filter_);
  delete lmp_;
  int fin = 0;
  MPI_Finalized(&fin);
  if (!fin)
    MPI_Comm_free(&comm_);
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (ownsMpi_ && !finalised)
    MPI_Finalize();
}

void demEngine::file(const std::string &inputFile) {
  lmp_->input->file(inputFile.c_str());
}

void demEngine::command(const std::string &line) {
  lmp_->input->one(line.c_str());
}

void demEngine::enableCoupling() {
  if (lmp_->modify->find_fix("cfdForce") < 0)
    command("fix cfdForce all property/atom cfdForce vector yes no no 0 0 0");
  // the fluid cell that held each particle at the last exchange (global
  // cell number, -1 none): migrates with its atom, starts the next search
  if (lmp_->modify->find_fix("cfdCell") < 0)
    command("fix cfdCell all property/atom cfdCell scalar yes no no -1");
  if (lmp_->modify->find_fix("cfdDrag") < 0)
    command("fix cfdDrag all property/atom cfdDrag vector yes no no "
            "0 0 0 0 0 0 0 0 0 0");
  // the total force and torque at a restart write, for the next set-up
  if (lmp_->modify->find_fix("cfdHeld") < 0)
    command("fix cfdHeld all property/atom cfdHeld vector yes no no "
            "0 0 0 0 0 0 0");
  if (lmp_->modify->find_fix("cfdCouple") < 0)
    command("fix cfdCouple all couple/granular property cfdForce drag cfdDrag "
            "held cfdHeld");
  int ifix = lmp_->modify->find_fix("cfdCouple");
  fix_ = dynamic_cast<LAMMPS_NS::FixCoupleGranular *>(lmp_->modify->fix[ifix]);
  fix_->init();
  // An input without a run (the validation cases) leaves the per-atom
  // arrays to LIGGGHTS' first set-up, which replaces them: the values the
  // coupling wrote before it (the first coupling step's fluid force) were
  // lost. A set-up of zero steps now, before any is written; it keeps the
  // held totals of a restart for the first real run.
  if (!lmp_->update->first_update)
    command("run 0");
}

void demEngine::run(long n) {
  char line[128];
  if (!ranOnce_) {
    std::snprintf(line, sizeof(line), "run %ld", n);
    ranOnce_ = true;
  } else {
    std::snprintf(line, sizeof(line), "run %ld pre no post no", n);
  }
  command(line);
}

void demEngine::writeRestart(const std::string &file) {
  fix_->hold();
  command("write_restart " + file);
  // A restart from this file sets up its first run: neighbour lists, atom
  // sort, ghosts, forces (the fix puts the held totals back). The run that
  // goes on sets up too, since LIGGGHTS carries a contact's tangential
  // history over a neighbour rebuild only if the pair overlaps then: the
  // rebuild times shape the trajectory (1e-6 m after 100 coupling steps in
  // the vertical pipe), so both must rebuild here to continue bit for bit.
  // The set-up also renews what write_restart's exchange and borders left
  // behind the neighbour lists.
  ranOnce_ = false;
}

void demEngine::deleteAtoms(const std::vector<int> &ids) {
  if (ids.empty())
    return;
  // Before the first coupled run the set-up comes anyway and the forces
  // are not yet the coupled ones: nothing to hold
  if (ranOnce_)
    fix_->hold();
  std::string line = "group gfRemoved id";
  for (const int id : ids)
    line += " " + std::to_string(id);
  command(line);
  // compress no: the other atoms keep their ids (the removal table and
  // the dumps name particles by id)
  command("delete_atoms group gfRemoved compress no");
  command("group gfRemoved delete");
  ranOnce_ = false;
}

double demEngine::timeStep() const { return lmp_->update->dt; }

double demEngine::time() const {
  return lmp_->update->atime +
         (lmp_->update->ntimestep - lmp_->update->atimestep) * lmp_->update->dt;
}

long demEngine::step() const { return lmp_->update->ntimestep; }

void demEngine::boxBounds(double lo[3], double hi[3]) const {
  for (int k = 0; k < 3; ++k) {
    lo[k] = lmp_->domain->boxlo[k];
    hi[k] = lmp_->domain->boxhi[k];
  }
}

bool demEngine::periodic(int dim) const {
  return lmp_->domain->periodicity[dim] != 0;
}

int demEngine::nLocal() const { return lmp_->atom->nlocal; }
long demEngine::nGlobal() const {
  return static_cast<long>(lmp_->atom->natoms);
}
double **demEngine::x() const { return lmp_->atom->x; }
double **demEngine::v() const { return lmp_->atom->v; }
double **demEngine::omega() const { return lmp_->atom->omega; }
double *demEngine::radius() const { return lmp_->atom->radius; }
double *demEngine::rmass() const { return lmp_->atom->rmass; }
int *demEngine::tag() const { return lmp_->atom->tag; }

double **demEngine::cfdForce() { return fix_->force(); }

double **demEngine::cfdDrag() { return fix_->drag(); }

double demEngine::maxDragRelaxation() const { return fix_->maxRelaxation(); }

void demEngine::pendingImpulse(double p[3]) const { fix_->pending(p); }

void demEngine::lastCouplingForce(double f[3]) const {
  for (int k = 0; k < 3; ++k)
    f[k] = fix_->compute_vector(k);
}

double *demEngine::cfdCell() {
  int ifix = lmp_->modify->find_fix("cfdCell");
  return ifix < 0 ? nullptr : lmp_->modify->fix[ifix]->vector_atom;
}

double demEngine::totalMass() const {
  double m = 0.0, mall = 0.0;
  for (int i = 0; i < nLocal(); ++i)
    m += rmass()[i];
  MPI_Allreduce(&m, &mall, 1, MPI_DOUBLE, MPI_SUM, lmp_->world);
  return mall;
}

double demEngine::maxOverlap(long *id, double *xyz) const {
  struct {
    double value;
    int rank;
  } loc = {0.0, 0}, glob;
  MPI_Comm_rank(lmp_->world, &loc.rank);
  long locId = 0;
  double locX[3] = {0.0, 0.0, 0.0};
  LAMMPS_NS::Pair *pair = lmp_->force->pair;
  LAMMPS_NS::NeighList *list = pair ? pair->list : nullptr;
  double **xa = x();
  double *r = radius();
  if (list && r) {
    for (int ii = 0; ii < list->inum; ++ii) {
      const int i = list->ilist[ii];
      const int *jlist = list->firstneigh[i];
      for (int jj = 0; jj < list->numneigh[i]; ++jj) {
        const int j = jlist[jj] & NEIGHMASK;
        const double dx = xa[i][0] - xa[j][0], dy = xa[i][1] - xa[j][1],
                     dz = xa[i][2] - xa[j][2];
        const double sum = r[i] + r[j];
        const double rsq = dx * dx + dy * dy + dz * dz;
        if (rsq >= sum * sum)
          continue;
        const double frac = (sum - std::sqrt(rsq)) / std::min(r[i], r[j]);
        if (frac > loc.value) {
          loc.value = frac;
          locId = tag()[i];
          for (int k = 0; k < 3; ++k)
            locX[k] = xa[i][k];
        }
      }
    }
  }
  MPI_Allreduce(&loc, &glob, 1, MPI_DOUBLE_INT, MPI_MAXLOC, lmp_->world);
  if (id && xyz) {
    // the owner of the largest overlap tells everyone which particle it is
    double buf[4] = {static_cast<double>(locId), locX[0], locX[1], locX[2]};
    MPI_Bcast(buf, 4, MPI_DOUBLE, glob.rank, lmp_->world);
    *id = static_cast<long>(buf[0]);
    for (int k = 0; k < 3; ++k)
      xyz[k] = buf[k + 1];
  }
  return glob.value;
}

double demEngine::contactTime() const {
  // No contact can happen with fewer than two particles, and none matters
  // when no fix integrates the motion (a held packed bed)
  bool moving = false;
  for (int i = 0; i < lmp_->modify->nfix; ++i)
    moving = moving || lmp_->modify->fix[i]->time_integrate;
  if (!moving || lmp_->atom->natoms < 2)
    return 0.0;
  LAMMPS_NS::Atom *a = lmp_->atom;
  const int nt = a->ntypes;
  LAMMPS_NS::Fix *f = lmp_->modify->find_fix_property(
      "kn", "property/global", "peratomtypepair", nt, nt, "granular", false);
  auto *kn = dynamic_cast<LAMMPS_NS::FixPropertyGlobal *>(f);
  double mLoc = 1e300, mMin;
  for (int i = 0; i < nLocal(); ++i)
    mLoc = std::min(mLoc, rmass()[i]);
  MPI_Allreduce(&mLoc, &mMin, 1, MPI_DOUBLE, MPI_MIN, lmp_->world);
  if (!kn || mMin >= 1e300)
    return 0.0;
  double kMax = 0.0;
  for (int i = 0; i < nt; ++i)
    for (int j = 0; j < nt; ++j)
      kMax = std::max(kMax, kn->compute_array(i, j));
  return kMax > 0 ? M_PI * std::sqrt(0.5 * mMin / kMax) : 0.0;
}

int demEngine::firstNonFinite() const {
  for (int i = 0; i < nLocal(); ++i)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(x()[i][k]) || !std::isfinite(v()[i][k]))
        return i;
  return -1;
}

void demEngine::momentum(double p[3]) const {
  double loc[3] = {0.0, 0.0, 0.0};
  for (int i = 0; i < nLocal(); ++i)
    for (int k = 0; k < 3; ++k)
      loc[k] += rmass()[i] * v()[i][k];
  MPI_Allreduce(loc, p, 3, MPI_DOUBLE, MPI_SUM, lmp_->world);
}

void demEngine::quiet(bool on) {
  if (on == (screen_ != nullptr) || (on && !lmp_->screen))
    return;
  if (on && !filter_) {
    screenFilter *f = new screenFilter{lmp_->screen, std::string()};
    cookie_io_functions_t io = {nullptr, filterWrite, nullptr, filterClose};
    filter_ = fopencookie(f, "w", io);
    if (!filter_) {
      delete f;
      return;
    }
  }
  if (on) {
    screen_ = lmp_->screen;
    lmp_->screen = filter_;
  } else {
    std::fflush(filter_);
    lmp_->screen = screen_;
    screen_ = nullptr;
  }
}

} // namespace gfCoupling
