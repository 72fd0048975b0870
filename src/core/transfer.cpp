#include "core/transfer.hpp"

#include <algorithm>

#include "core/shape.hpp"

namespace runout::core {

void Workspace::resize(std::size_t n_points, int n_cells) {
  velocity_gradient.assign(n_points, Mat2::Zero());
  x_next.assign(n_points, Vec2::Zero());
  cell_volume.assign(static_cast<std::size_t>(n_cells), 0.0);
  cell_volume_change.assign(static_cast<std::size_t>(n_cells), 0.0);
}

namespace {

// Visits the stencil of one point: node index, weight, weight gradient, node position minus x_p.
template <class Shape, class Visit>
inline void for_stencil(const GridGeometry& grid, const Vec2& x, Visit&& visit) {
  const auto s = Shape::at(x, grid);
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

template <class Shape>
void points_to_grid(const Points& points, const Vec2& gravity, bool apic, Grid& grid) {
  grid.reset();
  const auto& geometry = grid.geometry;
  for (std::size_t p = 0; p < points.size(); ++p) {
    const double m = points.mass[p];
    const double volume = points.volume(p);
    const Mat2 stress = points.sigma[p].in_plane();
    const Vec2& v = points.v[p];
    const Mat2& C = points.C[p];
    for_stencil<Shape>(geometry, points.x[p], [&](int node, double w, const Vec2& grad, const Vec2& dx) {
      grid.mass[node] += w * m;
      grid.momentum[node] += w * m * (apic ? Vec2(v + C * dx) : v);
      grid.force[node] += w * m * gravity - volume * (stress * grad);
    });
  }
}

template <class Shape>
void momentum_to_grid(const Points& points, bool apic, Grid& grid) {
  std::fill(grid.momentum.begin(), grid.momentum.end(), Vec2::Zero());
  for (std::size_t p = 0; p < points.size(); ++p) {
    const double m = points.mass[p];
    const Vec2& v = points.v[p];
    const Mat2& C = points.C[p];
    for_stencil<Shape>(grid.geometry, points.x[p], [&](int node, double w, const Vec2&, const Vec2& dx) {
      grid.momentum[node] += w * m * (apic ? Vec2(v + C * dx) : v);
    });
  }
}

template <class Shape>
TransferResult grid_to_points(const Grid& grid, double dt, bool apic, bool with_gradient, Points& points,
                              Workspace& work) {
  TransferResult result;
  double max_speed_squared = 0.0;
  const double inertia_inverse = Shape::inertia_inverse(grid.geometry.cell_size);
  for (std::size_t p = 0; p < points.size(); ++p) {
    Vec2 v = Vec2::Zero();
    Mat2 B = Mat2::Zero();   // sum w v_i (x_i - x_p)^T
    Mat2 L = Mat2::Zero();   // sum v_i grad(w)^T
    for_stencil<Shape>(grid.geometry, points.x[p], [&](int node, double w, const Vec2& grad, const Vec2& dx) {
      const Vec2& vi = grid.velocity[node];
      v += w * vi;
      L += vi * grad.transpose();
      if constexpr (!Shape::is_linear) B += w * vi * dx.transpose();
    });
    points.v[p] = v;
    if (apic) {
      points.C[p] = Shape::is_linear ? L : Mat2(inertia_inverse * B);
    }
    if (with_gradient) work.velocity_gradient[p] = L;
    work.x_next[p] = points.x[p] + dt * v;
    max_speed_squared = std::max(max_speed_squared, v.squaredNorm());
  }
  result.max_speed = std::sqrt(max_speed_squared);
  return result;
}

template <class Shape>
void velocity_gradient(const Grid& grid, const Points& points, Workspace& work) {
  for (std::size_t p = 0; p < points.size(); ++p) {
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
