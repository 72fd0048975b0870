// SparseSystem: the fixed 9-point graph, Dirichlet rows, inactive nodes, re-assembly, the solver
// variants and failure reporting, on small problems whose Q1 solution is known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "porepressure/parallel_environment.hpp"
#include "porepressure/q1_element.hpp"
#include "porepressure/sparse_system.hpp"
#include "unit/porepressure/parallel_test_listener.hpp"

namespace runout::porepressure {
namespace {

using SparseSystemTest = testing::WithParallelEnvironment;

// Solves use relative_tolerance 1e-12 on ||b - A h|| / ||b||. For these well-conditioned systems
// (condition number ~ 1e2 to 1e3) the head error is at most cond * 1e-12 * |h| ~ 1e-9 |h|.
constexpr double solver_tolerance = 1e-12;
constexpr double head_tolerance = 1e-8;

SolverOptions tight_options() {
  SolverOptions options;
  options.relative_tolerance = solver_tolerance;
  return options;
}

double node_x(const NodeGrid& grid, int node) { return (node % grid.n_nodes_x) * grid.cell_size_x; }

// Adds the diffusion matrix (and a uniform source) of every cell.
void assemble_all_cells(SparseSystem& system, double conductivity, double source) {
  const NodeGrid& grid = system.grid();
  const CellMatrix diffusion =
      q1_diffusion_matrix(grid.cell_size_x, grid.cell_size_z, conductivity, conductivity);
  const CellVector load = q1_source_vector(grid.cell_size_x, grid.cell_size_z, source);
  for (int k = 0; k < grid.n_cells_z(); ++k) {
    for (int i = 0; i < grid.n_cells_x(); ++i) {
      system.add_cell_matrix({i, k}, diffusion);
      system.add_cell_rhs({i, k}, load);
    }
  }
}

void fix_left_and_right(SparseSystem& system, double left_value, double right_value) {
  const NodeGrid& grid = system.grid();
  for (int k = 0; k < grid.n_nodes_z; ++k) {
    system.set_dirichlet(grid.node(0, k), left_value);
    system.set_dirichlet(grid.node(grid.n_nodes_x - 1, k), right_value);
  }
}

TEST_F(SparseSystemTest, GraphHasNinePointStencilAndIsNeverRebuilt) {
  const NodeGrid grid{7, 5, 0.5, 0.25};
  SparseSystem system(grid, tight_options());
  // In 1-D a node couples to |i - i'| <= 1: n + 2 (n - 1) = 3n - 2 pairs; the 9-point graph is the
  // tensor product of the x and z couplings.
  const std::size_t nine_point_entries = (3 * 7 - 2) * (3 * 5 - 2);
  EXPECT_EQ(system.n_stored_entries(), nine_point_entries);

  std::vector<double> head(grid.n_nodes(), 0.0);
  for (int round = 0; round < 3; ++round) {
    // Each round changes the mask and the Dirichlet set, which a rebuilt map would have to follow.
    std::vector<bool> active(grid.n_nodes(), true);
    for (int node = 0; node <= round; ++node) {
      active[grid.node(3, 4 - node)] = false;
    }
    system.set_active_nodes(active);
    system.clear_dirichlet();
    fix_left_and_right(system, 1.0, 2.0 + round);
    system.zero_values();
    assemble_all_cells(system, 1.0 + round, 0.0);
    system.solve(head);
    EXPECT_EQ(system.n_stored_entries(), nine_point_entries) << "after round " << round;
  }
}

TEST_F(SparseSystemTest, DirichletValuesGiveTheExactLinearProfile) {
  // Steady conduction between h = 2 at x = 0 and h = 5 at x = L, no flow through top and bottom:
  // h = 2 + 3 x / L. Q1 contains linear fields, so the nodal values are exact up to the solve.
  const NodeGrid grid{11, 4, 0.3, 0.2};
  const double length = 10 * grid.cell_size_x;
  SparseSystem system(grid, tight_options());
  fix_left_and_right(system, 2.0, 5.0);
  assemble_all_cells(system, 1e-6, 0.0);  // a realistic hydraulic conductivity, m/s
  std::vector<double> head(grid.n_nodes(), 0.0);
  const SolveReport report = system.solve(head);

  EXPECT_TRUE(report.converged);
  EXPECT_LE(report.relative_residual, solver_tolerance);
  EXPECT_GE(report.iterations, 1);
  for (int node = 0; node < grid.n_nodes(); ++node) {
    EXPECT_NEAR(head[node], 2.0 + 3.0 * node_x(grid, node) / length, head_tolerance * 5.0) << "node " << node;
  }
  for (int k = 0; k < grid.n_nodes_z; ++k) {
    EXPECT_EQ(head[grid.node(0, k)], 2.0);
    EXPECT_EQ(head[grid.node(grid.n_nodes_x - 1, k)], 5.0);
  }
}

TEST_F(SparseSystemTest, ProcessLocalSystemSolvesTheSameProblem) {
  // Distribution::process_local (one system per MPI process, for ensembles) on the problem above.
  const NodeGrid grid{11, 4, 0.3, 0.2};
  const double length = 10 * grid.cell_size_x;
  SolverOptions options = tight_options();
  options.distribution = Distribution::process_local;
  SparseSystem system(grid, options);
  fix_left_and_right(system, 2.0, 5.0);
  assemble_all_cells(system, 1e-6, 0.0);
  std::vector<double> head(grid.n_nodes(), 0.0);
  system.solve(head);
  for (int node = 0; node < grid.n_nodes(); ++node) {
    EXPECT_NEAR(head[node], 2.0 + 3.0 * node_x(grid, node) / length, head_tolerance * 5.0) << "node " << node;
  }
}

TEST_F(SparseSystemTest, InactiveNodesKeepTheirValues) {
  // Bottom two rows of nodes active (the cells of row k = 0 assembled), the rows above inactive with
  // arbitrary values. The active part is the linear profile between its Dirichlet ends; the
  // inactive nodes come back bit for bit as they went in.
  const NodeGrid grid{6, 4, 1.0, 1.0};
  SparseSystem system(grid, tight_options());
  std::vector<bool> active(grid.n_nodes(), false);
  std::vector<double> head(grid.n_nodes(), 0.0);
  for (int node = 0; node < grid.n_nodes(); ++node) {
    const int k = node / grid.n_nodes_x;
    active[node] = k <= 1;
    head[node] = active[node] ? 0.0 : 100.0 + 0.37 * node;
  }
  system.set_active_nodes(active);
  for (int k = 0; k <= 1; ++k) {
    system.set_dirichlet(grid.node(0, k), 1.0);
    system.set_dirichlet(grid.node(5, k), 3.0);
  }
  const CellMatrix diffusion = q1_diffusion_matrix(1.0, 1.0, 1.0, 1.0);
  for (int i = 0; i < grid.n_cells_x(); ++i) {
    system.add_cell_matrix({i, 0}, diffusion);
  }
  const std::vector<double> before = head;
  system.solve(head);
  for (int node = 0; node < grid.n_nodes(); ++node) {
    if (active[node]) {
      EXPECT_NEAR(head[node], 1.0 + 2.0 * node_x(grid, node) / 5.0, head_tolerance * 3.0) << "node " << node;
    } else {
      EXPECT_EQ(head[node], before[node]) << "inactive node " << node;
    }
  }
}

TEST_F(SparseSystemTest, InactiveNeighboursActAsFixedValuesForActiveRows) {
  // h = 1 + 2x + 0.5 x z is harmonic and discretely harmonic for Q1 on a uniform grid (the
  // 9-point stencil sums x z over a ring of neighbours whose offsets cancel), so the Q1 solution
  // with these boundary values is the field itself at every node. Every cell is assembled; left,
  // right and bottom nodes carry Dirichlet values, the top row is inactive and holds the field.
  // The active rows coupled to the top row must take its held values: were the top row solved as
  // unknowns instead, it would follow the natural no-flow condition, but the field has a flux
  // dh/dz = 0.5 x through the top.
  const NodeGrid grid{6, 4, 0.5, 0.5};
  const auto field = [&](int node) {
    const double x = node_x(grid, node), z = (node / grid.n_nodes_x) * grid.cell_size_z;
    return 1.0 + 2.0 * x + 0.5 * x * z;
  };
  SparseSystem system(grid, tight_options());
  std::vector<bool> active(grid.n_nodes(), true);
  std::vector<double> head(grid.n_nodes(), 0.0);
  for (int i = 0; i < grid.n_nodes_x; ++i) {
    active[grid.node(i, 3)] = false;
    head[grid.node(i, 3)] = field(grid.node(i, 3));
    system.set_dirichlet(grid.node(i, 0), field(grid.node(i, 0)));
  }
  for (int k = 0; k < grid.n_nodes_z; ++k) {
    system.set_dirichlet(grid.node(0, k), field(grid.node(0, k)));
    system.set_dirichlet(grid.node(grid.n_nodes_x - 1, k), field(grid.node(grid.n_nodes_x - 1, k)));
  }
  system.set_active_nodes(active);
  assemble_all_cells(system, 1.0, 0.0);
  system.solve(head);
  for (int node = 0; node < grid.n_nodes(); ++node) {
    EXPECT_NEAR(head[node], field(node), head_tolerance * 5.0) << "node " << node;
  }
}

TEST_F(SparseSystemTest, ZeroValuesStartsAFreshAssembly) {
  // -k h'' = s with h(0) = h(L) = 0, uniform in z: h = s x (L - x) / (2k). Linear elements are
  // nodally exact for this 1-D problem (the Green's function lies in the element space), and the
  // z direction adds nothing (the solution is constant in z and the Q1 load is a tensor product).
  // Assembling k = 1 then, after zero_values, k = 4 must give exactly a quarter of the first
  // profile; without the zeroing the second matrix would be k = 5 and the load doubled.
  const NodeGrid grid{9, 3, 0.125, 0.5};
  const double length = 1.0, source = 2.0;
  SparseSystem system(grid, tight_options());
  fix_left_and_right(system, 0.0, 0.0);
  std::vector<double> head(grid.n_nodes(), 0.0);
  for (const double conductivity : {1.0, 4.0}) {
    system.zero_values();
    assemble_all_cells(system, conductivity, source);
    system.solve(head);
    for (int node = 0; node < grid.n_nodes(); ++node) {
      const double x = node_x(grid, node);
      EXPECT_NEAR(head[node], source * x * (length - x) / (2.0 * conductivity), head_tolerance)
          << "k = " << conductivity << ", node " << node;
    }
  }
}

struct SolverVariant {
  KrylovMethod method;
  Preconditioner preconditioner;
  const char* name;
};

class SolverVariants : public testing::WithParallelEnvironment,
                       public ::testing::WithParamInterface<SolverVariant> {};

TEST_P(SolverVariants, SolveThe1dSourceProblemOnA2dGrid) {
  // The problem of ZeroValuesStartsAFreshAssembly on a finer grid, solved by each method and
  // preconditioner: every variant must reach the nodally exact solution.
  const NodeGrid grid{33, 17, 1.0 / 32.0, 1.0 / 32.0};
  SolverOptions options = tight_options();
  options.method = GetParam().method;
  options.preconditioner = GetParam().preconditioner;
  SparseSystem system(grid, options);
  fix_left_and_right(system, 0.0, 0.0);
  assemble_all_cells(system, 1.0, 2.0);
  std::vector<double> head(grid.n_nodes(), 0.0);
  const SolveReport report = system.solve(head);
  EXPECT_TRUE(report.converged);
  EXPECT_LE(report.relative_residual, solver_tolerance);
  EXPECT_LE(report.iterations, options.max_iterations);
  for (int node = 0; node < grid.n_nodes(); ++node) {
    const double x = node_x(grid, node);
    ASSERT_NEAR(head[node], x * (1.0 - x), head_tolerance) << "node " << node;
  }
  ::testing::Test::RecordProperty("iterations", report.iterations);
}

INSTANTIATE_TEST_SUITE_P(
    SparseSystemTest, SolverVariants,
    ::testing::Values(
        SolverVariant{KrylovMethod::conjugate_gradient, Preconditioner::none, "cg_none"},
        SolverVariant{KrylovMethod::conjugate_gradient, Preconditioner::jacobi, "cg_jacobi"},
        SolverVariant{KrylovMethod::conjugate_gradient, Preconditioner::symmetric_gauss_seidel, "cg_sgs"},
        SolverVariant{KrylovMethod::conjugate_gradient, Preconditioner::incomplete_lu, "cg_riluk"},
        SolverVariant{KrylovMethod::gmres, Preconditioner::jacobi, "gmres_jacobi"},
        SolverVariant{KrylovMethod::gmres, Preconditioner::incomplete_lu, "gmres_riluk"}),
    [](const ::testing::TestParamInfo<SolverVariant>& info) { return std::string(info.param.name); });

TEST_F(SparseSystemTest, NonConvergenceThrowsWithReportAndLeavesHeadUntouched) {
  // Two unpreconditioned CG iterations cannot bring a 21 x 21 Poisson system to 1e-12: CG needs
  // of the order of sqrt(condition number) ~ n iterations.
  const NodeGrid grid{21, 21, 0.05, 0.05};
  SolverOptions options;
  options.preconditioner = Preconditioner::none;
  options.relative_tolerance = 1e-12;
  options.max_iterations = 2;
  SparseSystem system(grid, options);
  fix_left_and_right(system, 0.0, 1.0);
  assemble_all_cells(system, 1.0, 1.0);
  std::vector<double> head(grid.n_nodes(), -4.0);
  const std::vector<double> before = head;
  try {
    system.solve(head);
    FAIL() << "expected SolveError";
  } catch (const SolveError& error) {
    EXPECT_FALSE(error.report().converged);
    EXPECT_LE(error.report().iterations, 2);
    EXPECT_GT(error.report().relative_residual, 1e-12);
    EXPECT_NE(std::string(error.what()).find("did not converge"), std::string::npos) << error.what();
  }
  EXPECT_EQ(head, before);
}

TEST_F(SparseSystemTest, BreakdownOnANonPositiveMatrixIsASolveError) {
  // The negated diffusion matrix is negative definite on the active nodes: CG meets p^T A p < 0
  // at its first step and Belos stops; that must reach the caller as a SolveError with context.
  const NodeGrid grid{6, 6, 1.0, 1.0};
  SolverOptions options = tight_options();
  options.preconditioner = Preconditioner::none;
  SparseSystem system(grid, options);
  fix_left_and_right(system, 0.0, 1.0);
  const CellMatrix negated = -q1_diffusion_matrix(1.0, 1.0, 1.0, 1.0);
  for (int k = 0; k < grid.n_cells_z(); ++k) {
    for (int i = 0; i < grid.n_cells_x(); ++i) {
      system.add_cell_matrix({i, k}, negated);
    }
  }
  std::vector<double> head(grid.n_nodes(), 0.0);
  EXPECT_THROW(system.solve(head), SolveError);
}

TEST_F(SparseSystemTest, ZeroRightHandSideGivesZeroHeadWithoutIterating) {
  const NodeGrid grid{5, 5, 1.0, 1.0};
  SparseSystem system(grid, tight_options());
  fix_left_and_right(system, 0.0, 0.0);
  assemble_all_cells(system, 1.0, 0.0);
  std::vector<double> head(grid.n_nodes(), 7.0);
  const SolveReport report = system.solve(head);
  EXPECT_TRUE(report.converged);
  EXPECT_EQ(report.iterations, 0);
  for (const double value : head) {
    EXPECT_EQ(value, 0.0);
  }
}

TEST_F(SparseSystemTest, RejectsBadInput) {
  const NodeGrid grid{4, 3, 1.0, 1.0};
  EXPECT_THROW(SparseSystem(NodeGrid{1, 3, 1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(SparseSystem(NodeGrid{4, 3, 0.0, 1.0}), std::invalid_argument);
  SolverOptions bad_tolerance;
  bad_tolerance.relative_tolerance = 0.0;
  EXPECT_THROW(SparseSystem(grid, bad_tolerance), std::invalid_argument);

  SparseSystem system(grid);
  EXPECT_THROW(system.add_cell_matrix({3, 0}, CellMatrix::Identity()), std::out_of_range);
  EXPECT_THROW(system.add_cell_rhs({0, -1}, CellVector::Ones()), std::out_of_range);
  EXPECT_THROW(system.set_dirichlet(12, 0.0), std::out_of_range);
  EXPECT_THROW(system.set_active_nodes(std::vector<bool>(11, true)), std::invalid_argument);
  std::vector<double> short_head(11, 0.0);
  EXPECT_THROW(system.solve(short_head), std::invalid_argument);
}

TEST(ParallelEnvironment, IsActiveOnceAndCannotBeCreatedTwice) {
  testing::require_parallel_environment();
  EXPECT_TRUE(ParallelEnvironment::is_active());
  EXPECT_THROW(ParallelEnvironment second, std::logic_error);
  EXPECT_TRUE(ParallelEnvironment::is_active());
}

}  // namespace
}  // namespace runout::porepressure
