#pragma once
// The sparse linear system of the implicit storage equation on the grid nodes (ARCHITECTURE.md
// "Pore water"): A h = b over all nodes of a structured nx x nz node grid, assembled from Q1 cell
// matrices and solved by a Belos Krylov method (CG or GMRES) with an Ifpack2 preconditioner.
//
// The sparsity graph is the 9-point stencil of Q1 cells (a node couples to the 8 nodes of the up to
// 4 cells around it) over every node of the grid, built once at construction and never changed.
// Nodes outside the saturated region are switched off by an active mask instead: a fixed node
// (inactive, or carrying a Dirichlet value) gets a diagonal row d h_i = d value_i, and its column is
// eliminated from the active rows (b_j -= A_ji value_i, A_ji = 0), so the matrix stays symmetric
// positive definite for CG. The diagonal d is the row's own assembled diagonal where positive, else
// the mean active diagonal: a unit diagonal would make ||b|| (and so the relative residual) depend on
// the units of k and C.
//
// Parallel runs: with Distribution::all_processes the rows are split in contiguous blocks over
// MPI_COMM_WORLD. Every process calls the same assembly functions with the same (whole-grid) data
// and keeps the rows it owns; solve() returns the whole solution on every process. With
// Distribution::process_local each process solves its own system (ensembles of runs over ranks).
//
// Trilinos types stay behind the pointer to implementation: this header is cheap to include.
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "porepressure/q1_element.hpp"

namespace runout::porepressure {

// A structured grid of n_nodes_x x n_nodes_z nodes with uniform spacing; node (i, k) has the index
// i + n_nodes_x * k (i along x, k along z). Cell (i, k) spans nodes i..i+1, k..k+1.
struct NodeGrid {
  int n_nodes_x = 0;
  int n_nodes_z = 0;
  double cell_size_x = 0.0;  // m
  double cell_size_z = 0.0;  // m

  int n_nodes() const { return n_nodes_x * n_nodes_z; }
  int n_cells_x() const { return n_nodes_x - 1; }
  int n_cells_z() const { return n_nodes_z - 1; }
  int node(int i, int k) const { return i + n_nodes_x * k; }
};

struct CellIndex {
  int i = 0;
  int k = 0;
};

enum class KrylovMethod { conjugate_gradient, gmres };
// Ifpack2 preconditioners: RELAXATION (Jacobi or symmetric Gauss-Seidel, processor-local in parallel)
// or RILUK (incomplete LU with a level of fill). All are symmetric for a symmetric matrix, so each
// may precondition CG.
enum class Preconditioner { none, jacobi, symmetric_gauss_seidel, incomplete_lu };
enum class Distribution { all_processes, process_local };

struct SolverOptions {
  KrylovMethod method = KrylovMethod::conjugate_gradient;
  Preconditioner preconditioner = Preconditioner::incomplete_lu;
  int ilu_fill_level = 0;        // RILUK level of fill, >= 0
  int relaxation_sweeps = 1;     // sweeps of Jacobi / symmetric Gauss-Seidel, >= 1
  double relative_tolerance = 1e-10;  // on ||b - A h|| / ||b||
  int max_iterations = 1000;
  int gmres_restart = 50;        // Krylov vectors kept before GMRES restarts
  Distribution distribution = Distribution::all_processes;
};

struct SolveReport {
  int iterations = 0;
  double relative_residual = 0.0;  // true residual ||b - A h||_2 / ||b||_2 after the solve
  bool converged = false;
};

// Thrown by SparseSystem::solve when the Krylov method fails to reach the tolerance (or breaks down).
class SolveError : public std::runtime_error {
 public:
  SolveError(const std::string& message, const SolveReport& report)
      : std::runtime_error(message), report_(report) {}
  const SolveReport& report() const { return report_; }

 private:
  SolveReport report_;
};

class SparseSystem {
 public:
  // Builds the graph of the whole grid, every node active, no Dirichlet node, all values zero.
  // Requires an active ParallelEnvironment (std::logic_error otherwise) and a grid of at least
  // 2 x 2 nodes with positive cell sizes (std::invalid_argument otherwise).
  explicit SparseSystem(const NodeGrid& grid, const SolverOptions& options = {});
  ~SparseSystem();
  SparseSystem(SparseSystem&&) noexcept;
  SparseSystem& operator=(SparseSystem&&) noexcept;
  SparseSystem(const SparseSystem&) = delete;
  SparseSystem& operator=(const SparseSystem&) = delete;

  const NodeGrid& grid() const;

  // Which nodes take part in the solve; is_active has one entry per node. Inactive nodes keep the
  // value they have in the head vector passed to solve().
  void set_active_nodes(const std::vector<bool>& is_active);
  // Fixes the head at a node (e.g. p_w = 0 at the water table and at drained boundaries); the value
  // holds until clear_dirichlet() and takes precedence over the active mask.
  void set_dirichlet(int node, double value);
  void clear_dirichlet();

  // Sets every matrix and right-hand-side value to zero, keeping the graph (start of a time step).
  void zero_values();
  // A += matrix on the 4 nodes of the cell (local order of q1_element.hpp); b += rhs likewise.
  void add_cell_matrix(CellIndex cell, const CellMatrix& matrix);
  void add_cell_rhs(CellIndex cell, const CellVector& rhs);
  void add_node_rhs(int node, double value);

  // Solves A h = b under the active mask and the Dirichlet values. On entry `head` (one value per
  // node) is the initial guess and carries the values of the inactive nodes; on success it holds
  // the solution (Dirichlet nodes exactly at their values, inactive nodes unchanged). Throws
  // SolveError, leaving `head` untouched, if the method does not converge within the options'
  // tolerance and iteration limit.
  SolveReport solve(std::vector<double>& head);

  // Number of stored matrix entries over all processes; fixed at construction (graph never rebuilt).
  std::size_t n_stored_entries() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace runout::porepressure
