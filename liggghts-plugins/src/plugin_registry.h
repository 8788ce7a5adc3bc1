// Run-time registration of fix styles into Debian's stock libliggghts.
// LIGGGHTS keeps its style table (Modify::fix_map) private and is not rebuilt
// here, so the table is reached through the explicit-instantiation access
// rule ([temp.explicit]/12), which is legal C++ and needs no layout guess.
#ifndef GF_PLUGIN_REGISTRY_H
#define GF_PLUGIN_REGISTRY_H

#include "lammps.h"

namespace LAMMPS_NS {
class Fix;
}

namespace gfPlugins {

typedef LAMMPS_NS::Fix *(*FixCreatorFn)(LAMMPS_NS::LAMMPS *, int, char **);

// Adds (or replaces) a fix style name in this LAMMPS instance's style table.
void registerFixCreator(LAMMPS_NS::LAMMPS *lmp, const char *style,
                        FixCreatorFn creator);

template <class T>
LAMMPS_NS::Fix *fixCreator(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg) {
  return new T(lmp, narg, arg);
}

template <class T> void registerFix(LAMMPS_NS::LAMMPS *lmp, const char *style) {
  registerFixCreator(lmp, style, &fixCreator<T>);
}

// True when the style name is known to this instance (stock or plugin).
bool hasFixStyle(LAMMPS_NS::LAMMPS *lmp, const char *style);

// Registers every fix style of the plugin library.
void registerAll(LAMMPS_NS::LAMMPS *lmp);

} // namespace gfPlugins

#endif
