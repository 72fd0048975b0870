#include "core/fluidity.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace runout::core {

namespace {

// The four nodes of the cell holding a point, as lattice offsets within the box, and their bilinear weights.
struct Corners {
  std::array<int, 4> node;
  std::array<double, 4> weight;
};

}  // namespace

int solve_screened_poisson(int nx, int nz, double spacing, const std::vector<std::uint8_t>& active,
                           const std::vector<double>& screening, const std::vector<double>& source,
                           std::vector<double>& g, double tolerance, int max_iterations) {
  ScreenedPoissonWork work;
  return solve_screened_poisson(nx, nz, spacing, active, screening, source, g, tolerance, max_iterations, work);
}

int solve_screened_poisson(int nx, int nz, double spacing, const std::vector<std::uint8_t>& active,
                           const std::vector<double>& screening, const std::vector<double>& source,
                           std::vector<double>& g, double tolerance, int max_iterations, ScreenedPoissonWork& work) {
  const auto n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(nz);
  const double h2 = spacing * spacing;
  // Each active node's active neighbours, once: bit 0 the node at k - 1, bit 1 k + 1, bit 2 k - nx,
  // bit 3 k + nx. The products below visit them in that order.
  std::vector<std::uint8_t>& linked = work.linked;
  linked.assign(n, 0);
  for (int j = 0; j < nz; ++j) {
    for (int i = 0; i < nx; ++i) {
      const std::size_t k = static_cast<std::size_t>(i) + static_cast<std::size_t>(j) * static_cast<std::size_t>(nx);
      if (!active[k]) continue;
      linked[k] = static_cast<std::uint8_t>((i > 0 && active[k - 1] ? 1 : 0) | (i + 1 < nx && active[k + 1] ? 2 : 0) |
                                            (j > 0 && active[k - nx] ? 4 : 0) | (j + 1 < nz && active[k + nx] ? 8 : 0));
    }
  }
  // The system times h^2: diagonal (active neighbours + h^2 s), off-diagonal -1 for each active neighbour.
  std::vector<double>& diagonal = work.diagonal;
  std::vector<double>& b = work.b;
  diagonal.assign(n, 1.0);
  b.assign(n, 0.0);
  double b_norm = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!active[k]) {
      g[k] = 0.0;
      continue;
    }
    diagonal[k] = std::popcount(linked[k]) + h2 * screening[k];
    b[k] = h2 * screening[k] * source[k];
    b_norm += b[k] * b[k];
  }
  b_norm = std::sqrt(b_norm);
  if (b_norm == 0.0) {
    std::fill(g.begin(), g.end(), 0.0);
    return 0;
  }
  const std::size_t row = static_cast<std::size_t>(nx);
  const auto apply = [&](const std::vector<double>& u, std::vector<double>& out) {
    for (std::size_t k = 0; k < n; ++k) {
      if (!active[k]) {
        out[k] = 0.0;
        continue;
      }
      const std::uint8_t links = linked[k];
      double sum = diagonal[k] * u[k];
      if (links & 1) sum -= u[k - 1];
      if (links & 2) sum -= u[k + 1];
      if (links & 4) sum -= u[k - row];
      if (links & 8) sum -= u[k + row];
      out[k] = sum;
    }
  };
  // Every element of these is written before it is read: q by apply, r, z and p by the loop below.
  std::vector<double>& r = work.r;
  std::vector<double>& z = work.z;
  std::vector<double>& p = work.p;
  std::vector<double>& q = work.q;
  for (std::vector<double>* v : {&r, &z, &p, &q}) v->resize(n);
  apply(g, q);
  double rz = 0.0, r_norm = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    r[k] = b[k] - q[k];
    z[k] = r[k] / diagonal[k];
    p[k] = z[k];
    rz += r[k] * z[k];
    r_norm += r[k] * r[k];
  }
  const double target = tolerance * b_norm;
  for (int iteration = 0; iteration <= max_iterations; ++iteration) {
    if (std::sqrt(r_norm) <= target) return iteration;
    if (iteration == max_iterations) break;
    apply(p, q);
    double pq = 0.0;
    for (std::size_t k = 0; k < n; ++k) pq += p[k] * q[k];
    const double alpha = rz / pq;
    double rz_next = 0.0;
    r_norm = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      g[k] += alpha * p[k];
      r[k] -= alpha * q[k];
      z[k] = r[k] / diagonal[k];
      rz_next += r[k] * z[k];
      r_norm += r[k] * r[k];
    }
    const double beta = rz_next / rz;
    rz = rz_next;
    for (std::size_t k = 0; k < n; ++k) p[k] = z[k] + beta * p[k];
  }
  return -1;
}

FluidityField::FluidityField(const GridGeometry& geometry)
    : geometry_(geometry), nx_(geometry.n_cells_x + 1), nz_(geometry.n_cells_z + 1),
      field_(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(nz_), 0.0),
      solved_at_(field_.size(), -1) {}

void FluidityField::solve(const std::vector<Vec2>& x, const std::vector<FluiditySample>& samples,
                          std::vector<double>& correction) {
  const std::size_t n_points = x.size();
  correction.assign(n_points, 0.0);
  const double h = geometry_.cell_size;
  const auto cell_of = [&](const Vec2& position) {
    const auto [column, row] = geometry_.cell_column_row(position);
    return std::array<int, 2>{std::clamp(column, 0, geometry_.n_cells_x - 1),
                              std::clamp(row, 0, geometry_.n_cells_z - 1)};
  };
  // The box of nodes the taking part points reach.
  int i_min = std::numeric_limits<int>::max(), i_max = -1, j_min = std::numeric_limits<int>::max(), j_max = -1;
  for (std::size_t p = 0; p < n_points; ++p) {
    if (samples[p].volume <= 0.0) continue;
    const auto [i, j] = cell_of(x[p]);
    i_min = std::min(i_min, i);
    i_max = std::max(i_max, i + 1);
    j_min = std::min(j_min, j);
    j_max = std::max(j_max, j + 1);
  }
  iterations_ = 0;
  largest_ = 0.0;
  ++solves_;
  if (i_max < 0) return;
  // The lattice of this solve: the box's nodes, (i0 + k % bx, j0 + k / bx) on the grid for box node k.
  const int i0 = i_min, j0 = j_min, bx = i_max - i_min + 1, bz = j_max - j_min + 1;
  const auto n_box = static_cast<std::size_t>(bx) * static_cast<std::size_t>(bz);
  const auto grid_node = [&](std::size_t k) {
    return static_cast<std::size_t>(i0 + static_cast<int>(k % bx)) +
           static_cast<std::size_t>(j0 + static_cast<int>(k / bx)) * static_cast<std::size_t>(nx_);
  };
  weight_.assign(n_box, 0.0);
  local_.assign(n_box, 0.0);
  screening_.assign(n_box, 0.0);
  box_g_.assign(n_box, 0.0);
  active_.assign(n_box, 0);
  const auto corners_of = [&](const Vec2& position) {
    const auto [i, j] = cell_of(position);
    const Vec2 local = (position - geometry_.origin) / h - Vec2(i, j);
    const double fx = std::clamp(local.x(), 0.0, 1.0), fz = std::clamp(local.y(), 0.0, 1.0);
    const int k = (i - i0) + bx * (j - j0);
    return Corners{{k, k + 1, k + bx, k + bx + 1},
                   {(1.0 - fx) * (1.0 - fz), fx * (1.0 - fz), (1.0 - fx) * fz, fx * fz}};
  };
  for (std::size_t p = 0; p < n_points; ++p) {
    const FluiditySample& sample = samples[p];
    if (sample.volume <= 0.0) continue;
    const Corners c = corners_of(x[p]);
    for (int a = 0; a < 4; ++a) {
      const double w = c.weight[a] * sample.volume;
      weight_[c.node[a]] += w;
      local_[c.node[a]] += w * sample.local;
      screening_[c.node[a]] += w * sample.inverse_square_length;
    }
  }
  const double active_weight = active_volume_fraction * h * h;
  for (std::size_t k = 0; k < n_box; ++k) {
    if (weight_[k] < active_weight) continue;
    active_[k] = 1;
    local_[k] /= weight_[k];
    screening_[k] /= weight_[k];
    const std::size_t node = grid_node(k);
    // From the last step's field where the node took part then, else from the local fluidity.
    box_g_[k] = solved_at_[node] == solves_ - 1 ? field_[node] : local_[k];
  }
  const int max_iterations = 20 * (bx + bz) + 1000;
  iterations_ =
      solve_screened_poisson(bx, bz, h, active_, screening_, local_, box_g_, tolerance, max_iterations, work_);
  if (iterations_ < 0) {
    throw std::runtime_error("the nonlocal fluidity's solve did not converge in " + std::to_string(max_iterations) +
                             " iterations (a defect: please report it with the run's checkpoint.h5)");
  }
  for (std::size_t k = 0; k < n_box; ++k) {
    const std::size_t node = grid_node(k);
    field_[node] = box_g_[k];
    if (active_[k]) solved_at_[node] = solves_;
    largest_ = std::max(largest_, box_g_[k]);
  }
  for (std::size_t p = 0; p < n_points; ++p) {
    const FluiditySample& sample = samples[p];
    if (sample.volume <= 0.0) continue;
    const Corners c = corners_of(x[p]);
    double g = 0.0, w = 0.0;
    for (int a = 0; a < 4; ++a) {
      if (!active_[c.node[a]]) continue;
      g += c.weight[a] * box_g_[c.node[a]];
      w += c.weight[a];
    }
    if (w > 0.0) correction[p] = g / w - sample.local;
  }
}

}  // namespace runout::core
