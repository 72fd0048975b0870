// Splitting stretched points (core/splitting.hpp): the reduced basis of the lattice of points
// around a point, worked by hand for simple shear and a stretch, and one split checked field by
// field against what halving a point must keep.
#include "core/splitting.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>  // inverse(), determinant()

#include <cmath>

namespace runout {
namespace {

Mat2 simple_shear(double gamma) {
  Mat2 f;
  f << 1.0, gamma, 0.0, 1.0;
  return f;
}

// The reduced basis spans the same lattice: its columns are whole-number combinations of the
// edges', with determinant +-1 (exact up to the rounding of the basis' entries).
void expect_same_lattice(const Mat2& edges, const Mat2& reduced) {
  const Mat2 combination = edges.inverse() * reduced;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(combination(i, j), std::round(combination(i, j)), 1e-9);
  }
  EXPECT_NEAR(std::abs(combination.determinant()), 1.0, 1e-9);
}

TEST(ReducedLatticeBasis, SimpleShearOpensNoGap) {
  // A square lattice of spacing s sheared by gamma: x' = x + gamma z. The rows stay rows, spacing s
  // along them and s between them, so the shortest basis is (s, 0) and ((gamma - k) s, s), k the
  // whole number nearest gamma: its longer edge s sqrt(1 + (gamma - k)^2), whatever gamma is. The
  // edges as carried are (s, 0) and (gamma s, s).
  const double s = 0.00625;
  for (const double gamma : {0.3, 0.7, 2.4, 7.3, 20.5001, 1660.2}) {
    const Mat2 edges = simple_shear(gamma) * (s * Mat2::Identity());
    const Mat2 reduced = core::reduced_lattice_basis(edges);
    const double rest = gamma - std::round(gamma);
    EXPECT_NEAR(reduced.col(0).norm(), s, 1e-9 * s * gamma) << "gamma " << gamma;
    EXPECT_NEAR(reduced.col(1).norm(), s * std::sqrt(1.0 + rest * rest), 1e-9 * s * gamma) << "gamma " << gamma;
    expect_same_lattice(edges, reduced);
  }
}

TEST(ReducedLatticeBasis, StretchKeepsItsEdges) {
  // A stretch lambda along a direction at 30 deg and 1 / lambda across: the stretched edge is the
  // lattice's shortest there is along it, so the reduced basis keeps it, lambda s long.
  const double s = 0.00625, angle = M_PI / 6.0;
  Mat2 rotation;
  rotation << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  for (const double lambda : {1.5, 4.0, 10.0}) {
    const Mat2 stretch = rotation * Eigen::Vector2d(lambda, 1.0 / lambda).asDiagonal() * rotation.transpose();
    const Mat2 edges = stretch * rotation * (s * Mat2::Identity());  // edges along the axes of the stretch
    const Mat2 reduced = core::reduced_lattice_basis(edges);
    EXPECT_NEAR(reduced.col(0).norm(), s / lambda, 1e-12);
    EXPECT_NEAR(reduced.col(1).norm(), s * lambda, 1e-12);
    expect_same_lattice(edges, reduced);
  }
}

// A grid whose domain holds the point of one_point (0.3, 0.2) and its halves with room to spare:
// 1 m x 1 m of 0.0125 m cells.
const core::GridGeometry roomy{.origin = Vec2::Zero(), .cell_size = 0.0125, .n_cells_x = 80, .n_cells_z = 80};

core::Points one_point(const Mat2& edges) {
  core::Points points;
  points.add(Vec2(0.3, 0.2), 0.00625 * 0.00625, 1600.0, 1, 2);
  points.v[0] = Vec2(1.5, -0.25);
  points.C[0] << 0.5, -2.0, 3.0, 0.25;
  points.J[0] = 0.98;
  points.sigma[0] = Sym3{-1000.0, -2000.0, 300.0, -1500.0};
  points.eps_p[0] = 0.4;
  points.opening[0] = 0.01;
  points.domain[0] = edges;
  return points;
}

TEST(SplitStretchedPoints, HalvesThePointAlongItsStretch) {
  // Edges of a point stretched fourfold along (cos 30, sin 30): 0.025 m along it, 0.0015625 m across.
  const Vec2 along(std::cos(M_PI / 6.0), std::sin(M_PI / 6.0)), across(-along.y(), along.x());
  Mat2 edges;
  edges.col(0) = 0.0015625 * across;
  edges.col(1) = 0.025 * along;
  core::Points points = one_point(edges);
  const core::Points before = points;
  const std::size_t n_split = core::split_stretched_points(points, 0.0125, roomy, {});
  ASSERT_EQ(n_split, 1u);
  ASSERT_EQ(points.size(), 2u);
  // A quarter of the stretched edge either side of the point, each half of its mass and volume.
  EXPECT_NEAR((points.x[0] - (before.x[0] - 0.00625 * along)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((points.x[1] - (before.x[0] + 0.00625 * along)).norm(), 0.0, 1e-15);
  for (std::size_t p = 0; p < 2; ++p) {
    EXPECT_EQ(points.mass[p], 0.5 * before.mass[0]);  // halving is exact in binary
    EXPECT_EQ(points.volume(p), 0.5 * before.volume(0));
    // The rest is the point's: velocity (so momentum and kinetic energy), APIC matrix, stress,
    // plastic strain, opening, material, zone, position at release.
    EXPECT_EQ(points.v[p], before.v[0]);
    EXPECT_EQ(points.C[p], before.C[0]);
    EXPECT_EQ(points.sigma[p].xz, before.sigma[0].xz);
    EXPECT_EQ(points.sigma[p].yy, before.sigma[0].yy);
    EXPECT_EQ(points.eps_p[p], before.eps_p[0]);
    EXPECT_EQ(points.opening[p], before.opening[0]);
    EXPECT_EQ(points.material[p], 1);
    EXPECT_EQ(points.zone[p], 2);
    EXPECT_EQ(points.x_start[p], before.x_start[0]);
    // Each half's edges: the stretched one halved, the other kept.
    EXPECT_NEAR(points.domain[p].col(1).norm(), 0.0125, 1e-15);
    EXPECT_NEAR(points.domain[p].col(0).norm(), 0.0015625, 1e-15);
  }
  EXPECT_EQ(points.id[0], 0);
  EXPECT_EQ(points.id[1], 1);
  // First moment of mass (the centre of mass) kept.
  const Vec2 moment = points.mass[0] * points.x[0] + points.mass[1] * points.x[1];
  EXPECT_NEAR((moment - before.mass[0] * before.x[0]).norm(), 0.0, 1e-15 * before.mass[0]);
}

TEST(SplitStretchedPoints, LeavesAPointWithinTheLimitOrAHalfBeyondAWall) {
  Mat2 edges;
  edges << 0.0, 0.025, 0.003, 0.0;  // stretched along x, 0.025 m
  // Within the limit: nothing happens.
  core::Points points = one_point(edges);
  EXPECT_EQ(core::split_stretched_points(points, 0.026, roomy, {}), 0u);
  EXPECT_EQ(points.size(), 1u);
  // A wall at x = 0.295 (material on its right): the left half would sit at 0.29375, beyond it.
  core::WallState wall;
  wall.wall = {.name = "back", .axis = 0, .position = 0.295, .material_side = +1};
  EXPECT_EQ(core::split_stretched_points(points, 0.0125, roomy, {wall}), 0u);
  EXPECT_EQ(points.size(), 1u);
  // The same wall removed (a gate opened): it splits.
  wall.active = false;
  EXPECT_EQ(core::split_stretched_points(points, 0.0125, roomy, {wall}), 1u);
  EXPECT_EQ(points.size(), 2u);
}

TEST(SplitStretchedPoints, LeavesAPointWhoseHalfWouldLeaveTheGrid) {
  // The domain's edge at x = 0.3 + 0.005 (no wall there: the top of a scene is open): the right
  // half would sit at 0.30625, off the grid, where its stencil would reach past the ghost nodes.
  Mat2 edges;
  edges << 0.0, 0.025, 0.003, 0.0;  // stretched along x, 0.025 m
  core::Points points = one_point(edges);
  const core::GridGeometry narrow{.origin = Vec2(0.305 - 0.0125 * 8, 0.0), .cell_size = 0.0125, .n_cells_x = 8, .n_cells_z = 80};
  ASSERT_TRUE(narrow.inside(points.x[0]));
  EXPECT_EQ(core::split_stretched_points(points, 0.0125, narrow, {}), 0u);
  EXPECT_EQ(points.size(), 1u);
  // A grid one cell wider takes both halves.
  core::GridGeometry wider = narrow;
  wider.n_cells_x += 1;
  EXPECT_EQ(core::split_stretched_points(points, 0.0125, wider, {}), 1u);
  EXPECT_EQ(points.size(), 2u);
}

}  // namespace
}  // namespace runout
