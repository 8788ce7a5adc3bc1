#include "fix_breakage_ghadiri.h"
#include "fix_rolling_cdt.h"
#include "fix_wall_electrostatic.h"
#include "plugin_registry.h"

namespace gfPlugins {

void registerAll(LAMMPS_NS::LAMMPS *lmp) {
  registerFix<LAMMPS_NS::FixWallElectrostatic>(lmp, "wall/electrostatic");
  registerFix<LAMMPS_NS::FixRollingCdt>(lmp, "rolling/cdt");
  registerFix<LAMMPS_NS::FixBreakageGhadiri>(lmp, "breakage/ghadiri");
}

} // namespace gfPlugins
