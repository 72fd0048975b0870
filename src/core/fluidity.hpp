#pragma once
// The nonlocal fluidity on the grid (docs/theory.md, "Nonlocal fluidity"; material/
// nonlocal_fluidity.hpp): each step, from the points' stress ratios at its start,
//   g - xi^2 laplacian(g) = g_loc
// is solved over the nodes the material covers, with no flux of g through the material's edge;
// each point then takes g - g_loc at its position as the nonlocal part of its update. The point's
// local part is solved implicitly in its own update, the nonlocal part lags one step: a lagged
// local part would be unstable at the steps the elastic waves allow (docs/theory.md).
#include <array>
#include <cstdint>
#include <vector>

#include "core/grid.hpp"
#include "material/tensor.hpp"

namespace runout::core {

// A point's part in the field: its local fluidity g_loc (1/s), 1 / xi^2 (1/m2) and its volume (m2,
// the weight of its values on the nodes). Volume 0: the point takes no part (not confined, separated,
// or of a material without the fluidity) and gets no correction.
struct FluiditySample {
  double local = 0.0;
  double inverse_square_length = 0.0;
  double volume = 0.0;
};

// The discrete problem on a lattice of nx x nz nodes of spacing h (node (i, j) at index i + nx j):
// on each active node k,
//   sum over its active neighbours n of (g_k - g_n) / h^2 + s_k g_k = s_k l_k,
// the five-point Laplacian with no flux to inactive nodes (the edge half a spacing beyond the last
// active node). Conjugate gradients preconditioned by MIC(0), from the values in g, until the
// residual is at most `tolerance` times |s l|; g is 0 on inactive nodes on return. Returns the
// iterations taken, or -1 if max_iterations did not reach the tolerance.
int solve_screened_poisson(int nx, int nz, double spacing, const std::vector<std::uint8_t>& active,
                           const std::vector<double>& screening, const std::vector<double>& source,
                           std::vector<double>& g, double tolerance, int max_iterations);

// The arrays of one solve (each node's active neighbours, the system's diagonal and right-hand
// side, the conjugate-gradient vectors), kept by a caller that solves every step so that a step
// reuses their memory; their values do not carry from one solve to the next.
struct ScreenedPoissonWork {
  std::vector<std::uint8_t> linked;
  std::vector<double> diagonal, b, inverse_root, r, z, p, q;
};
int solve_screened_poisson(int nx, int nz, double spacing, const std::vector<std::uint8_t>& active,
                           const std::vector<double>& screening, const std::vector<double>& source,
                           std::vector<double>& g, double tolerance, int max_iterations, ScreenedPoissonWork& work);

class FluidityField {
 public:
  explicit FluidityField(const GridGeometry& geometry);

  // correction[p] = g(x_p) - samples[p].local for the points that take part, 0 for the others;
  // g interpolated bilinearly from the active nodes around x_p. Starts the solve from the last
  // step's field. Throws std::runtime_error if the solve does not converge.
  void solve(const std::vector<Vec2>& x, const std::vector<FluiditySample>& samples,
             std::vector<double>& correction);

  int iterations() const { return iterations_; }  // of the last solve
  double largest() const { return largest_; }     // largest nodal g of the last solve, 1/s

  static constexpr double tolerance = 1e-8;
  // A node takes part where the points' volume on it is at least this fraction of h^2 (a node
  // inside the material carries h^2; one on its straight edge h^2 / 2, at a corner h^2 / 4).
  static constexpr double active_volume_fraction = 0.1;

 private:
  GridGeometry geometry_;
  int nx_ = 0, nz_ = 0;             // nodes of the grid without its ghosts
  std::vector<double> field_;       // g on every node, as the last solve that held it left it
  std::vector<long> solved_at_;     // the solve that last held each node (-1: none)
  long solves_ = 0;
  // The arrays of a solve over the box of nodes the points reach, kept for their memory.
  std::vector<double> weight_, local_, screening_, box_g_;
  std::vector<std::uint8_t> active_;
  ScreenedPoissonWork work_;
  // Each point's cell (column, row) and the bilinear weights of its corners, for one solve.
  std::vector<std::array<int, 2>> point_cell_;
  std::vector<std::array<double, 4>> point_weight_;
  int iterations_ = 0;
  double largest_ = 0.0;
};

}  // namespace runout::core
