// The walls a plugin fix sees, with per-particle contacts: planes given to
// the fix, the primitive walls of every fix wall/gran and the mesh walls
// (fix mesh/surface used by a fix wall/gran), so users need not repeat the
// wall geometry and every style sees the walls LIGGGHTS itself resolves.
//
// Data source: the geometry LIGGGHTS uses for its own wall forces, not a
// copy of it. Primitive walls: PrimitiveWall::resolveContact of the fix
// wall/gran. Mesh walls: the triangles of the FixMeshSurface, the candidate
// particles of its FixNeighlistMesh (built by LIGGGHTS in pre_force for its
// wall/gran, so the search costs nothing extra) and
// TriMesh::resolveTriSphereContactBary, with LIGGGHTS' edge/corner activity
// (a shared edge is resolved by one triangle only); the wall velocity at the
// contact is interpolated from the mesh node velocities as fix wall/gran
// does. LIGGGHTS' per-contact forces are not read: they exist only with
// wall/gran's store_force_contact option, include damping, and are written
// in wall/gran's post_force, which may run after the plugin fix; the styles
// need the geometry (overlap, normal), from which they build their laws.
#ifndef GF_WALLS_H
#define GF_WALLS_H

#include "atom.h"
#include "pointers.h"

#include <vector>

namespace LAMMPS_NS {
class FixMeshSurface;
class PrimitiveWall;
} // namespace LAMMPS_NS

namespace gfPlugins {

class ArgParser;

struct WallContact {
  double overlap; // > 0: touching
  double n[3];    // unit normal, from the wall toward the particle centre
  double v[3];    // wall velocity at the contact point (moving meshes)
  int type;       // atom type of the wall; 0 for the fix's own planes
  // The surface touched, stable for the run: one per plane and primitive
  // wall, one per coplanar patch of a mesh, so that a particle rolling over
  // the triangles of a flat face keeps one contact.
  int key;
};

class WallSet : protected LAMMPS_NS::Pointers {
public:
  explicit WallSet(LAMMPS_NS::LAMMPS *lmp) : Pointers(lmp) {}
  // The wall keywords every wall-aware style shares: 'wall plane px py pz
  // nx ny nz' (repeatable), 'primitive_walls yes|no', 'mesh_walls yes|no'.
  void addKeywords(ArgParser &args);
  // From Fix::init(): collects the walls of the fix wall/gran.
  void init();
  int count() const;
  // Mesh contacts of the owned atoms of the group, once per step before
  // contacts(i) is asked (post_force or end_of_step: the mesh neighbor
  // lists are current from pre_force). Nothing to do without meshes.
  void update(int groupbit);
  // Appends the contacts of owned atom i.
  void contacts(int i, std::vector<WallContact> &out);
  // update(), then fn(i, contact) for every wall contact of every owned
  // atom i of the group, in the order of contacts(i). Once per step for
  // every atom: no vector is filled unless the atom has mesh contacts.
  template <class Fn> void forEachContact(int groupbit, Fn fn) {
    update(groupbit);
    double **x = atom->x;
    double *radius = atom->radius;
    int *mask = atom->mask;
    const int nlocal = atom->nlocal;
    const size_t nprim = planes_.size() + primitive_.size();
    if (primBuf_.size() < nprim)
      primBuf_.resize(nprim);
    WallContact *buf = primBuf_.data();
    const bool mesh = !first_.empty();
    for (int i = 0; i < nlocal; ++i) {
      if (!(mask[i] & groupbit))
        continue;
      if (nprim > 0) {
        const int n = primitiveContacts(x[i], radius[i], buf);
        for (int k = 0; k < n; ++k)
          fn(i, buf[k]);
      }
      if (mesh && first_[i + 1] > first_[i]) {
        scratch_.assign(meshContacts_.begin() + first_[i],
                        meshContacts_.begin() + first_[i + 1]);
        keepDeepest(scratch_, 0);
        for (const WallContact &c : scratch_)
          fn(i, c);
      }
    }
  }
  // The contacts of forEachContact, wall by wall: the fix's planes, then
  // each primitive wall, then the mesh contacts. Each atom receives its
  // contacts in the order of contacts(i) (the order across atoms differs).
  // A primitive wall is asked only about the atoms of LIGGGHTS' own
  // candidate list of that wall (built by its fix wall/gran in pre_force
  // after every neighbour build: the atoms within r + skin/2 of the wall,
  // the ones its wall force is computed for), which holds every atom that
  // can touch the wall before the next build. At set-up that list may not
  // be built yet (a fix defined before the fix wall/gran), so all atoms are
  // asked then.
  template <class Fn> void forEachContactByWall(int groupbit, Fn fn) {
    update(groupbit);
    double **x = atom->x;
    double *radius = atom->radius;
    int *mask = atom->mask;
    const int nlocal = atom->nlocal;
    WallContact c;
    for (size_t p = 0; p < planes_.size(); ++p)
      for (int i = 0; i < nlocal; ++i)
        if ((mask[i] & groupbit) && planeContact(p, x[i], radius[i], c))
          fn(i, c);
    for (size_t w = 0; w < primitive_.size(); ++w) {
      const int *cand = nullptr;
      const int n = primitiveCandidates(w, cand);
      for (int k = 0; k < n; ++k) {
        const int i = cand ? cand[k] : k;
        if (i < nlocal && (mask[i] & groupbit) &&
            primitiveContact(w, x[i], radius[i], c))
          fn(i, c);
      }
    }
    if (first_.empty())
      return;
    for (int i = 0; i < nlocal; ++i) {
      if (!(mask[i] & groupbit) || first_[i + 1] == first_[i])
        continue;
      scratch_.assign(meshContacts_.begin() + first_[i],
                      meshContacts_.begin() + first_[i + 1]);
      keepDeepest(scratch_, 0);
      for (const WallContact &m : scratch_)
        fn(i, m);
    }
  }
  // Appends the contacts of any sphere (not an atom: a piece being placed);
  // mesh triangles are searched one by one.
  void contactsAt(const double *x, double r, std::vector<WallContact> &out);

private:
  struct Plane {
    double p[3], n[3];
  };
  struct Mesh {
    LAMMPS_NS::FixMeshSurface *fix;
    int keyBase;
    std::vector<int> patchOfId; // coplanar patch of each triangle id
  };
  void addPlane(const double *pn);
  // Writes the plane and primitive-wall contacts of a sphere into out (room
  // for one per plane and primitive wall); returns their number.
  int primitiveContacts(const double *x, double r, WallContact *out);
  // The contact of a sphere with plane p or primitive wall w (false: none).
  bool planeContact(size_t p, const double *x, double r, WallContact &c) const;
  bool primitiveContact(size_t w, const double *x, double r, WallContact &c);
  // The atoms to ask about primitive wall w: n of them in list (LIGGGHTS'
  // candidate list), or list = NULL and atoms 0..n-1 (set-up).
  int primitiveCandidates(size_t w, const int *&list);
  void appendPrimitive(const double *x, double r,
                       std::vector<WallContact> &out);
  double ***nodeVelocities(Mesh &m);
  bool meshContact(Mesh &m, int iTri, double *x, double r, double ***vNodes,
                   WallContact &c);
  void findPatches(Mesh &m);
  static void keepDeepest(std::vector<WallContact> &out, size_t from);

  struct Primitive {
    LAMMPS_NS::PrimitiveWall *wall;
    int type; // atom type of the wall, for per-type-pair stiffness
  };
  std::vector<Plane> planes_;
  std::vector<Primitive> primitive_;
  std::vector<Mesh> meshes_;
  bool readPrimitive_ = true;
  bool readMesh_ = true;
  // mesh contacts of the last update(), atom i in [first_[i], first_[i+1])
  std::vector<int> first_;
  std::vector<WallContact> meshContacts_;
  std::vector<std::pair<int, WallContact>> found_;
  std::vector<WallContact> scratch_;
  std::vector<WallContact> primBuf_;
};

} // namespace gfPlugins

#endif
