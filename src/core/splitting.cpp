#include "core/splitting.hpp"

#include <cmath>
#include <utility>

namespace runout::core {

Mat2 reduced_lattice_basis(Mat2 edges) {
  Vec2 a = edges.col(0), b = edges.col(1);
  if (a.squaredNorm() > b.squaredNorm()) std::swap(a, b);
  // Lagrange-Gauss: take from b the whole multiple of a nearest its projection on a, and swap
  // while that leaves b the shorter; each pass shortens the basis, so it ends (a few passes, the
  // basis being reduced at every step and the step's increment close to I).
  while (a.squaredNorm() > 0.0) {
    const double multiple = std::round(a.dot(b) / a.squaredNorm());
    if (multiple == 0.0) break;
    b -= multiple * a;
    if (b.squaredNorm() >= a.squaredNorm()) break;
    std::swap(a, b);
  }
  edges.col(0) = a;
  edges.col(1) = b;
  return edges;
}

namespace {

bool on_material_side(const Vec2& x, const GridGeometry& grid, const std::vector<WallState>& walls) {
  if (!grid.inside(x)) return false;
  for (const auto& state : walls) {
    if (!state.active) continue;
    const auto& wall = state.wall;
    if (wall.material_side * (x[wall.axis] - wall.position) < 0.0) return false;
  }
  return true;
}

}  // namespace

std::size_t split_stretched_points(Points& points, double max_spacing, const GridGeometry& grid,
                                   const std::vector<WallState>& walls) {
  const std::size_t n = points.size();
  std::size_t n_split = 0;
  for (std::size_t p = 0; p < n; ++p) {
    const Vec2 edge = points.domain[p].col(1);
    if (!(edge.norm() > max_spacing)) continue;
    const Vec2 quarter = 0.25 * edge;
    const Vec2 x = points.x[p];
    if (!on_material_side(x - quarter, grid, walls) || !on_material_side(x + quarter, grid, walls)) continue;
    // Both halves keep the point's v and C: the pair's momentum, kinetic energy and APIC inertia
    // are the point's, so the energy accounts hold across the split. Their affine fields are the
    // point's shifted by -/+ C quarter: the next points-to-grid transfer sees the point's field
    // smoothed over the quarter edge, and counts what that costs in the transfer's dissipation.
    // (Halves at v -/+ C quarter would carry the point's field exactly, but add 1/2 m |C quarter|^2
    // of kinetic energy that no account holds.)
    Mat2 halved = points.domain[p];
    halved.col(1) = 0.5 * edge;
    halved = reduced_lattice_basis(halved);
    points.mass[p] *= 0.5;
    points.volume0[p] *= 0.5;
    points.domain[p] = halved;
    const std::size_t twin = points.append_copy(p);
    points.x[p] = x - quarter;
    points.x[twin] = x + quarter;
    ++n_split;
  }
  return n_split;
}

}  // namespace runout::core
