#include "core/grid.hpp"

#include <algorithm>
#include <cmath>

namespace runout::core {

int GridGeometry::cell_of(const Vec2& x) const {
  const auto [i, j] = cell_column_row(x);
  return i + j * n_cells_x;
}

Grid::Grid(const GridGeometry& geometry_in) : geometry(geometry_in) { reset(); }

// Fresh zero pages rather than writing zeros: nothing is resident until a step writes it.
void Grid::reset() {
  const auto n = static_cast<std::size_t>(geometry.n_nodes());
  mass = GridArray<double>(n);
  momentum = GridArray<Vec2>(n);
  velocity = GridArray<Vec2>(n);
  force = GridArray<Vec2>();
}

NodeBox NodeBox::united(const NodeBox& other) const {
  if (empty()) return other;
  if (other.empty()) return *this;
  return {std::min(i0, other.i0), std::max(i1, other.i1), std::min(j0, other.j0), std::max(j1, other.j1)};
}

void Grid::reset(const NodeBox& box) {
  if (force.empty()) force.swap(velocity);
  for_each_node(geometry, box, true, [&](int node) {
    mass[node] = 0.0;
    momentum[node] = Vec2::Zero();
    force[node] = Vec2::Zero();
  });
}

}  // namespace runout::core
