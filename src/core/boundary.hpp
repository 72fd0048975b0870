#pragma once
// Rigid walls on grid lines, applied to the grid each step (ARCHITECTURE.md, "Base and walls").
// - mirror: exact free slip. The grid beyond the wall holds the mirror image of the material, so the
//   wall node has zero normal velocity and the tangential field is symmetric: nothing sticks.
// - contact: Coulomb friction. On the wall line and on the ghost nodes beyond it, a normal velocity
//   into the wall is removed and the tangential velocity is reduced by mu times that normal impulse
//   (mu infinite: no slip while in contact).
#include <vector>

#include "core/grid.hpp"
#include "domain/scene.hpp"

namespace runout::core {

struct WallState {
  domain::Wall wall;
  int node_line = 0;             // grid index of the wall line along its axis
  bool active = true;
  double normal_force = 0.0;     // N per metre of width the material exerted on the wall, last step
  double dissipated = 0.0;       // J per metre, kinetic energy removed by contact, cumulative
};

class Boundaries {
 public:
  Boundaries() = default;
  Boundaries(const std::vector<domain::Wall>& walls, const GridGeometry& grid);

  // Removes walls whose removal time has come (a gate opening); true when something changed.
  bool update_active(double time);
  // Mirror walls: fold the image's mass, momentum and force onto the real nodes, and write the
  // image into the ghost nodes. Call after points-to-grid, before velocities are computed.
  void fold_mirrors(Grid& grid) const;
  // Mirror only the momentum (MUSL's second transfer).
  void fold_mirror_momentum(Grid& grid) const;
  // Contact walls on the updated velocities; records wall forces and dissipation when dt > 0 and
  // `record` is set.
  void apply_contact(Grid& grid, double dt, bool record);
  const std::vector<WallState>& walls() const { return walls_; }
  std::vector<WallState>& walls() { return walls_; }

 private:
  std::vector<WallState> walls_;
  GridGeometry grid_;
};

}  // namespace runout::core
