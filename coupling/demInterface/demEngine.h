// Thin owner of one LIGGGHTS instance, kept free of OpenFOAM headers (the
// two code bases define clashing macros and names). The coupling reads the
// particle arrays in place and writes fluid forces into fix couple/granular.
#ifndef GF_DEM_ENGINE_H
#define GF_DEM_ENGINE_H

#include <cstdio>
#include <mpi.h>
#include <string>
#include <vector>

namespace LAMMPS_NS {
class LAMMPS;
class FixCoupleGranular;
} // namespace LAMMPS_NS

namespace gfCoupling {

class demEngine {
public:
  // args: extra liggghts command-line flags (e.g. -var name value).
  // registerPlugins false: the suite's LIGGGHTS styles are left out (the
  // bare engine, for measuring what the styles cost)
  demEngine(MPI_Comm comm, const std::vector<std::string> &args,
            bool registerPlugins = true);
  ~demEngine();

  void file(const std::string &inputFile);
  void command(const std::string &line);

  // Creates the property/atom and fix couple/granular that carry CFD forces.
  void enableCoupling();

  // Advances n DEM steps with the forces held fixed.
  void run(long n);

  // write_restart to file, continued exactly by a run restarted from it
  // and by the next run() here
  void writeRestart(const std::string &file);

  // Deletes the atoms with these ids (delete_atoms, ids kept as they are).
  // Collective: every rank passes the same list. The next run() sets up
  // (the neighbour lists still hold the deleted atoms), with the other
  // atoms' total forces held as a continuing run has them.
  void deleteAtoms(const std::vector<int> &ids);

  double timeStep() const;
  double time() const; // elapsed simulated time of the DEM
  long step() const;
  void boxBounds(double lo[3], double hi[3]) const;
  bool periodic(int dim) const;

  int nLocal() const;
  long nGlobal() const;
  double **x() const;
  double **v() const;
  double **omega() const;
  double *radius() const;
  double *rmass() const;
  int *tag() const;

  // nLocal x 3 array that fix couple/granular adds to the DEM force.
  double **cfdForce();

  // nLocal x 10 array of the drag fix couple/granular re-evaluates on every
  // DEM step: beta [kg/s], fluid velocity (3), the impulse the fluid was
  // given for it (3), the impulse received since the exchange (3)
  double **cfdDrag();

  // max beta dt_DEM / m over all particles (collective)
  double maxDragRelaxation() const;

  // promised minus received drag impulse, summed over all ranks
  // (collective): what the fluid still owes the particles' momentum
  void pendingImpulse(double p[3]) const;

  // total coupling force of the last DEM step (collective)
  void lastCouplingForce(double f[3]) const;

  // nLocal array: global fluid cell of each particle at the last exchange
  double *cfdCell();

  // Largest particle-particle overlap over all ranks, as a fraction of the
  // smaller radius, from the pair style's neighbour list (the pairs the
  // contact model sees); 0 if none. With id/xyz (every rank alike) one
  // particle of that pair is broadcast too: the guard asks for it only
  // when it trips, so a normal step costs one reduction.
  double maxOverlap(long *id = nullptr, double *xyz = nullptr) const;

  // Shortest undamped linear-spring contact time pi sqrt(m_eff / k_n) over
  // the particle type pairs (m_eff = m/2 of the lightest particle), from
  // the property/global kn of hooke/stiffness; 0 when there is none (a
  // Hertz model, whose contact time depends on the impact speed), with
  // fewer than two particles or when no fix integrates their motion.
  double contactTime() const;

  // Index of the first local particle with a non-finite position or
  // velocity, or -1.
  int firstNonFinite() const;

  double totalMass() const;         // over all ranks
  void momentum(double p[3]) const; // sum m v over all ranks

  LAMMPS_NS::LAMMPS *lammps() { return lmp_; }

  // quiet: the screen gets only LIGGGHTS's ERROR and WARNING lines until
  // quiet(false). Every coupling step's run prints a thermo header, two
  // thermo lines and its loop time, 5 of the 14 MB per simulated second of
  // the vertical pipe's solver log; the log file keeps everything.
  void quiet(bool on);

private:
  LAMMPS_NS::LAMMPS *lmp_;
  LAMMPS_NS::FixCoupleGranular *fix_;
  bool ranOnce_;
  bool ownsMpi_;
  MPI_Comm comm_;
  FILE *screen_ = nullptr; // LIGGGHTS's own screen while quiet
  FILE *filter_ = nullptr;
};

} // namespace gfCoupling

#endif
