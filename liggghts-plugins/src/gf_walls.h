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
  // atom i of the group.
  template <class Fn> void forEachContact(int groupbit, Fn fn) {
    update(groupbit);
    for (int i = 0; i < atom->nlocal; ++i) {
      if (!(atom->mask[i] & groupbit))
        continue;
      scratch_.clear();
      contacts(i, scratch_);
      for (const WallContact &c : scratch_)
        fn(i, c);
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
  void primitiveContacts(const double *x, double r,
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
};

} // namespace gfPlugins

#endif
