#include "core/transfer.hpp"

#include <algorithm>
#include <cmath>

#include "core/shape.hpp"

namespace runout::core {

void PointBins::resize(std::size_t n_points, const GridGeometry& grid) {
  n_strips = (grid.n_cells_x + strip_width - 1) / strip_width;
  begin.assign(static_cast<std::size_t>(n_strips) + 1, 0);
  points.assign(n_points, 0);
  strip_of.assign(n_points, 0);
  thread_count.assign(static_cast<std::size_t>(omp_get_max_threads()) * static_cast<std::size_t>(n_strips), 0);
}

// A counting sort by strip, stable (each strip lists its points in increasing index), in parallel:
// each thread counts a contiguous range of points, and the ranges are laid out strip by strip,
// thread by thread, which is the serial sort's order for any thread count.
void PointBins::build(const std::vector<Vec2>& x, const GridGeometry& grid) {
  const auto n = static_cast<std::int64_t>(x.size());
  const auto strips = static_cast<std::size_t>(n_strips);
  const std::size_t max_threads = static_cast<std::size_t>(omp_get_max_threads());
  if (thread_count.size() < max_threads * strips) thread_count.resize(max_threads * strips);
  int column_min = grid.n_cells_x, column_max = -1, row_min = grid.n_cells_z, row_max = -1;
#pragma omp parallel if (worth_parallel(x.size())) reduction(min : column_min, row_min) reduction(max : column_max, row_max)
  {
    const std::int64_t threads = omp_get_num_threads(), thread = omp_get_thread_num();
    const std::int64_t first = n * thread / threads, last = n * (thread + 1) / threads;
    std::int32_t* const count = thread_count.data() + static_cast<std::size_t>(thread) * strips;
    std::fill(count, count + strips, 0);
    for (std::int64_t p = first; p < last; ++p) {
      const auto [column, row] = grid.cell_column_row(x[p]);
      column_min = std::min(column_min, column);
      column_max = std::max(column_max, column);
      row_min = std::min(row_min, row);
      row_max = std::max(row_max, row);
      const int strip = std::clamp(column / strip_width, 0, n_strips - 1);
      strip_of[p] = strip;
      ++count[strip];
    }
#pragma omp barrier
#pragma omp single
    {
      std::int32_t offset = 0;
      for (std::size_t s = 0; s < strips; ++s) {
        begin[s] = offset;
        for (std::int64_t t = 0; t < threads; ++t) {
          std::int32_t& c = thread_count[static_cast<std::size_t>(t) * strips + s];
          const std::int32_t points_here = c;
          c = offset;  // from here on: the next free place of thread t's points in strip s
          offset += points_here;
        }
      }
      begin[strips] = offset;
    }
    for (std::int64_t p = first; p < last; ++p) points[count[strip_of[p]]++] = static_cast<std::int32_t>(p);
  }
  // A point in cell column c touches node lines c - 1 .. c + 2 (quadratic B-splines; linear:
  // c .. c + 1); a wall's image reaches one line further.
  const int g = GridGeometry::ghost;
  reach = {std::max(-g, column_min - 2), std::min(grid.n_cells_x + g, column_max + 3), std::max(-g, row_min - 2),
           std::min(grid.n_cells_z + g, row_max + 3)};
  cells = {std::max(0, column_min - 1), std::min(grid.n_cells_x - 1, column_max + 1), std::max(0, row_min - 1),
           std::min(grid.n_cells_z - 1, row_max + 1)};
}

void Workspace::resize(std::size_t n_points, const GridGeometry& grid) {
  velocity_gradient.assign(n_points, Mat2::Zero());
  cell_volume.clear();
  cell_volume_change.clear();
  cell_count.clear();
  v_next.assign(n_points, Vec2::Zero());
  C_next.assign(n_points, Mat2::Zero());
  sigma_next.assign(n_points, Sym3{});
  eps_p_next.assign(n_points, 0.0);
  opening_next.assign(n_points, 0.0);
  block_sum.assign(3 * ((n_points + reduction_block - 1) / reduction_block + 1), 0.0);
  block_seconds.assign((n_points + reduction_block - 1) / reduction_block + 1, 0.0);
  bins.resize(n_points, grid);
}

void Workspace::fit_points(std::size_t n_points) {
  velocity_gradient.resize(n_points);
  v_next.resize(n_points);
  C_next.resize(n_points);
  sigma_next.resize(n_points);
  eps_p_next.resize(n_points);
  opening_next.resize(n_points);
  const std::size_t n_blocks = (n_points + reduction_block - 1) / reduction_block + 1;
  if (block_sum.size() < 3 * n_blocks) block_sum.resize(3 * n_blocks, 0.0);
  if (block_seconds.size() < n_blocks) block_seconds.resize(n_blocks, 0.0);
  bins.points.resize(n_points);
  bins.strip_of.resize(n_points);
}

void Workspace::fit_cells() {
  const std::size_t n = bins.cells.size();
  if (cell_volume.size() >= n) return;
  cell_volume.resize(n);
  cell_volume_change.resize(n);
}

namespace {

// Visits the stencil of one point: node index, weight, weight gradient, node position minus x_p.
template <class Shape, class Visit>
inline void for_stencil(const GridGeometry& grid, const Vec2& x, Visit&& visit) {
  const auto s = Shape::at(x, grid);
  // The rows stay a loop: g++ 12 unrolls the whole 3 x 3 B-spline stencil of grid-to-points into
  // slower code. Kept a loop, grid-to-points takes 0.56-0.61 x the time, the other phases and the
  // linear functions are unchanged, and the bits are the same (docs/performance.md).
#pragma GCC unroll 1
  for (int b = 0; b < Shape::n; ++b) {
    const int j = s.base_j + b;
    for (int a = 0; a < Shape::n; ++a) {
      const int i = s.base_i + a;
      const double w = s.wx[a] * s.wz[b];
      const Vec2 grad(s.dwx[a] * s.wz[b], s.wx[a] * s.dwz[b]);
      visit(grid.node(i, j), w, grad, grid.node_position(i, j) - x);
    }
  }
}

// Runs scatter(p) for every point, strips of one colour at a time (see transfer.hpp).
template <class Scatter>
void for_points_by_strip_colour(const PointBins& bins, Scatter&& scatter) {
  for (int colour = 0; colour < 2; ++colour) {
    for_strip_runs(bins, colour, 2, [&](int s) {
      for (std::int32_t k = bins.begin[s]; k < bins.begin[s + 1]; ++k) scatter(bins.points[k]);
    });
  }
}

template <class Shape>
void points_to_grid(const Points& points, const PointBins& bins, const Vec2& gravity, bool apic, Grid& grid) {
  const auto& geometry = grid.geometry;
  for_points_by_strip_colour(bins, [&](std::int32_t p) {
    const double m = points.mass[p];
    const double volume = points.volume(p);
    const Mat2 stress = points.sigma[p].in_plane();
    const Vec2& v = points.v[p];
    const Mat2& C = points.C[p];
    const Vec2 weight = m * gravity;
    for_stencil<Shape>(geometry, points.x[p], [&](int node, double w, const Vec2& grad, const Vec2& dx) {
      grid.mass[node] += w * m;
      grid.momentum[node] += w * m * (apic ? Vec2(v + C * dx) : v);
      grid.force[node] += w * weight - volume * (stress * grad);
    });
  });
}

template <class Shape>
void momentum_to_grid(const Points& points, const Workspace& work, bool apic, Grid& grid) {
  for_points_by_strip_colour(work.bins, [&](std::int32_t p) {
    const double m = points.mass[p];
    const Vec2& v = work.v_next[p];
    const Mat2& C = work.C_next[p];
    for_stencil<Shape>(grid.geometry, points.x[p], [&](int node, double w, const Vec2&, const Vec2& dx) {
      grid.momentum[node] += w * m * (apic ? Vec2(v + C * dx) : v);
    });
  });
}

// With_flip a template argument, so that the default path (no FLIP) is the plain transfer's code.
template <class Shape, bool with_flip>
TransferResult grid_to_points_with(const Grid& grid, bool apic, bool with_gradient, double flip,
                                   const GridArray<Vec2>& old_velocity, const Points& points, Workspace& work) {
  const double inertia_inverse = Shape::inertia_inverse(grid.geometry.cell_size);
  const auto n = static_cast<std::int64_t>(points.size());
  double max_speed_squared = 0.0;
#pragma omp parallel for schedule(static) reduction(max : max_speed_squared) if (worth_parallel(points.size()))
  for (std::int64_t p = 0; p < n; ++p) {
    Vec2 v = Vec2::Zero();
    Vec2 v_old = Vec2::Zero();  // sum w v_i before the update (FLIP only)
    Mat2 B = Mat2::Zero();   // sum w v_i (x_i - x_p)^T
    Mat2 L = Mat2::Zero();   // sum v_i grad(w)^T
    for_stencil<Shape>(grid.geometry, points.x[p], [&](int node, double w, const Vec2& grad, const Vec2& dx) {
      const Vec2& vi = grid.velocity[node];
      v += w * vi;
      L += vi * grad.transpose();
      if constexpr (!Shape::is_linear) B += w * vi * dx.transpose();
      if constexpr (with_flip) v_old += w * old_velocity[node];
    });
    if constexpr (with_flip) v += flip * (points.v[p] - v_old);
    work.v_next[p] = v;
    work.C_next[p] = apic ? (Shape::is_linear ? L : Mat2(inertia_inverse * B)) : Mat2::Zero();
    if (with_gradient) work.velocity_gradient[p] = L;
    max_speed_squared = std::max(max_speed_squared, v.squaredNorm());
  }
  return {std::sqrt(max_speed_squared)};
}

template <class Shape>
TransferResult grid_to_points(const Grid& grid, bool apic, bool with_gradient, double flip,
                              const GridArray<Vec2>& old_velocity, const Points& points, Workspace& work) {
  return flip > 0.0 ? grid_to_points_with<Shape, true>(grid, apic, with_gradient, flip, old_velocity, points, work)
                    : grid_to_points_with<Shape, false>(grid, apic, with_gradient, flip, old_velocity, points, work);
}

template <class Shape>
void velocity_gradient(const Grid& grid, const Points& points, Workspace& work) {
  const auto n = static_cast<std::int64_t>(points.size());
#pragma omp parallel for schedule(static) if (worth_parallel(points.size()))
  for (std::int64_t p = 0; p < n; ++p) {
    Mat2 L = Mat2::Zero();
    for_stencil<Shape>(grid.geometry, points.x[p], [&](int node, double, const Vec2& grad, const Vec2&) {
      L += grid.velocity[node] * grad.transpose();
    });
    work.velocity_gradient[p] = L;
  }
}

template <class Shape>
Kernels kernels_for() {
  return {&points_to_grid<Shape>, &momentum_to_grid<Shape>, &grid_to_points<Shape>, &velocity_gradient<Shape>};
}

}  // namespace

Kernels make_kernels(config::ShapeFunction shape) {
  switch (shape) {
    case config::ShapeFunction::linear: return kernels_for<LinearShape>();
    case config::ShapeFunction::bspline2: return kernels_for<QuadraticBSplineShape>();
  }
  return kernels_for<QuadraticBSplineShape>();
}

}  // namespace runout::core
