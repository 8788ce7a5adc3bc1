// coupleCfdTraffic: measures the MPI traffic of LIGGGHTS' own CFD coupling
// (fix couple/cfd ... mpi, the CfdDatacouplingMPI of the stock libliggghts)
// as CFDEMcoupling's twoWayMPI data exchange drives it, for doc/scaling.md
// (issue 18 item 3). Per coupling step it runs K DEM steps and then does what
// cfdemCloud's getDEMdata/giveDEMdata do through library_cfd_coupling.h:
// liggghts_get_maxtag, pull radius, x, v (data_liggghts_to_of, arrays of the
// global particle count from allocate_external_double(..., "nparticles"))
// and push dragforce (plus Ksl, uf with -implicit) back (data_of_to_liggghts).
//
// The bytes are counted by interposing MPI_Allreduce (defined below, calling
// PMPI_Allreduce): while `inExchange` is set, every call adds one call and
// count x type size bytes, the buffer each rank contributes (and receives)
// to the reduction. Open MPI's algorithm then sends a multiple of it (a ring
// about 2 (P - 1) / P times it, recursive doubling log2 P times); on one rank
// it is a local copy. CfdDatacouplingMPI's pull_mpi/push_mpi and
// Atom::tag_max use MPI_Allreduce only (cfd_datacoupling_mpi.h).
//
// usage: coupleCfdTraffic [-steps S] [-every K] [-implicit] -in FILE
//        [LAMMPS flags: -var, -log, -screen, ...]
// The input file must define the couple/cfd fixes; the driver sets the
// LIGGGHTS variables couple_every (K) and forceStyle (couple/cfd/force or
// couple/cfd/force/implicit) before it runs it.
#include "atom.h"
#include "fix.h"
#include "input.h"
#include "lammps.h"
#include "library_cfd_coupling.h"
#include "modify.h"

#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace {

bool inExchange = false;
long long nCalls = 0;
long long nBytes = 0;
// the calls of the first coupling step: elements and element size
bool logCalls = false;
std::vector<std::pair<int, int>> callLog;

// Largest, sum and smallest of one value over the ranks (outside the count).
struct Spread {
  double max, mean, min;
};

Spread spread(double v, MPI_Comm comm) {
  int np = 1;
  MPI_Comm_size(comm, &np);
  double mx = 0.0, sum = 0.0, mn = 0.0;
  PMPI_Allreduce(&v, &mx, 1, MPI_DOUBLE, MPI_MAX, comm);
  PMPI_Allreduce(&v, &sum, 1, MPI_DOUBLE, MPI_SUM, comm);
  PMPI_Allreduce(&v, &mn, 1, MPI_DOUBLE, MPI_MIN, comm);
  Spread s = {mx, sum / np, mn};
  return s;
}

void release(double **a) {
  // allocate_external_double allocates through LIGGGHTS' Memory::grow (one
  // contiguous block and the row pointers), as CFDEM's twoWayMPI::destroy
  if (!a)
    return;
  free(a[0]);
  free(a);
}

} // namespace

// The interposed collective: libliggghts.so's calls bind to this definition
// (the executable exports it, being referenced by the library).
extern "C" int MPI_Allreduce(const void *sendbuf, void *recvbuf, int count,
                             MPI_Datatype datatype, MPI_Op op, MPI_Comm comm) {
  if (inExchange) {
    int size = 0;
    MPI_Type_size(datatype, &size);
    ++nCalls;
    nBytes += (long long)count * size;
    if (logCalls)
      callLog.push_back(std::make_pair(count, size));
  }
  return PMPI_Allreduce(sendbuf, recvbuf, count, datatype, op, comm);
}

int main(int argc, char **argv) {
  MPI_Init(&argc, &argv);
  int me = 0, nprocs = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  MPI_Comm_size(MPI_COMM_WORLD, &nprocs);

  int nSteps = 20, every = 10;
  bool implicit = false;
  std::vector<char *> largs;
  largs.push_back(argv[0]);
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "-steps") && i + 1 < argc)
      nSteps = atoi(argv[++i]);
    else if (!strcmp(argv[i], "-every") && i + 1 < argc)
      every = atoi(argv[++i]);
    else if (!strcmp(argv[i], "-implicit"))
      implicit = true;
    else
      largs.push_back(argv[i]);
  }
  if (nSteps < 1 || every < 1) {
    if (me == 0)
      fprintf(stderr, "coupleCfdTraffic: -steps and -every must be >= 1\n");
    MPI_Finalize();
    return 1;
  }

  LAMMPS_NS::LAMMPS *lmp =
      new LAMMPS_NS::LAMMPS((int)largs.size(), largs.data(), MPI_COMM_WORLD);
  char cmd[256];
  snprintf(cmd, sizeof(cmd), "variable couple_every equal %d", every);
  lmp->input->one(cmd);
  snprintf(cmd, sizeof(cmd), "variable forceStyle string %s",
           implicit ? "couple/cfd/force/implicit" : "couple/cfd/force");
  lmp->input->one(cmd);
  lmp->input->file();
  if (!locate_coupling_fix(lmp)) {
    if (me == 0)
      fprintf(stderr, "coupleCfdTraffic: the input defines no couple/cfd\n");
    delete lmp;
    MPI_Finalize();
    return 1;
  }

  // CFDEM's arrays: one row per global particle on every rank
  double **radius = NULL, **x = NULL, **v = NULL, **drag = NULL;
  double **ksl = NULL, **uf = NULL;
  allocate_external_double(radius, 1, "nparticles", 0.0, lmp);
  allocate_external_double(x, 3, "nparticles", 0.0, lmp);
  allocate_external_double(v, 3, "nparticles", 0.0, lmp);
  allocate_external_double(drag, 3, "nparticles", 0.0, lmp);
  if (implicit) {
    allocate_external_double(ksl, 1, "nparticles", 0.0, lmp);
    allocate_external_double(uf, 3, "nparticles", 0.0, lmp);
  }

  const double muF = 1.205 * 1.4938e-5; // the round pipe's gas, at rest
  double tExchange = 0.0, nLocalSum = 0.0, dragPushed[3] = {0, 0, 0};
  int nGlobal = 0;
  for (int s = 0; s < nSteps; ++s) {
    snprintf(cmd, sizeof(cmd), "run %d pre no post no", every);
    lmp->input->one(cmd);
    nLocalSum += lmp->atom->nlocal;

    MPI_Barrier(MPI_COMM_WORLD);
    double t0 = MPI_Wtime();
    inExchange = true;
    logCalls = s == 0;
    // twoWayMPI::couple: the particle count; cfdemCloud::getDEMdata
    nGlobal = liggghts_get_maxtag(lmp);
    data_liggghts_to_of("radius", "scalar-atom", lmp, (void *&)radius,
                        "double");
    data_liggghts_to_of("x", "vector-atom", lmp, (void *&)x, "double");
    data_liggghts_to_of("v", "vector-atom", lmp, (void *&)v, "double");
    inExchange = false;

    // the fluid side's part: each rank fills the rows of the particles in
    // its cells (here its own DEM particles, a Stokes drag in gas at rest)
    // and zeros elsewhere; the push sums the rows over the ranks
    memset(drag[0], 0, sizeof(double) * 3 * nGlobal);
    if (implicit) {
      memset(ksl[0], 0, sizeof(double) * nGlobal);
      memset(uf[0], 0, sizeof(double) * 3 * nGlobal);
    }
    for (int i = 0; i < lmp->atom->nlocal; ++i) {
      int row = lmp->atom->tag[i] - 1;
      double beta = 3.0 * M_PI * muF * 2.0 * radius[row][0];
      for (int j = 0; j < 3; ++j) {
        drag[row][j] = implicit ? 0.0 : -beta * v[row][j];
        dragPushed[j] += drag[row][j];
      }
      if (implicit)
        ksl[row][0] = beta;
    }

    double t1 = MPI_Wtime();
    inExchange = true;
    // cfdemCloud::giveDEMdata
    data_of_to_liggghts("dragforce", "vector-atom", lmp, (void *)drag,
                        "double");
    if (implicit) {
      data_of_to_liggghts("Ksl", "scalar-atom", lmp, (void *)ksl, "double");
      data_of_to_liggghts("uf", "vector-atom", lmp, (void *)uf, "double");
    }
    inExchange = false;
    logCalls = false;
    MPI_Barrier(MPI_COMM_WORLD);
    tExchange += (t1 - t0) + (MPI_Wtime() - t1);
  }
  // one more DEM step so that couple/cfd/force applies the last push
  lmp->input->one("run 1 pre no post no");

  Spread calls = spread((double)nCalls / nSteps, MPI_COMM_WORLD);
  Spread bytes = spread((double)nBytes / nSteps, MPI_COMM_WORLD);
  Spread wall = spread(tExchange / nSteps, MPI_COMM_WORLD);
  Spread local = spread(nLocalSum / nSteps, MPI_COMM_WORLD);

  // check: the force LIGGGHTS holds (couple/cfd/force's vector 1-3, the sum
  // of dragforce over the particles at its last post_force) against the sum
  // this driver pushed last
  double pushed[3] = {0, 0, 0}, held[3] = {0, 0, 0};
  for (int j = 0; j < 3; ++j)
    dragPushed[j] = 0.0;
  for (int i = 0; i < lmp->atom->nlocal; ++i)
    for (int j = 0; j < 3; ++j)
      dragPushed[j] += drag[lmp->atom->tag[i] - 1][j];
  PMPI_Allreduce(dragPushed, pushed, 3, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  LAMMPS_NS::Fix *force = NULL;
  for (int i = 0; i < lmp->modify->nfix; ++i)
    if (!strncmp(lmp->modify->fix[i]->style, "couple/cfd/", 11))
      force = lmp->modify->fix[i];
  if (force)
    for (int j = 0; j < 3; ++j)
      held[j] = force->compute_vector(j);

  if (me == 0) {
    const double nd = implicit ? 14.0 : 10.0;
    printf("couple/cfd exchange (%s) per coupling step and rank over %d "
           "steps of %d DEM steps on %d ranks (largest, mean, smallest):\n",
           implicit ? "radius x v pulled; dragforce Ksl uf pushed"
                    : "radius x v pulled; dragforce pushed",
           nSteps, every, nprocs);
    printf("    allreduce calls: %.0f %.1f %.0f\n", calls.max, calls.mean,
           calls.min);
    printf("    bytes contributed per rank: %.0f %.1f %.0f "
           "(%.0f x 8 N = %.0f and the small ones)\n",
           bytes.max, bytes.mean, bytes.min, nd, nd * 8.0 * nGlobal);
    printf("    the calls of one step (elements x bytes):");
    for (size_t i = 0; i < callLog.size(); ++i)
      printf(" %dx%d", callLog[i].first, callLog[i].second);
    printf("\n");
    printf("    exchange wall time [s]: %.3g %.3g %.3g\n", wall.max, wall.mean,
           wall.min);
    printf("    DEM particles: %.0f %.1f %.0f\n", local.max, local.mean,
           local.min);
    printf("    global N: %d\n", nGlobal);
    printf("    check: explicit drag sum pushed %.6g %.6g %.6g, held by %s "
           "%.6g %.6g %.6g\n",
           pushed[0], pushed[1], pushed[2], force ? force->style : "(none)",
           held[0], held[1], held[2]);
    printf("CCFD P %d N %d calls %.0f %.1f %.0f bytes %.0f %.1f %.0f "
           "wall %.3g %.3g %.3g local %.0f %.1f %.0f\n",
           nprocs, nGlobal, calls.max, calls.mean, calls.min, bytes.max,
           bytes.mean, bytes.min, wall.max, wall.mean, wall.min, local.max,
           local.mean, local.min);
  }

  release(radius);
  release(x);
  release(v);
  release(drag);
  release(ksl);
  release(uf);
  delete lmp;
  MPI_Finalize();
  return 0;
}
