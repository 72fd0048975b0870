#include "core/fluidity.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace runout::core {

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
  // The preconditioner: the modified incomplete Cholesky factor, MIC(0), of the system in node order,
  // M = (D + L) D^-1 (D + L^T), L the system's couplings to the earlier nodes (k - 1, k - nx), D
  // diagonal with
  //   e_k = d_k - sum over the earlier active neighbours m of f_m^2 (1 + tau [m's other later
  //         neighbour is active]),   f_m = 1 / sqrt(e_m) (inverse_root),
  // where tau = 1 would keep each row sum of M that of the system (the fill MIC adds back to the
  // diagonal), and an e_k below sigma d_k, which would make the factor near singular, is taken as
  // d_k. It takes the condition number from Jacobi's O(xi^2 / h^2) to O(xi / h) (Gustafsson 1978;
  // the form and the tau and sigma of Bridson, "Fluid Simulation for Computer Graphics", 2015); the
  // test against Jacobi has the iterations.
  constexpr double tau = 0.97, sigma = 0.25;
  std::vector<double>& inverse_root = work.inverse_root;
  inverse_root.assign(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    if (!active[k]) continue;
    const std::uint8_t links = linked[k];
    double e = diagonal[k];
    if (links & 1) {
      const double f2 = inverse_root[k - 1] * inverse_root[k - 1];
      e -= f2 * (1.0 + ((linked[k - 1] & 8) ? tau : 0.0));
    }
    if (links & 4) {
      const double f2 = inverse_root[k - row] * inverse_root[k - row];
      e -= f2 * (1.0 + ((linked[k - row] & 2) ? tau : 0.0));
    }
    if (e < sigma * diagonal[k]) e = diagonal[k];
    inverse_root[k] = 1.0 / std::sqrt(e);
  }
  // z = M^-1 r: forward through (D + L) D^-1/2, then back through D^-1/2 (D + L^T); L's entries are
  // -1, so each sweep adds f times the active earlier (later) neighbours' values.
  const auto precondition = [&](const std::vector<double>& r_in, std::vector<double>& z_out) {
    for (std::size_t k = 0; k < n; ++k) {
      if (!active[k]) {
        z_out[k] = 0.0;
        continue;
      }
      const std::uint8_t links = linked[k];
      double t = r_in[k];
      if (links & 1) t += inverse_root[k - 1] * z_out[k - 1];
      if (links & 4) t += inverse_root[k - row] * z_out[k - row];
      z_out[k] = t * inverse_root[k];
    }
    for (std::size_t k = n; k-- > 0;) {
      if (!active[k]) continue;
      const std::uint8_t links = linked[k];
      double t = z_out[k];
      if (links & 2) t += inverse_root[k] * z_out[k + 1];
      if (links & 8) t += inverse_root[k] * z_out[k + row];
      z_out[k] = t * inverse_root[k];
    }
  };
  // Every element of these is written before it is read: q by apply, z by precondition, r and p by
  // the loops below.
  std::vector<double>& r = work.r;
  std::vector<double>& z = work.z;
  std::vector<double>& p = work.p;
  std::vector<double>& q = work.q;
  for (std::vector<double>* v : {&r, &z, &p, &q}) v->resize(n);
  apply(g, q);
  double r_norm = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    r[k] = b[k] - q[k];
    r_norm += r[k] * r[k];
  }
  precondition(r, z);
  double rz = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    p[k] = z[k];
    rz += r[k] * z[k];
  }
  const double target = tolerance * b_norm;
  for (int iteration = 0; iteration <= max_iterations; ++iteration) {
    if (std::sqrt(r_norm) <= target) return iteration;
    if (iteration == max_iterations) break;
    apply(p, q);
    double pq = 0.0;
    for (std::size_t k = 0; k < n; ++k) pq += p[k] * q[k];
    const double alpha = rz / pq;
    r_norm = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      g[k] += alpha * p[k];
      r[k] -= alpha * q[k];
      r_norm += r[k] * r[k];
    }
    precondition(r, z);
    double rz_next = 0.0;
    for (std::size_t k = 0; k < n; ++k) rz_next += r[k] * z[k];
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
  const auto n_points = static_cast<std::int64_t>(x.size());
  correction.assign(x.size(), 0.0);
  const double h = geometry_.cell_size;
  // Each taking part point's cell and bilinear weights, once; the box of nodes those cells reach.
  // Every loop over the points below is per point, or sums in point order, so a solve gives the
  // same bits on any number of threads.
  point_cell_.resize(x.size());
  point_weight_.resize(x.size());
  int i_min = std::numeric_limits<int>::max(), i_max = -1, j_min = std::numeric_limits<int>::max(), j_max = -1;
#pragma omp parallel for schedule(static) if (worth_parallel(x.size())) \
    reduction(min : i_min, j_min) reduction(max : i_max, j_max)
  for (std::int64_t p = 0; p < n_points; ++p) {
    if (samples[p].volume <= 0.0) continue;
    const auto [column, row] = geometry_.cell_column_row(x[p]);
    const int i = std::clamp(column, 0, geometry_.n_cells_x - 1), j = std::clamp(row, 0, geometry_.n_cells_z - 1);
    const Vec2 local = (x[p] - geometry_.origin) / h - Vec2(i, j);
    const double fx = std::clamp(local.x(), 0.0, 1.0), fz = std::clamp(local.y(), 0.0, 1.0);
    point_cell_[p] = {i, j};
    point_weight_[p] = {(1.0 - fx) * (1.0 - fz), fx * (1.0 - fz), (1.0 - fx) * fz, fx * fz};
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
  // The box nodes of a point's cell, in the order of its weights.
  const auto corners_of = [&](std::int64_t p) {
    const int k = (point_cell_[p][0] - i0) + bx * (point_cell_[p][1] - j0);
    return std::array<int, 4>{k, k + 1, k + bx, k + bx + 1};
  };
  weight_.assign(n_box, 0.0);
  local_.assign(n_box, 0.0);
  screening_.assign(n_box, 0.0);
  box_g_.assign(n_box, 0.0);
  active_.assign(n_box, 0);
  for (std::int64_t p = 0; p < n_points; ++p) {
    const FluiditySample& sample = samples[p];
    if (sample.volume <= 0.0) continue;
    const std::array<int, 4> node = corners_of(p);
    for (int a = 0; a < 4; ++a) {
      const double w = point_weight_[p][a] * sample.volume;
      weight_[node[a]] += w;
      local_[node[a]] += w * sample.local;
      screening_[node[a]] += w * sample.inverse_square_length;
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
#pragma omp parallel for schedule(static) if (worth_parallel(x.size()))
  for (std::int64_t p = 0; p < n_points; ++p) {
    const FluiditySample& sample = samples[p];
    if (sample.volume <= 0.0) continue;
    const std::array<int, 4> node = corners_of(p);
    double g = 0.0, w = 0.0;
    for (int a = 0; a < 4; ++a) {
      if (!active_[node[a]]) continue;
      g += point_weight_[p][a] * box_g_[node[a]];
      w += point_weight_[p][a];
    }
    if (w > 0.0) correction[p] = g / w - sample.local;
  }
}

}  // namespace runout::core
