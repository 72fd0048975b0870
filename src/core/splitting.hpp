#pragma once
// Splitting a point in two where the material has stretched it (docs/theory.md, "Splitting
// stretched points").
//
// Each point carries the edges of its share of material, the columns of Points::domain: a square
// of its area at seeding, carried by every step's deformation increment (the one its stress and
// J saw). Its neighbours were seeded on the same lattice and deform alike, so these edges span
// the lattice of points around it; after a reduction of that basis (Lagrange-Gauss) the longer
// edge is the spacing of the points along the direction the material stretched. Simple shear
// lengthens the edges without opening gaps (the reduction takes that out), a stretch does: the
// tall column's deposit, whose points end up in lines several cells apart (docs/validation_history.md,
// "Points in lines"). Where that spacing exceeds a limit, the point becomes two, each of half its
// mass and volume, a quarter of the edge either side of it, with its velocity and stress: mass,
// momentum, kinetic energy and the first moment of mass are kept exactly.
#include <cstddef>
#include <vector>

#include "core/boundary.hpp"
#include "core/points.hpp"

namespace runout::core {

// The reduced basis of the lattice the columns of `edges` span: the same lattice, with
// |a| <= |b| and |a . b| <= |a|^2 / 2 (a the first column), so that b is as short as it can be.
Mat2 reduced_lattice_basis(Mat2 edges);

// Splits each point whose longer reduced edge exceeds `max_spacing` (m) in two along that edge, on
// the material side of every active wall and inside the grid's domain (a point that would put a
// half through a wall or off the grid waits: the next points-to-grid transfer, which runs before
// the step's guards, would write a half's stencil past the grid's ghost nodes).
// Appends the new halves, with new ids (the next numbers, so that the ids stay 0 .. n - 1);
// returns how many points were split.
std::size_t split_stretched_points(Points& points, double max_spacing, const GridGeometry& grid,
                                   const std::vector<WallState>& walls);

}  // namespace runout::core
