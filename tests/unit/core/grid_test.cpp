// The grid's geometry: points are kept on the rigid base and back wall (the domain's lower and
// left edges) and nowhere else.
#include "core/grid.hpp"

#include <gtest/gtest.h>

namespace runout {
namespace {

TEST(GridGeometry, PointsAreKeptOnTheBaseAndBackWallOnly) {
  core::GridGeometry geometry;
  geometry.origin = Vec2(-0.5, 2.0);
  geometry.cell_size = 0.1;
  geometry.n_cells_x = 10;
  geometry.n_cells_z = 5;
  // Through the base by a round-off distance (the failure the study's row 10 showed): back on it,
  // x untouched. Exact comparisons: max() returns one of its arguments.
  EXPECT_EQ(geometry.kept_off_walls(Vec2(0.1, 2.0 - 4e-8)), Vec2(0.1, 2.0));
  // Through the back wall: back on it.
  EXPECT_EQ(geometry.kept_off_walls(Vec2(-0.5 - 1e-9, 2.3)), Vec2(-0.5, 2.3));
  // Through both: the corner.
  EXPECT_EQ(geometry.kept_off_walls(Vec2(-0.6, 1.9)), Vec2(-0.5, 2.0));
  // Inside, or past the far end and the top (open: the guard reports those): unchanged.
  EXPECT_EQ(geometry.kept_off_walls(Vec2(0.2, 2.25)), Vec2(0.2, 2.25));
  EXPECT_EQ(geometry.kept_off_walls(Vec2(0.7, 2.6)), Vec2(0.7, 2.6));
  EXPECT_FALSE(geometry.inside(geometry.kept_off_walls(Vec2(0.7, 2.6))));
  EXPECT_TRUE(geometry.inside(geometry.kept_off_walls(Vec2(0.1, 2.0 - 4e-8))));
}

}  // namespace
}  // namespace runout
