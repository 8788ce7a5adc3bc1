#include "fix_breakage_ghadiri.h"

#include "atom.h"
#include "atom_vec.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "gf_args.h"
#include "gf_fix_util.h"
#include "gf_placement.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "region.h"
#include "update.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <mpi.h>
#include <sstream>

using namespace LAMMPS_NS;
using namespace FixConst;
using gfPlugins::Range;
namespace L = gfPlugins::law;

FixBreakageGhadiri::FixBreakageGhadiri(LAMMPS *lmp, int narg, char **arg)
    : Fix(lmp, narg, arg), fileName_("breakage_events.txt"), fp_(nullptr),
      restarted_(false), particles_(true), walls_(new gfPlugins::WallSet(lmp)),
      list_(nullptr), restartTime_(0), restartStep_(0), nChip_(0), nFrag_(0),
      nInserted_(0), finesMass_(0), nDeleted_(0), maxProtrusion_(0),
      planeAxis_(-1), planeZ0_(0), start_(0), outlet_(nullptr), outletMass_(0),
      nOutlet_(0), mass0_(0), mass0Set_(false), tag0_(0), outletMass0_(0),
      tagHigh_(0), growSpeed_(0.1), growMax_(0.05), rTrue_(nullptr),
      maxGrowOverlap_(0), growSince_(0), overlapMax_(0.01), waitMax_(2000),
      nBlocked_(0) {
  gfPlugins::ArgParser args(error, style);
  args.real("v_chip", p_.vChip, Range::above(0.0)).info("m/s");
  args.real("v_frag", p_.vFrag, Range::above(0.0)).info("m/s");
  args.real("coeff", p_.coeff, Range::above(0.0)).info("SPEC eqs. 13-14");
  args.real("d_cut", p_.dCut, Range::atLeast(0.0)).info("m");
  args.real("overlap_max", overlapMax_, Range::atLeast(0.0))
      .info("overlap / smaller diameter");
  args.integer("wait_max", waitMax_, Range::atLeast(0.0)).info("steps");
  args.text("file", fileName_).info("a file name");
  args.text("log", fileName_).info("a file name (same as 'file')");
  args.wordReal("plane", planeAxis_, {"x", "y", "z"}, planeZ0_)
      .info("the slab's mid-plane: axis and position, m");
  args.real("start", start_, Range::atLeast(0.0)).info("simulation time, s");
  args.text("outlet", outletId_).info("a region ID");
  args.real("grow_speed", growSpeed_, Range::above(0.0))
      .info("m/s, growth of planar pieces to their true radius");
  args.real("grow_max", growMax_, Range::above(0.0))
      .info("overlap / smaller diameter above which growth pauses");
  walls_->addKeywords(args);
  args.yesNo("particles", particles_);
  args.parse(narg, arg);
  if (!(p_.vChip < p_.vFrag))
    args.fail("keywords 'v_chip' and 'v_frag' must satisfy v_chip < v_frag");

  if (args.given("file") && args.given("log"))
    args.fail("keywords 'file' and 'log' are the same; give one");
  npart_ = nullptr;
  part_ = nullptr;
  contactsKnown_ = false;
  grow_arrays(atom->nmax);
  atom->add_callback(0);
  for (int i = 0; i < atom->nlocal; ++i) {
    npart_[i] = 0;
    rTrue_[i] = 0.0;
  }
  create_attribute = 1;

  nevery = 1;
  force_reneighbor = 1;
  next_reneighbor = -1;
  restart_global = 1;
  rad_mass_vary_flag = 1;
  vector_flag = 1;
  size_vector = 17;
  global_freq = 1;
  extvector = 0;
}

FixBreakageGhadiri::~FixBreakageGhadiri() {
  atom->delete_callback(id, 0);
  memory->destroy(npart_);
  memory->destroy(part_);
  memory->destroy(rTrue_);
  if (fp_)
    fclose(fp_);
  delete walls_;
}

int FixBreakageGhadiri::setmask() { return END_OF_STEP | PRE_EXCHANGE; }

void FixBreakageGhadiri::openLog() {
  if (fp_ || comm->me != 0)
    return;
  fp_ = fopen(fileName_.c_str(), restarted_ ? "a" : "w");
  if (!fp_)
    error->one(FLERR, ("Fix breakage/ghadiri: cannot open keyword 'file' "
                       "value " +
                       fileName_)
                          .c_str());
  if (!restarted_)
    fprintf(fp_,
            "# step time[s] onset_step x[m] y[m] z[m] v_s[m/s] "
            "mechanism(chipping|fragmentation|dropped) d_mother[m] "
            "d_mother_after[m] d_s[m] n_pieces d_remainder[m] fines_mass[kg] "
            "partner(tag|-1-wall) overlap_rel[-] mother_tag scale[-]  "
            "(x y z: the mother's centre; sizes are true diameters, "
            "inserted at scale times them and grown; dropped: no room "
            "within overlap_max after wait_max steps)\n");
  fflush(fp_);
}

void FixBreakageGhadiri::init() {
  if (comm->nprocs > 1)
    error->all(FLERR,
               "Fix breakage/ghadiri is serial: run it on 1 processor (the "
               "contact-onset memory and the pending impacts are kept by the "
               "processor that owns the mother and are not migrated with "
               "it, and the pieces are inserted and checked for overlap "
               "against that processor's atoms only)");
  if (!outletId_.empty()) {
    const int ir = domain->find_region(outletId_.c_str());
    if (ir < 0)
      error->all(FLERR, ("Fix breakage/ghadiri: keyword 'outlet' names "
                         "region '" +
                         outletId_ + "', which does not exist")
                            .c_str());
    outlet_ = domain->regions[ir];
  }
  // A box about one particle thick is a pseudo-2D slab: the 3-D layout
  // would put pieces out of its mid-plane
  double rmax = 0.0, rall = 0.0;
  for (int i = 0; i < atom->nlocal; ++i)
    rmax = std::max(rmax, atom->radius[i]);
  MPI_Allreduce(&rmax, &rall, 1, MPI_DOUBLE, MPI_MAX, world);
  for (int k = 0; k < 3 && planeAxis_ < 0; ++k)
    if (rall > 0.0 && domain->prd[k] < 3.0 * rall && comm->me == 0)
      error->warning(FLERR, ("Fix breakage/ghadiri: the box is about one "
                             "particle thick along " +
                             std::string(1, "xyz"[k]) +
                             "; without keyword 'plane' the pieces are laid "
                             "out in 3-D, out of a slab's mid-plane")
                                .c_str());
  if (planeAxis_ >= 0 && (planeZ0_ < domain->boxlo[planeAxis_] ||
                          planeZ0_ > domain->boxhi[planeAxis_]))
    error->all(FLERR, "Fix breakage/ghadiri: keyword 'plane' puts the "
                      "mid-plane outside the simulation box");
  if (!atom->rmass_flag || !atom->radius_flag)
    error->all(FLERR, "Fix breakage/ghadiri needs atom_style sphere");
  walls_->init();
  usePairList_ = gfPlugins::requestContactList(lmp, this, particles_);
  openLog();
}

void FixBreakageGhadiri::init_list(int, NeighList *ptr) { list_ = ptr; }

// Contacts already present when a run starts are not impacts.
void FixBreakageGhadiri::setup(int) {
  if (!contactsKnown_)
    detect(false);
  contactsKnown_ = true;
  if (!mass0Set_) {
    mass0_ = particleMass() + finesMass_ + outletMass_;
    mass0Set_ = true;
    double t = 0.0;
    for (int i = 0; i < atom->nlocal; ++i)
      if (atom->mask[i] & groupbit)
        t = std::max(t, static_cast<double>(atom->tag[i]));
    MPI_Allreduce(&t, &tag0_, 1, MPI_DOUBLE, MPI_MAX, world);
  }
}

double FixBreakageGhadiri::particleMass() const {
  double m = 0.0, all = 0.0;
  for (int i = 0; i < atom->nlocal; ++i)
    if (atom->mask[i] & groupbit)
      m += atom->rmass[i];
  MPI_Allreduce(&m, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all;
}

// The group's mass in atoms with tags up to tagMax (the original particles).
double FixBreakageGhadiri::particleMass(double tagMax) const {
  double m = 0.0, all = 0.0;
  for (int i = 0; i < atom->nlocal; ++i)
    if ((atom->mask[i] & groupbit) && atom->tag[i] <= tagMax)
      m += atom->rmass[i];
  MPI_Allreduce(&m, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all;
}

void FixBreakageGhadiri::addOutletMass(double m, int count) {
  outletMass_ += m;
  nOutlet_ += count;
}

// The size a particle has for the law: its true one while it grows.
double FixBreakageGhadiri::trueDiameter(int i) const {
  return 2.0 * (rTrue_[i] > 0.0 ? rTrue_[i] : atom->radius[i]);
}

// Planar pieces grow toward their true radius; growth pauses while the
// atom overlaps anything by more than grow_max of the smaller diameter
// (ovAtom_ from this step's detect()), so a piece boxed in by its
// neighbours waits for room instead of building up contact energy. The
// mass does not change (it is exact from insertion on). The neighbour lists
// hold every pair within r_i + r_j + skin at their build: growth since the
// last build is kept below a quarter of the skin by forcing a rebuild.
void FixBreakageGhadiri::grow() {
  if (planeAxis_ < 0)
    return; // only the planar layout inserts shrunk pieces
  if (neighbor->ago == 0)
    growSince_ = 0.0;
  const double dr = growSpeed_ * update->dt;
  double *radius = atom->radius;
  double grown = 0.0;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(rTrue_[i] > 0.0))
      continue;
    maxGrowOverlap_ = std::max(maxGrowOverlap_, ovAtom_[i]);
    if (ovAtom_[i] > growMax_)
      continue;
    const double step = std::min(dr, rTrue_[i] - radius[i]);
    radius[i] += step;
    grown = std::max(grown, step);
    if (!(radius[i] < rTrue_[i])) {
      radius[i] = rTrue_[i];
      rTrue_[i] = 0.0;
    }
  }
  double all = 0.0;
  MPI_Allreduce(&grown, &all, 1, MPI_DOUBLE, MPI_MAX, world);
  growSince_ += all;
  if (growSince_ > 0.25 * neighbor->skin)
    next_reneighbor = update->ntimestep + 1;
}

void FixBreakageGhadiri::end_of_step() {
  detect(simTime() >= start_);
  grow();
  int n = static_cast<int>(pending_.size()), nall = 0;
  if (outlet_) {
    outlet_->prematch();
    for (int i = 0; i < atom->nlocal; ++i)
      if ((atom->mask[i] & groupbit) && outlet_->match(atom->x[i])) {
        ++n;
        break;
      }
  }
  MPI_Allreduce(&n, &nall, 1, MPI_INT, MPI_SUM, world);
  if (nall > 0)
    next_reneighbor = update->ntimestep + 1;
}

// Owned atoms of the group inside the outlet region: their mass goes to the
// outlet counter; appended to toDelete (returns how many).
int FixBreakageGhadiri::removeAtOutlet(std::vector<int> &toDelete) {
  if (!outlet_)
    return 0;
  outlet_->prematch();
  int n = 0;
  for (int i = 0; i < atom->nlocal; ++i)
    if ((atom->mask[i] & groupbit) && outlet_->match(atom->x[i]) &&
        std::find(toDelete.begin(), toDelete.end(), i) == toDelete.end()) {
      toDelete.push_back(i);
      outletMass_ += atom->rmass[i];
      if (atom->tag[i] <= tag0_)
        outletMass0_ += atom->rmass[i];
      nOutlet_ += 1.0;
      ++n;
    }
  return n;
}

void FixBreakageGhadiri::detect(bool record) {
  double **x = atom->x;
  double **v = atom->v;
  double *radius = atom->radius;
  int *mask = atom->mask;
  int *tag = atom->tag;
  const int nlocal = atom->nlocal;
  pending_.clear();
  ncur_.assign(nlocal, 0);
  ovAtom_.assign(nlocal, 0.0);
  cur_.resize(static_cast<size_t>(nlocal) * kMaxPartners);

  auto isNew = [&](int i, int partner) { return !hasContact(i, partner); };
  // SPEC section 6 takes v_s at impact, i.e. at contact onset. The pieces
  // are created only when that contact ends: created at onset they would
  // keep the approach velocity, hit the same partner again a step later and
  // break again in a spurious cascade. At separation they inherit the
  // rebound velocity instead.
  auto consider = [&](int i, int partner, double vs, const double *n) {
    if (ncur_[i] < kMaxPartners)
      cur_[static_cast<size_t>(i) * kMaxPartners + ncur_[i]++] = partner;
    auto it = impacts_.find(tag[i]);
    if (it != impacts_.end() && it->second.partner == partner)
      for (int k = 0; k < 3; ++k)
        it->second.n[k] = n[k];
    if (!record || !isNew(i, partner))
      return;
    if (L::breakMode(p_, vs) == L::NO_BREAK)
      return;
    if (it == impacts_.end() || vs > it->second.vs) {
      Event e;
      e.i = i;
      e.tag = tag[i];
      e.partner = partner;
      e.vs = vs;
      e.onsetStep = static_cast<double>(update->ntimestep);
      e.waitSince = -1.0;
      for (int k = 0; k < 3; ++k)
        e.n[k] = n[k];
      impacts_[tag[i]] = e;
    }
  };

  NeighList *nl = gfPlugins::contactList(lmp, usePairList_, list_);
  if (particles_ && nl) {
    for (int ii = 0; ii < nl->inum; ++ii) {
      const int i = nl->ilist[ii];
      const int *jlist = nl->firstneigh[i];
      for (int jj = 0; jj < nl->numneigh[i]; ++jj) {
        const int j = jlist[jj] & NEIGHMASK;
        double n[3], overlap;
        if (!gfPlugins::touching(x, radius, i, j, n, overlap))
          continue;
        const double ov = overlap / (2.0 * std::min(radius[i], radius[j]));
        ovAtom_[i] = std::max(ovAtom_[i], ov);
        if (j < nlocal)
          ovAtom_[j] = std::max(ovAtom_[j], ov);
        // SPEC section 6: v_s is the normal part of the relative velocity
        const double vs =
            std::fabs((v[i][0] - v[j][0]) * n[0] + (v[i][1] - v[j][1]) * n[1] +
                      (v[i][2] - v[j][2]) * n[2]);
        if (mask[i] & groupbit)
          consider(i, tag[j], vs, n);
        if (usePairList_ && j < nlocal && (mask[j] & groupbit)) {
          const double nj[3] = {-n[0], -n[1], -n[2]};
          consider(j, tag[i], vs, nj);
        }
      }
    }
  }
  if (walls_->count() > 0)
    walls_->forEachContact(groupbit, [&](int i,
                                         const gfPlugins::WallContact &c) {
      // SPEC section 6: v_s relative to the wall (a vibrated mesh moves)
      const double vs =
          std::fabs((v[i][0] - c.v[0]) * c.n[0] + (v[i][1] - c.v[1]) * c.n[1] +
                    (v[i][2] - c.v[2]) * c.n[2]);
      ovAtom_[i] = std::max(ovAtom_[i], c.overlap / (2.0 * radius[i]));
      consider(i, -1 - c.key, vs, c.n);
    });
  for (int i = 0; i < nlocal; ++i) {
    npart_[i] = ncur_[i];
    for (int q = 0; q < ncur_[i]; ++q)
      part_[i][q] = cur_[static_cast<size_t>(i) * kMaxPartners + q];
  }
  if (!record || impacts_.empty())
    return;
  for (int i = 0; i < nlocal; ++i) {
    auto it = impacts_.find(tag[i]);
    if (it == impacts_.end())
      continue;
    const bool touching =
        it->second.waitSince < 0.0 && hasContact(i, it->second.partner);
    if (touching)
      continue;
    it->second.i = i;
    pending_.push_back(it->second);
    impacts_.erase(it);
  }
}

void FixBreakageGhadiri::pre_exchange() {
  if (next_reneighbor != update->ntimestep)
    return;
  next_reneighbor = -1;

  // atom arrays are re-read after every create_atom(): it may reallocate
  const double time = simTime();
  std::vector<int> toDelete;
  // tags of new pieces are only known after tag_extend(); remember the
  // local index of each and the mother whose contacts it inherits
  std::vector<std::pair<int, int>> inherit;
  int created = 0;

  for (int f = 0; f < modify->nfix; ++f)
    modify->fix[f]->pre_set_arrays();

  // Snapshot of everything a piece could overlap; create_atom() overwrites
  // ghost slots, and pieces placed earlier in this call must count too.
  bodies_.clear();
  double rmax = 0.0;
  if (!pending_.empty())
    for (int j = 0; j < atom->nlocal + atom->nghost; ++j) {
      Body b = {{atom->x[j][0], atom->x[j][1], atom->x[j][2]},
                atom->radius[j],
                atom->tag[j]};
      bodies_.push_back(b);
      rmax = std::max(rmax, atom->radius[j]);
    }
  // Candidate axes for the 3-D layout: the direction away from the impact
  // partner first (usually free right after a rebound), then a Fibonacci
  // set of 48 directions. The planar layout turns in its plane instead.
  const int nDir = 48, nAngle = 24;
  std::vector<std::array<double, 3>> dirs;
  for (int q = 0; q < nDir; ++q) {
    const double zq = 1.0 - (2.0 * q + 1.0) / nDir;
    const double rq = std::sqrt(1.0 - zq * zq);
    const double ph = q * 2.399963229728653;
    dirs.push_back({rq * std::cos(ph), rq * std::sin(ph), zq});
  }
  std::vector<Event> retry;

  std::vector<L::Piece> pieces, trial, lay;
  std::vector<int> near;
  auto findNear = [&](const double *c, double reach, int self) {
    near.clear();
    for (size_t b = 0; b < bodies_.size(); ++b) {
      if (bodies_[b].tag == self)
        continue;
      double d2 = 0.0;
      for (int k = 0; k < 3; ++k)
        d2 += (bodies_[b].x[k] - c[k]) * (bodies_[b].x[k] - c[k]);
      if (d2 < reach * reach)
        near.push_back(static_cast<int>(b));
    }
  };
  for (const Event &e : pending_) {
    const int i = e.i;
    if (i >= atom->nlocal || atom->tag[i] != e.tag)
      continue;
    const double m0 = atom->rmass[i];
    const double d0 = trueDiameter(i);
    const double rho = m0 / L::sphereVolume(d0);
    const L::BreakResult br = L::ghadiriBreak(p_, rho, e.vs, d0);
    if (br.mode == L::NO_BREAK)
      continue;
    double c[3] = {atom->x[i][0], atom->x[i][1], atom->x[i][2]};
    double scale = 1.0; // inserted size / true size of every piece
    double score = -1.0;
    if (planeAxis_ >= 0) {
      // Planar: centres in the mid-plane, inside the mother's section
      // there, laid out without contact (shrunk by planarLayout when they
      // do not fit at true size); the in-plane direction away from the
      // partner first, then turned in 24 steps; if a layout still overlaps
      // a neighbour by more than overlap_max it is shrunk about the centre.
      const int ax = planeAxis_;
      const double R = atom->radius[i];
      const double h = c[ax] - planeZ0_;
      double rc = std::max(std::sqrt(std::max(R * R - h * h, 0.0)), 0.5 * R);
      c[ax] = planeZ0_;
      // The mother may be pressed into a wall (a soft spring at a fast
      // impact) or reach out of the box: keep the layout's disk on the
      // inner side of every wall it touches (radius at most the distance
      // from the centre to the wall) and inside the box along the
      // non-periodic axes, so no piece starts behind a wall or outside.
      wc_.clear();
      walls_->contactsAt(c, R, wc_);
      for (const gfPlugins::WallContact &w : wc_)
        rc = std::min(rc, R - w.overlap);
      for (int k = 0; k < 3; ++k)
        if (k != ax && !domain->periodicity[k])
          rc = std::min(
              rc, std::min(c[k] - domain->boxlo[k], domain->boxhi[k] - c[k]));
      rc = std::max(rc, 0.05 * R);
      double u0[3] = {e.n[0], e.n[1], e.n[2]};
      u0[ax] = 0.0;
      double len = std::sqrt(u0[0] * u0[0] + u0[1] * u0[1] + u0[2] * u0[2]);
      if (!(len > 1e-9)) {
        u0[0] = u0[1] = u0[2] = 0.0;
        u0[(ax + 1) % 3] = 1.0;
        len = 1.0;
      }
      for (int k = 0; k < 3; ++k)
        u0[k] /= len;
      double w0[3] = {0.0, 0.0, 0.0};
      w0[(ax + 1) % 3] = -u0[(ax + 2) % 3];
      w0[(ax + 2) % 3] = u0[(ax + 1) % 3];
      findNear(c, R + rmax, e.tag);
      double s = 1.0;
      for (int q = 0; q < nAngle && (q == 0 || score > 0.0); ++q) {
        const double th = 2.0 * M_PI * q / nAngle;
        double u[3];
        for (int k = 0; k < 3; ++k)
          u[k] = std::cos(th) * u0[k] + std::sin(th) * w0[k];
        const double ts = L::planarLayout(br, rc, ax, u, lay);
        trial = lay;
        for (L::Piece &pc : trial)
          pc.d *= ts;
        const double sc = placementScore(trial, c, near);
        if (q == 0 || sc < score) {
          score = sc;
          pieces = lay;
          s = ts;
        }
      }
      double t = 1.0;
      for (int q = 1; q <= 9 && score > overlapMax_; ++q) {
        const double tq = 1.0 - 0.1 * q;
        trial = pieces;
        for (L::Piece &pc : trial) {
          for (int k = 0; k < 3; ++k)
            pc.x[k] *= tq;
          pc.d *= s * tq;
        }
        const double sc = placementScore(trial, c, near);
        if (sc <= overlapMax_) {
          score = sc;
          t = tq;
        }
      }
      if (!(score > overlapMax_))
        for (L::Piece &pc : pieces)
          for (int k = 0; k < 3; ++k)
            pc.x[k] *= t;
      scale = s * t;
    } else {
      std::vector<L::Piece> local;
      const double renc = L::localLayout(br, d0, local);
      double protrusion =
          local.empty() ? 0.0 : L::orientLayout(local, renc, d0, e.n, pieces);
      if (local.empty())
        pieces.clear();
      // bodies that any layout could reach: within R + 2 protrusion + rmax
      findNear(c, 0.5 * d0 + 2.0 * protrusion + rmax, e.tag);
      score = placementScore(pieces, c, near);
      for (int q = 0; q < nDir && score > 0.0; ++q) {
        L::orientLayout(local, renc, d0, dirs[q].data(), trial);
        const double ts = placementScore(trial, c, near);
        if (ts < score) {
          score = ts;
          pieces.swap(trial);
        }
      }
    }
    if (score > overlapMax_) {
      // no room now: retry on later steps, drop after wait_max steps
      Event w = e;
      if (w.waitSince < 0.0)
        w.waitSince = static_cast<double>(update->ntimestep);
      if (update->ntimestep - w.waitSince < waitMax_) {
        retry.push_back(w);
        continue;
      }
      nBlocked_ += 1.0;
      if (fp_)
        fprintf(fp_,
                BIGINT_FORMAT " %.12g %.0f %.12g %.12g %.12g %.12g dropped "
                              "%.12g %.12g 0 0 0 0 %d %.12g %d 1\n",
                update->ntimestep, time, e.onsetStep, c[0], c[1], c[2], e.vs,
                d0, d0, e.partner, score, e.tag);
      continue;
    }
    const double overlap = std::max(score, 0.0);
    maxProtrusion_ = std::max(maxProtrusion_, overlap);
    for (const L::Piece &pc : pieces) {
      Body b = {{c[0] + pc.x[0], c[1] + pc.x[1], c[2] + pc.x[2]},
                0.5 * scale * pc.d,
                -1};
      bodies_.push_back(b);
    }
    double v[3], om[3];
    for (int k = 0; k < 3; ++k) {
      v[k] = atom->v[i][k];
      om[k] = atom->omega[i][k];
    }
    double fines = rho * br.vFines;
    double massOthers = 0.0;
    const bool grows = scale < 1.0;
    double dMotherAfter = 0.0;

    if (pieces.empty()) {
      // everything is below the cut: the mother leaves as fines
      fines = m0;
      toDelete.push_back(i);
      nDeleted_ += 1.0;
    } else {
      // pieces 1.. become new atoms; the mother keeps piece 0 and takes the
      // exact remaining mass, so that sum(masses) + fines == m0 up to one
      // rounding per piece
      for (size_t p = 1; p < pieces.size(); ++p) {
        double xp[3];
        for (int k = 0; k < 3; ++k)
          xp[k] = c[k] + pieces[p].x[k];
        if (planeAxis_ >= 0)
          xp[planeAxis_] = planeZ0_;
        const double mp = rho * L::sphereVolume(pieces[p].d);
        atom->avec->create_atom(atom->type[i], xp);
        const int m = atom->nlocal - 1;
        atom->mask[m] = atom->mask[i];
        for (int k = 0; k < 3; ++k) {
          atom->v[m][k] = v[k];
          atom->omega[m][k] = om[k];
        }
        atom->radius[m] = 0.5 * scale * pieces[p].d;
        atom->rmass[m] = mp;
        if (atom->density)
          atom->density[m] = rho;
        for (int f = 0; f < modify->nfix; ++f)
          if (modify->fix[f]->create_attribute)
            modify->fix[f]->set_arrays(m);
        rTrue_[m] = grows ? 0.5 * pieces[p].d : 0.0;
        npart_[m] = npart_[i];
        for (int q = 0; q < npart_[i]; ++q)
          part_[m][q] = part_[i][q];
        inherit.push_back(std::make_pair(m, e.tag));
        massOthers += mp;
        ++created;
      }
      const double mMother = m0 - massOthers - fines;
      const double rMother = 0.5 * L::diameterOfVolume(mMother / rho);
      atom->rmass[i] = mMother;
      atom->radius[i] = scale * rMother;
      rTrue_[i] = grows ? rMother : 0.0;
      dMotherAfter = 2.0 * rMother;
      for (int k = 0; k < 3; ++k)
        atom->x[i][k] = c[k] + pieces[0].x[k];
      if (planeAxis_ >= 0)
        atom->x[i][planeAxis_] = planeZ0_;
    }
    finesMass_ += fines;
    if (br.mode == L::CHIPPING)
      nChip_ += 1.0;
    else
      nFrag_ += 1.0;
    nInserted_ += static_cast<double>(pieces.empty() ? 0 : pieces.size() - 1);

    if (fp_) {
      fprintf(fp_,
              BIGINT_FORMAT " %.12g %.0f %.12g %.12g %.12g %.12g %s %.12g "
                            "%.12g %.12g %d %.12g %.12g %d %.12g %d %.12g\n",
              update->ntimestep, time, e.onsetStep, c[0], c[1], c[2], e.vs,
              br.mode == L::CHIPPING ? "chipping" : "fragmentation", d0,
              dMotherAfter, br.dSmall, br.nPieces, br.dRemainder, fines,
              e.partner, overlap, e.tag, scale);
    }
  }

  // the outlet: owned atoms of the group inside its region leave, counted
  removeAtOutlet(toDelete);
  if (fp_)
    fflush(fp_);

  // mother-side contacts are continuing contacts for the pieces (and for
  // the mother's partners), not new impacts
  bigint nadd = created;
  std::sort(toDelete.begin(), toDelete.end());
  toDelete.erase(std::unique(toDelete.begin(), toDelete.end()), toDelete.end());
  for (auto it = toDelete.rbegin(); it != toDelete.rend(); ++it) {
    const int i = *it;
    // a deleted piece inherits nothing; fix the inherit list if the last
    // atom moves into slot i
    inherit.erase(std::remove_if(inherit.begin(), inherit.end(),
                                 [i](const std::pair<int, int> &pr) {
                                   return pr.first == i;
                                 }),
                  inherit.end());
    const int last = atom->nlocal - 1;
    for (auto &pr : inherit)
      if (pr.first == last)
        pr.first = i;
    atom->avec->copy(last, i, 1);
    atom->nlocal--;
  }
  bigint nchange = nadd - static_cast<bigint>(toDelete.size()), nall = 0;
  MPI_Allreduce(&nchange, &nall, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  atom->natoms += nall;
  if (atom->tag_enable) {
    // new pieces (tag 0) get tags above any tag ever present: tag_extend
    // would reuse the tags of atoms removed at the outlet, and an original
    // particle (tag <= tag0_) must stay one (serial: see init)
    double high = tagHigh_;
    for (int i = 0; i < atom->nlocal; ++i)
      high = std::max(high, static_cast<double>(atom->tag[i]));
    for (int i = 0; i < atom->nlocal; ++i)
      if (atom->tag[i] == 0)
        atom->tag[i] = static_cast<int>(high += 1.0);
    tagHigh_ = high;
    atom->tag_extend();
  }
  if (atom->map_style) {
    atom->nghost = 0;
    atom->map_init();
    atom->map_set();
  }
  // pr.second is the mother's tag; her partners were copied to the piece
  // at creation, here the partners learn the piece's new tag
  for (const auto &pr : inherit) {
    const int m = pr.first;
    const int newTag = atom->tag[m];
    for (int q = 0; q < npart_[m]; ++q) {
      const int partner = part_[m][q];
      if (partner <= 0)
        continue;
      const int j = atom->map(partner);
      if (j >= 0 && j < atom->nlocal)
        addPartner(j, newTag);
    }
  }
  pending_.clear();
  for (const Event &w : retry)
    impacts_[w.tag] = w;
  if (!retry.empty())
    next_reneighbor = update->ntimestep + 1;
}

// Largest overlap of a layout with the nearby bodies and the walls, relative
// to the smaller diameter of each touching pair (<= 0: nothing touches).
double FixBreakageGhadiri::placementScore(const std::vector<L::Piece> &pcs,
                                          const double *c,
                                          const std::vector<int> &near) {
  double worst = -1.0;
  for (const L::Piece &pc : pcs) {
    const double x[3] = {c[0] + pc.x[0], c[1] + pc.x[1], c[2] + pc.x[2]};
    const double r = 0.5 * pc.d;
    for (int b : near) {
      const Body &o = bodies_[b];
      const double d = std::sqrt((x[0] - o.x[0]) * (x[0] - o.x[0]) +
                                 (x[1] - o.x[1]) * (x[1] - o.x[1]) +
                                 (x[2] - o.x[2]) * (x[2] - o.x[2]));
      worst = std::max(worst, (r + o.r - d) / (2.0 * std::min(r, o.r)));
    }
    wc_.clear();
    walls_->contactsAt(x, r, wc_);
    for (const gfPlugins::WallContact &w : wc_)
      worst = std::max(worst, w.overlap / (2.0 * r));
  }
  return worst;
}

bool FixBreakageGhadiri::hasContact(int i, int p) const {
  for (int q = 0; q < npart_[i]; ++q)
    if (part_[i][q] == p)
      return true;
  return false;
}

void FixBreakageGhadiri::addPartner(int i, int p) {
  if (!hasContact(i, p) && npart_[i] < kMaxPartners)
    part_[i][npart_[i]++] = p;
}

void FixBreakageGhadiri::grow_arrays(int nmax) {
  memory->grow(npart_, nmax, "breakage/ghadiri:npart");
  memory->grow(part_, nmax, kMaxPartners, "breakage/ghadiri:part");
  memory->grow(rTrue_, nmax, "breakage/ghadiri:rTrue");
}

double FixBreakageGhadiri::memory_usage() {
  return static_cast<double>(atom->nmax) *
         (sizeof(int) * (1 + kMaxPartners) + sizeof(double));
}

void FixBreakageGhadiri::copy_arrays(int i, int j, int) {
  npart_[j] = npart_[i];
  for (int q = 0; q < npart_[i]; ++q)
    part_[j][q] = part_[i][q];
  rTrue_[j] = rTrue_[i];
}

// atoms created by other fixes start without contacts, at their size
void FixBreakageGhadiri::set_arrays(int i) {
  npart_[i] = 0;
  rTrue_[i] = 0.0;
}

// After a restart the time is continued from the stored value, assuming the
// timestep is not changed in between (LIGGGHTS restarts the clock at 0).
double FixBreakageGhadiri::simTime() const {
  if (!restarted_)
    return update->get_cur_time();
  return restartTime_ +
         (static_cast<double>(update->ntimestep) - restartStep_) * update->dt;
}

// 1-7 chips, fragmentations, pieces inserted, fines mass, deleted as all
// fines, dropped, largest overlap at insertion; 8 particle mass of the
// group, 9 outlet mass, 10 particles removed at the outlet, 11 reference
// mass M0, 12 (particles + fines + outlet - M0) / M0, 13 largest overlap of
// a growing piece, 14 pieces still growing, 15 atoms lost by LIGGGHTS
// (atom count minus the atoms present; the fix keeps the count exact for
// what it inserts and removes, so anything else is a loss, e.g. an atom
// that left the box). LIGGGHTS 3.8's thermo counts every decrease of the
// atom count between two outputs as lost, deletions included: scenes with
// an outlet or fines-only deletions use thermo_modify lost ignore and
// check this entry instead. 16 the mass of the original particles (the
// group's atoms at the first setup) still present, 17 their mass removed
// at the outlet: M0 - 16 - 17 is the mass broken off them (attrited),
// wherever it went.
double FixBreakageGhadiri::compute_vector(int n) {
  if (n < 7) {
    const double v[7] = {nChip_,    nFrag_,    nInserted_,    finesMass_,
                         nDeleted_, nBlocked_, maxProtrusion_};
    return v[n];
  }
  switch (n) {
  case 7:
    return particleMass();
  case 8:
    return outletMass_;
  case 9:
    return nOutlet_;
  case 10:
    return mass0_;
  case 11:
    return mass0_ > 0.0
               ? (particleMass() + finesMass_ + outletMass_ - mass0_) / mass0_
               : 0.0;
  case 12: {
    double m = maxGrowOverlap_, all = 0.0;
    MPI_Allreduce(&m, &all, 1, MPI_DOUBLE, MPI_MAX, world);
    return all;
  }
  case 13: {
    double c = 0.0, all = 0.0;
    for (int i = 0; i < atom->nlocal; ++i)
      if (rTrue_[i] > 0.0)
        c += 1.0;
    MPI_Allreduce(&c, &all, 1, MPI_DOUBLE, MPI_SUM, world);
    return all;
  }
  case 14: {
    bigint n = atom->nlocal, all = 0;
    MPI_Allreduce(&n, &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
    return static_cast<double>(atom->natoms - all);
  }
  case 15:
    return particleMass(tag0_);
  case 16:
    return outletMass0_;
  }
  return 0.0;
}

// Global state: the counts and the contact-onset memory, so a restarted run
// neither loses its tallies nor mistakes old contacts for new impacts.
void FixBreakageGhadiri::write_restart(FILE *fp) {
  std::vector<double> buf;
  buf.push_back(nChip_);
  buf.push_back(nFrag_);
  buf.push_back(nInserted_);
  buf.push_back(finesMass_);
  buf.push_back(nDeleted_);
  buf.push_back(maxProtrusion_);
  buf.push_back(nBlocked_);
  buf.push_back(simTime());
  // serial only (see init), so the owned atoms are all atoms
  size_t npairs = 0;
  for (int i = 0; i < atom->nlocal; ++i)
    npairs += npart_[i];
  buf.push_back(static_cast<double>(npairs));
  for (int i = 0; i < atom->nlocal; ++i)
    for (int q = 0; q < npart_[i]; ++q) {
      buf.push_back(atom->tag[i]);
      buf.push_back(part_[i][q]);
    }
  buf.push_back(static_cast<double>(impacts_.size()));
  for (const auto &kv : impacts_) {
    const Event &e = kv.second;
    buf.push_back(e.tag);
    buf.push_back(e.partner);
    buf.push_back(e.vs);
    buf.push_back(e.onsetStep);
    buf.push_back(e.waitSince);
    for (int k = 0; k < 3; ++k)
      buf.push_back(e.n[k]);
  }
  buf.push_back(mass0_);
  buf.push_back(outletMass_);
  buf.push_back(nOutlet_);
  buf.push_back(maxGrowOverlap_);
  size_t ngrow = 0;
  for (int i = 0; i < atom->nlocal; ++i)
    if (rTrue_[i] > 0.0)
      ++ngrow;
  buf.push_back(static_cast<double>(ngrow));
  for (int i = 0; i < atom->nlocal; ++i)
    if (rTrue_[i] > 0.0) {
      buf.push_back(atom->tag[i]);
      buf.push_back(rTrue_[i]);
    }
  buf.push_back(tag0_);
  buf.push_back(outletMass0_);
  buf.push_back(tagHigh_);
  if (comm->me == 0) {
    const int size = static_cast<int>(buf.size() * sizeof(double));
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(buf.data(), sizeof(double), buf.size(), fp);
  }
}

void FixBreakageGhadiri::restart(char *raw) {
  const double *b = reinterpret_cast<const double *>(raw);
  nChip_ = b[0];
  nFrag_ = b[1];
  nInserted_ = b[2];
  finesMass_ = b[3];
  nDeleted_ = b[4];
  maxProtrusion_ = b[5];
  nBlocked_ = b[6];
  restartTime_ = b[7];
  restartStep_ = static_cast<double>(update->ntimestep);
  const long n = static_cast<long>(b[8]);
  size_t k = 9;
  // atoms exist already (read_restart precedes the fix definition)
  for (int i = 0; i < atom->nlocal; ++i)
    npart_[i] = 0;
  for (long e = 0; e < n; ++e) {
    const int t = static_cast<int>(b[k++]);
    const int p = static_cast<int>(b[k++]);
    const int i = atom->map(t);
    if (i >= 0 && i < atom->nlocal)
      addPartner(i, p);
  }
  contactsKnown_ = true;
  const long ni = static_cast<long>(b[k++]);
  impacts_.clear();
  for (long e = 0; e < ni; ++e) {
    Event ev;
    ev.i = -1;
    ev.tag = static_cast<int>(b[k++]);
    ev.partner = static_cast<int>(b[k++]);
    ev.vs = b[k++];
    ev.onsetStep = b[k++];
    ev.waitSince = b[k++];
    for (int q = 0; q < 3; ++q)
      ev.n[q] = b[k++];
    impacts_[ev.tag] = ev;
  }
  mass0_ = b[k++];
  mass0Set_ = true;
  outletMass_ = b[k++];
  nOutlet_ = b[k++];
  maxGrowOverlap_ = b[k++];
  const long ng = static_cast<long>(b[k++]);
  for (int i = 0; i < atom->nlocal; ++i)
    rTrue_[i] = 0.0;
  for (long e = 0; e < ng; ++e) {
    const int t = static_cast<int>(b[k++]);
    const double r = b[k++];
    const int i = atom->map(t);
    if (i >= 0 && i < atom->nlocal)
      rTrue_[i] = r;
  }
  tag0_ = b[k++];
  outletMass0_ = b[k++];
  tagHigh_ = b[k++];
  restarted_ = true;
  // Events logged after the restart step by the run that wrote the restart
  // would be replayed; keep the log consistent by dropping them.
  if (comm->me == 0) {
    std::ifstream in(fileName_.c_str());
    std::ostringstream keep;
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty())
        continue;
      if (line[0] == '#') {
        keep << line << '\n';
        continue;
      }
      std::istringstream ls(line);
      long long step = 0;
      ls >> step;
      if (step <= update->ntimestep)
        keep << line << '\n';
    }
    in.close();
    FILE *out = fopen(fileName_.c_str(), "w");
    if (out) {
      fputs(keep.str().c_str(), out);
      fclose(out);
    }
  }
}
