#include "plugin_registry.h"

#include "modify.h"

#include <map>
#include <string>

namespace {

typedef std::map<std::string, gfPlugins::FixCreatorFn>
    *LAMMPS_NS::Modify::*FixMapPtr;

struct FixMapTag {
  friend FixMapPtr fixMapMember(FixMapTag);
};

template <FixMapPtr M> struct FixMapAccess {
  friend FixMapPtr fixMapMember(FixMapTag) { return M; }
};

template struct FixMapAccess<&LAMMPS_NS::Modify::fix_map>;

std::map<std::string, gfPlugins::FixCreatorFn> &fixMap(LAMMPS_NS::LAMMPS *lmp) {
  return *(lmp->modify->*fixMapMember(FixMapTag()));
}

} // namespace

namespace gfPlugins {

void registerFixCreator(LAMMPS_NS::LAMMPS *lmp, const char *style,
                        FixCreatorFn creator) {
  fixMap(lmp)[style] = creator;
}

bool hasFixStyle(LAMMPS_NS::LAMMPS *lmp, const char *style) {
  return fixMap(lmp).count(style) > 0;
}

} // namespace gfPlugins
