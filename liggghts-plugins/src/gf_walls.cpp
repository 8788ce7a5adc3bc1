#include "gf_walls.h"

#include "atom.h"
#include "fix_mesh_surface.h"
#include "gf_args.h"
#include "modify.h"
#include "primitive_wall.h"
#include "tri_mesh.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

// fix_wall_gran.h cannot be included against the installed headers (it pulls
// in generated style headers that Debian does not ship), so only the exported,
// non-virtual accessor is declared. Fix is the first base of FixWallGran, so
// the Fix pointer is the FixWallGran pointer. primitiveWall() is NULL for
// mesh walls.
namespace LAMMPS_NS {
class FixWallGran {
public:
  class PrimitiveWall *primitiveWall();
};
} // namespace LAMMPS_NS

namespace gfPlugins {

using LAMMPS_NS::FixMeshSurface;
using LAMMPS_NS::TriMesh;

namespace {
LAMMPS_NS::PrimitiveWall *primitiveOf(LAMMPS_NS::Fix *f) {
  return reinterpret_cast<LAMMPS_NS::FixWallGran *>(f)->primitiveWall();
}

int findRoot(std::vector<int> &up, int i) {
  while (up[i] != i)
    i = up[i] = up[up[i]];
  return i;
}
} // namespace

void WallSet::addKeywords(ArgParser &args) {
  args.reals("wall", nullptr, 6, false)
      .after("plane")
      .each([this, &args](const double *pn) {
        if (pn[3] == 0.0 && pn[4] == 0.0 && pn[5] == 0.0)
          args.fail("keyword 'wall' needs a non-zero normal (wall plane px "
                    "py pz nx ny nz)");
        addPlane(pn);
      })
      .info("px py pz nx ny nz, normal into the domain");
  args.yesNo("primitive_walls", readPrimitive_);
  args.yesNo("mesh_walls", readMesh_);
}

void WallSet::addPlane(const double *pn) {
  const double len = std::sqrt(pn[3] * pn[3] + pn[4] * pn[4] + pn[5] * pn[5]);
  Plane pl;
  for (int k = 0; k < 3; ++k) {
    pl.p[k] = pn[k];
    pl.n[k] = pn[3 + k] / len;
  }
  planes_.push_back(pl);
}

void WallSet::init() {
  primitive_.clear();
  meshes_.clear();
  for (int i = 0; i < modify->nfix; ++i) {
    LAMMPS_NS::Fix *f = modify->fix[i];
    if (readPrimitive_ && std::strncmp(f->style, "wall/gran", 9) == 0 &&
        primitiveOf(f))
      primitive_.push_back(Primitive{primitiveOf(f), f->min_type()});
    // a mesh is a wall when a fix wall/gran has given it its neighbor list
    FixMeshSurface *fm = dynamic_cast<FixMeshSurface *>(f);
    if (readMesh_ && fm && fm->hasNeighList())
      meshes_.push_back(Mesh{fm, -1, {}});
  }
}

int WallSet::count() const {
  return static_cast<int>(planes_.size() + primitive_.size() + meshes_.size());
}

bool WallSet::planeContact(size_t p, const double *x, double r,
                           WallContact &c) const {
  // Planes are one-sided: the particle lives on the side the normal
  // points to, which is how a user thinks of "the floor".
  const Plane &pl = planes_[p];
  const double h = (x[0] - pl.p[0]) * pl.n[0] + (x[1] - pl.p[1]) * pl.n[1] +
                   (x[2] - pl.p[2]) * pl.n[2];
  if (!(r - h > 0.0))
    return false;
  c = {r - h, {pl.n[0], pl.n[1], pl.n[2]}, {0, 0, 0}, 0, static_cast<int>(p)};
  return true;
}

bool WallSet::primitiveContact(size_t w, const double *x, double r,
                               WallContact &c) {
  const Primitive &pw = primitive_[w];
  double delta[3];
  double xx[3] = {x[0], x[1], x[2]};
  // LIGGGHTS returns the gap (negative on overlap) and the vector from the
  // particle centre to the wall; most spheres are clear of a wall, so the
  // gap is tested before the length is taken.
  const double gap = pw.wall->resolveContact(xx, r, delta);
  if (!(gap < 0.0))
    return false;
  const double len = std::sqrt(delta[0] * delta[0] + delta[1] * delta[1] +
                               delta[2] * delta[2]);
  if (!(len > 0.0))
    return false;
  c = {-gap,
       {-delta[0] / len, -delta[1] / len, -delta[2] / len},
       {0, 0, 0},
       pw.type,
       static_cast<int>(planes_.size() + w)};
  return true;
}

int WallSet::primitiveCandidates(size_t w, const int *&list) {
  if (lmp->update->setupflag) {
    list = nullptr;
    return atom->nlocal;
  }
  int *l = nullptr;
  const int n = primitive_[w].wall->getNeighbors(l);
  list = l;
  return n;
}

int WallSet::primitiveContacts(const double *x, double r, WallContact *out) {
  int n = 0;
  for (size_t p = 0; p < planes_.size(); ++p)
    if (planeContact(p, x, r, out[n]))
      ++n;
  for (size_t w = 0; w < primitive_.size(); ++w)
    if (primitiveContact(w, x, r, out[n]))
      ++n;
  return n;
}

// Coplanar patches of a mesh (connected through shared edges, coplanar by
// LIGGGHTS' own curvature criterion), numbered after the keys of the planes
// and primitive walls. Done at first use: the mesh topology is built in the
// first setup_pre_force, after Fix::init().
void WallSet::findPatches(Mesh &m) {
  TriMesh *mesh = m.fix->triMesh();
  const int nall = mesh->sizeLocal() + mesh->sizeGhost();
  std::vector<int> up(nall);
  std::iota(up.begin(), up.end(), 0);
  int maxId = -1;
  for (int i = 0; i < nall; ++i) {
    maxId = std::max(maxId, mesh->id(i));
    for (int k = 0; k < mesh->nNeighs(i); ++k) {
      const int tag = mesh->neighFaces(i, k);
      const int j = tag >= 0 ? mesh->map(tag, 0) : -1;
      if (j >= 0 && mesh->areCoplanar(mesh->id(i), tag))
        up[findRoot(up, i)] = findRoot(up, j);
    }
  }
  int base = static_cast<int>(planes_.size() + primitive_.size());
  for (const Mesh &o : meshes_)
    if (&o != &m)
      base = std::max(base, o.keyBase + static_cast<int>(o.patchOfId.size()));
  m.keyBase = base;
  m.patchOfId.assign(maxId + 1, -1);
  std::vector<int> patchOfRoot(nall, -1);
  int npatch = 0;
  for (int i = 0; i < nall; ++i) {
    int &p = patchOfRoot[findRoot(up, i)];
    if (p < 0)
      p = npatch++;
    m.patchOfId[mesh->id(i)] = p;
  }
}

// Node velocities of a moving mesh (NULL when it does not move), which
// fix move/mesh keeps in the element property "v".
double ***WallSet::nodeVelocities(Mesh &m) {
  LAMMPS_NS::MultiVectorContainer<double, 3, 3> *v =
      m.fix->triMesh()
          ->prop()
          .getElementProperty<LAMMPS_NS::MultiVectorContainer<double, 3, 3>>(
              "v");
  return v ? v->begin() : nullptr;
}

bool WallSet::meshContact(Mesh &m, int iTri, double *x, double r,
                          double ***vNodes, WallContact &c) {
  TriMesh *mesh = m.fix->triMesh();
  double delta[3], bary[3];
  int barySign;
  // skip_inactive: an edge or corner shared by several triangles is
  // resolved by the one triangle LIGGGHTS marks active for it
  const double gap = mesh->resolveTriSphereContactBary(-1, iTri, r, x, delta,
                                                       bary, barySign, true);
  const double len = std::sqrt(delta[0] * delta[0] + delta[1] * delta[1] +
                               delta[2] * delta[2]);
  if (!(gap < 0.0) || len <= 0.0)
    return false;
  c.overlap = -gap;
  for (int k = 0; k < 3; ++k) {
    c.n[k] = -delta[k] / len;
    c.v[k] = 0.0;
  }
  if (vNodes)
    for (int k = 0; k < 3; ++k)
      c.v[k] = bary[0] * vNodes[iTri][0][k] + bary[1] * vNodes[iTri][1][k] +
               bary[2] * vNodes[iTri][2][k];
  c.type = m.fix->atomTypeWall();
  const int id = mesh->id(iTri);
  c.key = m.keyBase + (id < static_cast<int>(m.patchOfId.size())
                           ? std::max(m.patchOfId[id], 0)
                           : 0);
  return true;
}

// Several triangles of one flat patch can report the same contact (a sphere
// over a shared edge, within LIGGGHTS' barycentric tolerance); a sphere
// touches a plane once, so only the deepest contact of each key is kept, as
// fix wall/gran keeps one contact per coplanar neighbourhood.
void WallSet::keepDeepest(std::vector<WallContact> &out, size_t from) {
  size_t n = from;
  for (size_t a = from; a < out.size(); ++a) {
    size_t b = from;
    while (b < n && out[b].key != out[a].key)
      ++b;
    if (b == n)
      out[n++] = out[a];
    else if (out[a].overlap > out[b].overlap)
      out[b] = out[a];
  }
  out.resize(n);
}

void WallSet::update(int groupbit) {
  first_.clear();
  meshContacts_.clear();
  if (meshes_.empty())
    return;
  const int nlocal = atom->nlocal;
  first_.assign(nlocal + 1, 0);
  double **x = atom->x;
  double *radius = atom->radius;
  int *mask = atom->mask;
  found_.clear();
  for (Mesh &m : meshes_) {
    if (m.keyBase < 0)
      findPatches(m);
    TriMesh *mesh = m.fix->triMesh();
    LAMMPS_NS::FixNeighlistMesh *nl = m.fix->meshNeighlist();
    const int nall = mesh->sizeLocal() + mesh->sizeGhost();
    double ***vNodes = nodeVelocities(m);
    WallContact c;
    for (int iTri = 0; iTri < nall; ++iTri)
      for (int i : nl->get_contact_list(iTri))
        if (i < nlocal && (mask[i] & groupbit) &&
            meshContact(m, iTri, x[i], radius[i], vNodes, c))
          found_.push_back(std::make_pair(i, c));
  }
  // counting sort by atom, so contacts(i) is a slice
  for (const auto &f : found_)
    ++first_[f.first + 1];
  std::partial_sum(first_.begin(), first_.end(), first_.begin());
  meshContacts_.resize(found_.size());
  std::vector<int> fill(first_.begin(), first_.end() - 1);
  for (const auto &f : found_)
    meshContacts_[fill[f.first]++] = f.second;
}

// Appends the plane and primitive-wall contacts of a sphere to out.
void WallSet::appendPrimitive(const double *x, double r,
                              std::vector<WallContact> &out) {
  const size_t from = out.size();
  out.resize(from + planes_.size() + primitive_.size());
  out.resize(from + primitiveContacts(x, r, out.data() + from));
}

void WallSet::contacts(int i, std::vector<WallContact> &out) {
  appendPrimitive(atom->x[i], atom->radius[i], out);
  if (i + 1 >= static_cast<int>(first_.size()))
    return;
  const size_t from = out.size();
  out.insert(out.end(), meshContacts_.begin() + first_[i],
             meshContacts_.begin() + first_[i + 1]);
  keepDeepest(out, from);
}

void WallSet::contactsAt(const double *x, double r,
                         std::vector<WallContact> &out) {
  appendPrimitive(x, r, out);
  const size_t from = out.size();
  double xx[3] = {x[0], x[1], x[2]};
  WallContact c;
  for (Mesh &m : meshes_) {
    if (m.keyBase < 0)
      findPatches(m);
    TriMesh *mesh = m.fix->triMesh();
    const int nall = mesh->sizeLocal() + mesh->sizeGhost();
    double ***vNodes = nodeVelocities(m);
    for (int iTri = 0; iTri < nall; ++iTri)
      if (mesh->resolveTriSphereNeighbuild(iTri, r, xx, 0.0) &&
          meshContact(m, iTri, xx, r, vNodes, c))
        out.push_back(c);
  }
  keepDeepest(out, from);
}

} // namespace gfPlugins
