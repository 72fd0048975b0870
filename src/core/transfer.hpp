#pragma once
// Point-grid transfers of one explicit step, for a shape function chosen once at set-up.
#include <vector>

#include "config/site_config.hpp"
#include "core/grid.hpp"
#include "core/points.hpp"

namespace runout::core {

// Per-step scratch arrays, sized once (no allocation in the time loop).
struct Workspace {
  std::vector<Mat2> velocity_gradient;  // L = grad v at each point, 1/s
  std::vector<Vec2> x_next;             // positions after this step
  std::vector<double> cell_volume;      // F-bar: sum of point volumes in a cell
  std::vector<double> cell_volume_change;  // F-bar: sum of V_p det(dF_p) in a cell
  void resize(std::size_t n_points, int n_cells);
};

struct TransferResult {
  double max_speed = 0.0;    // largest point speed after the step, m/s
};

struct Kernels {
  // Mass, APIC momentum, internal force -V sigma grad(w) and gravity m w g on the nodes.
  void (*points_to_grid)(const Points& points, const Vec2& gravity, bool apic, Grid& grid);
  // MUSL's second transfer: momentum only, from the updated point velocities.
  void (*momentum_to_grid)(const Points& points, bool apic, Grid& grid);
  // Velocities (and the APIC matrix) back to the points; next positions into the workspace; the
  // velocity gradient too when `with_gradient` (USL).
  TransferResult (*grid_to_points)(const Grid& grid, double dt, bool apic, bool with_gradient, Points& points,
                                   Workspace& work);
  // The velocity gradient alone (MUSL), at the points' current positions.
  void (*velocity_gradient)(const Grid& grid, const Points& points, Workspace& work);
};

Kernels make_kernels(config::ShapeFunction shape);

}  // namespace runout::core
