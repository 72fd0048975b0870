// The nonlocal fluidity's grid solve (core/fluidity.hpp), against closed forms derived here.
//
// The discrete problem on a path of N active nodes of spacing h (a lattice N long, any width, the
// data uniform across it), no flux at either end:
//   (2 g_k - g_{k-1} - g_{k+1}) / h^2 + s g_k = s l_k   (one neighbour at the ends).
// Its operator's eigenvectors are the cosines cos(pi m (k + 1/2) / N) with eigenvalues
// lambda_m = (2 - 2 cos(pi m / N)) / h^2 (the DCT-II), so for l = L0 + L1 cos(pi (k + 1/2) / N)
//   g_k = L0 + L1 s / (s + lambda_1) cos(pi (k + 1/2) / N)
// exactly. As h -> 0, lambda_1 -> (pi / (N h))^2: the continuous g - xi^2 g'' = l on a length N h
// with g' = 0 at its ends, its edges half a spacing beyond the end nodes.
#include "core/fluidity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace runout::core {
namespace {

constexpr double pi = std::numbers::pi;

struct Path {
  int n = 0;
  int width = 0;
  std::vector<double> g;
};

// s = 1 / xi^2 uniform; the lattice n along x, `width` across (z), every node active.
Path solve_path(int n, int width, double spacing, double xi, double l0, double l1) {
  const auto size = static_cast<std::size_t>(n * width);
  std::vector<std::uint8_t> active(size, 1);
  std::vector<double> screening(size, 1.0 / (xi * xi)), source(size), g(size, 0.0);
  for (int j = 0; j < width; ++j) {
    for (int i = 0; i < n; ++i) source[i + n * j] = l0 + l1 * std::cos(pi * (i + 0.5) / n);
  }
  const int iterations = solve_screened_poisson(n, width, spacing, active, screening, source, g, 1e-12, 10000);
  EXPECT_GE(iterations, 0);
  return {n, width, g};
}

TEST(FluidityField, ScreenedPoissonOnAPathIsTheDiscreteClosedForm) {
  const double l0 = 2.0, l1 = 5.0;
  for (const double xi : {0.01, 0.05, 0.2}) {
    const int n = 40;
    const double h = 0.005, s = 1.0 / (xi * xi);
    const Path path = solve_path(n, 3, h, xi, l0, l1);
    const double lambda = (2.0 - 2.0 * std::cos(pi / n)) / (h * h);
    for (int j = 0; j < path.width; ++j) {
      for (int i = 0; i < n; ++i) {
        SCOPED_TRACE(testing::Message() << "xi = " << xi << ", node " << i << ", row " << j);
        const double exact = l0 + l1 * s / (s + lambda) * std::cos(pi * (i + 0.5) / n);
        // Solved to 1e-12 of |s l| in the residual; the operator's smallest eigenvalue is s, so the
        // error is at most 1e-12 |s l| / s ~ 1e-12 sqrt(N) |l|: 1e-9 is that with room.
        EXPECT_NEAR(path.g[i + n * j], exact, 1e-9);
      }
    }
  }
}

TEST(FluidityField, ScreenedPoissonConvergesAtSecondOrderToTheContinuousSolution) {
  // xi = 0.05 m on a length of 0.2 m, so the cosine's amplitude s / (s + (pi / 0.2)^2) = 0.288.
  const double xi = 0.05, length = 0.2, l1 = 1.0;
  const double continuous = 1.0 / (1.0 + xi * xi * (pi / length) * (pi / length));
  std::vector<double> errors;
  for (const int n : {10, 20, 40}) {
    const Path path = solve_path(n, 1, length / n, xi, 0.0, l1);
    // The amplitude: the first node's value over its cosine.
    const double amplitude = path.g[0] / std::cos(pi * 0.5 / n);
    errors.push_back(std::abs(amplitude - continuous));
  }
  // Second order: each halving of h divides the error by 4 (the eigenvalue's error is
  // lambda_1 (pi h / L)^2 / 12), within 5 % for these sizes.
  EXPECT_NEAR(errors[0] / errors[1], 4.0, 0.2);
  EXPECT_NEAR(errors[1] / errors[2], 4.0, 0.2);
}

TEST(FluidityField, InactiveNodesCarryNoFluxAndNoValue) {
  // Two blocks of a row joined by nothing: node 3 is inactive. Each block is uniform, so each
  // takes its own source exactly, whatever the other holds.
  const std::vector<std::uint8_t> active{1, 1, 1, 0, 1, 1};
  const std::vector<double> screening(6, 100.0), source{1.0, 1.0, 1.0, 9.0, 4.0, 4.0};
  std::vector<double> g(6, 3.0);
  ASSERT_GE(solve_screened_poisson(6, 1, 0.01, active, screening, source, g, 1e-12, 100), 0);
  for (int k : {0, 1, 2}) EXPECT_NEAR(g[k], 1.0, 1e-10);
  EXPECT_EQ(g[3], 0.0);
  for (int k : {4, 5}) EXPECT_NEAR(g[k], 4.0, 1e-10);
}

TEST(FluidityField, UniformPointsWithAUniformLocalFluidityGetNoCorrection) {
  GridGeometry geometry;
  geometry.cell_size = 0.01;
  geometry.n_cells_x = 20;
  geometry.n_cells_z = 10;
  std::vector<Vec2> x;
  std::vector<FluiditySample> samples;
  // 2 x 2 points a cell over a block of 10 x 6 cells; one point of the block takes no part.
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 12; ++j) {
      x.emplace_back(0.02 + 0.005 * (i + 0.5), 0.005 * (j + 0.5));
      samples.push_back({3.0, 1e4, 0.005 * 0.005});
    }
  }
  samples[7].volume = 0.0;
  FluidityField field(geometry);
  std::vector<double> correction;
  field.solve(x, samples, correction);
  ASSERT_EQ(correction.size(), x.size());
  for (std::size_t p = 0; p < x.size(); ++p) EXPECT_NEAR(correction[p], 0.0, 1e-7) << "point " << p;
  EXPECT_NEAR(field.largest(), 3.0, 1e-7);
  // Solved again from its own field it has nothing to do.
  field.solve(x, samples, correction);
  EXPECT_EQ(field.iterations(), 0);
}

}  // namespace
}  // namespace runout::core
