#pragma once
// The process-wide parallel run-time (MPI and Kokkos) that Trilinos needs before any sparse system
// exists. Debian's Trilinos is built with OpenMPI, so MPI must be initialised even for a serial run;
// started without mpirun, OpenMPI runs as a singleton (one process, also as root).
//
// Create exactly one, early in main, and let it outlive every SparseSystem:
//
//   int main(int argc, char** argv) {
//     runout::porepressure::ParallelEnvironment parallel(argc, argv);
//     ...
//   }
//
// Why an object in main rather than a lazily created static: MPI can be initialised only once per
// process and must be finalised before exit, while Tpetra objects must be destroyed before it is
// finalised. A static guard would finalise MPI during static destruction, in an unspecified order
// relative to Teuchos' and Kokkos' own statics, and OpenMPI's singleton start forks a helper
// daemon, which is best done once at start-up rather than at the first pore-pressure step in the
// middle of a run. An object in main gives one well-defined lifetime. (The tests start it on first
// need and finalise it from a GoogleTest event listener at the end of the test program, still
// inside main: tests/unit/porepressure/parallel_test_listener.hpp.)
//
// The implementation lives in sparse_system.cpp, the one translation unit that includes Trilinos.

namespace runout::porepressure {

class ParallelEnvironment {
 public:
  // Initialises MPI (unless the program already did) and Kokkos. Throws std::logic_error if a
  // ParallelEnvironment was created before in this process: MPI cannot be initialised twice.
  ParallelEnvironment();
  // The same, passing the command line to MPI_Init and Kokkos (which may consume their options).
  ParallelEnvironment(int& argc, char**& argv);
  // Finalises what the constructor initialised. Every SparseSystem must be gone by then.
  ~ParallelEnvironment();

  ParallelEnvironment(const ParallelEnvironment&) = delete;
  ParallelEnvironment& operator=(const ParallelEnvironment&) = delete;

  // Rank of this process and number of processes in MPI_COMM_WORLD.
  int rank() const;
  int n_processes() const;

  // True between the construction and the destruction of the ParallelEnvironment.
  static bool is_active();
};

}  // namespace runout::porepressure
