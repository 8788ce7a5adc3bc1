// granularDEM: the stock liggghts executable plus the plugin fix styles.
// LAMMPS parses its own flags (-in, -var, -log, -echo, -screen, ...), so the
// driver accepts exactly what `liggghts` does.
#include "input.h"
#include "lammps.h"
#include "plugin_registry.h"

#include <mpi.h>

int main(int argc, char **argv) {
  MPI_Init(&argc, &argv);
  LAMMPS_NS::LAMMPS *lmp = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
  gfPlugins::registerAll(lmp);
  lmp->input->file();
  delete lmp;
  MPI_Finalize();
  return 0;
}
