// Verification of the Q1 discretisation and the Trilinos solve: the Laplace equation on the unit
// square with the manufactured harmonic solution h = sin(pi x) sinh(pi z), Dirichlet values on the
// whole boundary, on grids of 8, 16, 32 and 64 cells a side. The maximum nodal error must fall as
// h^2.
//
// Why order 2 and a band of [1.8, 2.2]: the Q1 stencil on a uniform grid (8/3 at the centre, -1/3
// at the 8 neighbours) has truncation error (h^2/12)(u_xxxx + u_zzzz + 4 u_xxzz), by Taylor
// expansion; for this u it is -(h^2/6) pi^4 u, not zero, so the nodal error is C h^2 (1 + O(h^2)),
// with no superconvergence to hide a bug. On these grids the O(h^2) correction moves the observed
// order by a few hundredths at most (it is largest between h = 1/8 and 1/16), and the solver error
// (relative residual 1e-12 times the condition number, about 0.2 / h^2 < 1e3 for the Q1
// Laplacian, times ||h||_2 < 2e2) is below 2e-7, under 3e-4 of the smallest error (8e-4), so
// the order should come out within a few hundredths of 2; the band is wide enough for
// that and narrow enough to catch a first-order defect (a wrong boundary treatment or element
// matrix gives order 1 or 0). Measured (CG + RILUK(0)): errors 5.149e-2, 1.290e-2, 3.216e-3,
// 8.045e-4; orders 1.997, 2.004, 1.999.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "porepressure/q1_element.hpp"
#include "porepressure/sparse_system.hpp"
#include "unit/porepressure/parallel_test_listener.hpp"

namespace runout::porepressure {
namespace {

double manufactured_head(double x, double z) {
  return std::sin(std::numbers::pi * x) * std::sinh(std::numbers::pi * z);
}

struct GridResult {
  double max_nodal_error = 0.0;
  SolveReport report;
};

GridResult solve_on_unit_square(int n_cells, const SolverOptions& options) {
  const double cell_size = 1.0 / n_cells;
  const NodeGrid grid{n_cells + 1, n_cells + 1, cell_size, cell_size};
  SparseSystem system(grid, options);
  const CellMatrix diffusion = q1_diffusion_matrix(cell_size, cell_size, 1.0, 1.0);
  for (int k = 0; k < n_cells; ++k) {
    for (int i = 0; i < n_cells; ++i) {
      system.add_cell_matrix({i, k}, diffusion);
    }
  }
  for (int k = 0; k <= n_cells; ++k) {
    for (int i = 0; i <= n_cells; ++i) {
      if (i == 0 || k == 0 || i == n_cells || k == n_cells) {
        system.set_dirichlet(grid.node(i, k), manufactured_head(i * cell_size, k * cell_size));
      }
    }
  }
  std::vector<double> head(grid.n_nodes(), 0.0);
  GridResult result;
  result.report = system.solve(head);
  for (int k = 0; k <= n_cells; ++k) {
    for (int i = 0; i <= n_cells; ++i) {
      const double error = std::abs(head[grid.node(i, k)] - manufactured_head(i * cell_size, k * cell_size));
      result.max_nodal_error = std::max(result.max_nodal_error, error);
    }
  }
  return result;
}

struct SolverChoice {
  KrylovMethod method;
  Preconditioner preconditioner;
  const char* name;
};

class PoissonConvergence : public testing::WithParallelEnvironment,
                           public ::testing::WithParamInterface<SolverChoice> {};

TEST_P(PoissonConvergence, MaxNodalErrorFallsAsCellSizeSquared) {
  SolverOptions options;
  options.method = GetParam().method;
  options.preconditioner = GetParam().preconditioner;
  options.relative_tolerance = 1e-12;

  std::vector<double> errors;
  for (const int n_cells : {8, 16, 32, 64}) {
    const GridResult result = solve_on_unit_square(n_cells, options);
    EXPECT_TRUE(result.report.converged);
    EXPECT_LE(result.report.relative_residual, options.relative_tolerance);
    errors.push_back(result.max_nodal_error);
    RecordProperty("error_n" + std::to_string(n_cells), std::to_string(result.max_nodal_error));
    RecordProperty("iterations_n" + std::to_string(n_cells), result.report.iterations);
  }
  for (std::size_t level = 1; level < errors.size(); ++level) {
    const double observed_order = std::log2(errors[level - 1] / errors[level]);
    RecordProperty("order_" + std::to_string(level), std::to_string(observed_order));
    EXPECT_GE(observed_order, 1.8) << "between grids " << level - 1 << " and " << level;
    EXPECT_LE(observed_order, 2.2) << "between grids " << level - 1 << " and " << level;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Porepressure, PoissonConvergence,
    ::testing::Values(SolverChoice{KrylovMethod::conjugate_gradient, Preconditioner::incomplete_lu, "cg_riluk"},
                      SolverChoice{KrylovMethod::gmres, Preconditioner::symmetric_gauss_seidel, "gmres_sgs"}),
    [](const ::testing::TestParamInfo<SolverChoice>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace runout::porepressure
