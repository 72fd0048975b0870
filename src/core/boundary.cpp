#include "core/boundary.hpp"

#include <cmath>
#include <stdexcept>

namespace runout::core {
namespace {

// The nodes on one grid line normal to `axis`, as (i, j) for line index `line` and the running index.
template <class Visit>
void for_line(const GridGeometry& grid, int axis, int line, Visit&& visit) {
  if (axis == 0) {
    for (int j = -GridGeometry::ghost; j <= grid.n_cells_z + GridGeometry::ghost; ++j) visit(grid.node(line, j));
  } else {
    for (int i = -GridGeometry::ghost; i <= grid.n_cells_x + GridGeometry::ghost; ++i) visit(grid.node(i, line));
  }
}

Vec2 reflect(const Vec2& v, int axis) {
  Vec2 r = v;
  r[axis] = -r[axis];
  return r;
}

// The image of the material beyond a mirror wall adds, at each real node, what the real material
// gives the node's mirror image beyond the wall. In three passes over all mirror walls (fold the
// ghosts onto the real nodes; double the wall lines; copy the images back into the ghosts), so
// that two walls two or more cells apart each see the other's contributions. Closer walls (a
// column one cell wide) would also need images of images; they are not modelled.
template <class Quantity>
void for_mirror_pairs(const std::vector<WallState>& walls, const GridGeometry& geometry, Quantity&& quantity) {
  for (const auto& state : walls) {
    if (!state.active || state.wall.kind != domain::WallKind::mirror) continue;
    const int axis = state.wall.axis;
    const int side = state.wall.material_side;
    const int n_along = axis == 0 ? geometry.n_nodes_z() : geometry.n_nodes_x();
    for (int k = 1; k <= GridGeometry::ghost; ++k) {
      const int ghost_line = state.node_line - side * k;
      const int real_line = state.node_line + side * k;
      for (int along = 0; along < n_along; ++along) {
        const int a = along - GridGeometry::ghost;
        const int ghost_node = axis == 0 ? geometry.node(ghost_line, a) : geometry.node(a, ghost_line);
        const int real_node = axis == 0 ? geometry.node(real_line, a) : geometry.node(a, real_line);
        quantity(ghost_node, real_node, axis);
      }
    }
  }
}

template <bool with_mass_and_force>
void fold(const std::vector<WallState>& walls, const GridGeometry& geometry, Grid& grid) {
  for_mirror_pairs(walls, geometry, [&](int ghost_node, int real_node, int axis) {
    grid.momentum[real_node] += reflect(grid.momentum[ghost_node], axis);
    if constexpr (with_mass_and_force) {
      grid.mass[real_node] += grid.mass[ghost_node];
      grid.force[real_node] += reflect(grid.force[ghost_node], axis);
    }
  });
  // On the wall line the image adds the same mass and tangential momentum and cancels the normal.
  for (const auto& state : walls) {
    if (!state.active || state.wall.kind != domain::WallKind::mirror) continue;
    const int axis = state.wall.axis;
    for_line(geometry, axis, state.node_line, [&](int node) {
      grid.momentum[node] *= 2.0;
      grid.momentum[node][axis] = 0.0;
      if constexpr (with_mass_and_force) {
        grid.mass[node] *= 2.0;
        grid.force[node] *= 2.0;
        grid.force[node][axis] = 0.0;
      }
    });
  }
  for_mirror_pairs(walls, geometry, [&](int ghost_node, int real_node, int axis) {
    grid.momentum[ghost_node] = reflect(grid.momentum[real_node], axis);
    if constexpr (with_mass_and_force) {
      grid.mass[ghost_node] = grid.mass[real_node];
      grid.force[ghost_node] = reflect(grid.force[real_node], axis);
    }
  });
}

}  // namespace

Boundaries::Boundaries(const std::vector<domain::Wall>& walls, const GridGeometry& grid) : grid_(grid) {
  for (const auto& wall : walls) {
    WallState state;
    state.wall = wall;
    const double offset = wall.axis == 0 ? grid.origin.x() : grid.origin.y();
    const double line = (wall.position - offset) / grid.cell_size;
    state.node_line = static_cast<int>(std::lround(line));
    if (std::abs(line - state.node_line) > 1e-6) {
      throw std::invalid_argument("wall '" + wall.name + "' does not lie on a grid line");
    }
    state.active = true;  // while the initial state forms, every wall holds (a gate is a wall)
    walls_.push_back(state);
  }
}

bool Boundaries::update_active(double time) {
  bool changed = false;
  for (auto& state : walls_) {
    const bool active = time < state.wall.removal_time;
    changed |= active != state.active;
    state.active = active;
  }
  return changed;
}

void Boundaries::fold_mirrors(Grid& grid) const { fold<true>(walls_, grid_, grid); }
void Boundaries::fold_mirror_momentum(Grid& grid) const { fold<false>(walls_, grid_, grid); }

void Boundaries::apply_contact(Grid& grid, double dt, bool record) {
  for (auto& state : walls_) {
    if (!state.active || state.wall.kind != domain::WallKind::contact) continue;
    const int axis = state.wall.axis;
    const int side = state.wall.material_side;
    const double mu = state.wall.friction_coefficient;
    const double wall_speed = state.wall.normal_velocity;
    double impulse = 0.0;
    double dissipated = 0.0;
    for (int k = 0; k <= GridGeometry::ghost; ++k) {
      for_line(grid_, axis, state.node_line - side * k, [&](int node) {
        const double m = grid.mass[node];
        if (m <= 0.0) return;
        Vec2& v = grid.velocity[node];
        // Normal component along the inward normal, relative to the (possibly moving) wall.
        const double v_normal = side * v[axis] - wall_speed;
        if (v_normal >= 0.0) return;  // separating: no contact force
        const Vec2 before = v;
        const double dv_normal = -v_normal;
        v[axis] = side * wall_speed;
        const int tangent = 1 - axis;
        const double v_tangent = v[tangent];
        if (!std::isfinite(mu) || std::abs(v_tangent) <= mu * dv_normal) {
          v[tangent] = 0.0;
        } else {
          v[tangent] = v_tangent - std::copysign(mu * dv_normal, v_tangent);
        }
        impulse += m * dv_normal;
        dissipated += 0.5 * m * (before.squaredNorm() - v.squaredNorm());
      });
    }
    if (record && dt > 0.0) {
      state.normal_force = impulse / dt;
      state.dissipated += dissipated;
    }
  }
}

}  // namespace runout::core
