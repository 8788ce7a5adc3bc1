// registerAll() must make every plugin style known to a stock LAMMPS object.
#include "lammps.h"
#include "plugin_registry.h"

#include <gtest/gtest.h>
#include <mpi.h>

TEST(Registry, AllStylesRegistered) {
  const char *argv[] = {"test", "-screen", "none", "-log", "none"};
  LAMMPS_NS::LAMMPS *lmp =
      new LAMMPS_NS::LAMMPS(5, const_cast<char **>(argv), MPI_COMM_WORLD);
  EXPECT_FALSE(gfPlugins::hasFixStyle(lmp, "wall/electrostatic"));
  gfPlugins::registerAll(lmp);
  EXPECT_TRUE(gfPlugins::hasFixStyle(lmp, "wall/electrostatic"));
  EXPECT_TRUE(gfPlugins::hasFixStyle(lmp, "rolling/cdt"));
  EXPECT_TRUE(gfPlugins::hasFixStyle(lmp, "breakage/ghadiri"));
  EXPECT_TRUE(gfPlugins::hasFixStyle(lmp, "gravity"));
  delete lmp;
}

int main(int argc, char **argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  const int rc = RUN_ALL_TESTS();
  MPI_Finalize();
  return rc;
}
