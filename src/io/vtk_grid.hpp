#pragma once
// The background grid as a VTK XML image data file (.vti).
#include <filesystem>
#include <vector>

#include "io/point_field.hpp"

namespace runout::io {

// A uniform grid of nodes in the x-z plane: node (i, k) sits at
// (origin_x + i * spacing, origin_z + k * spacing), 0 <= i < n_nodes_x, 0 <= k < n_nodes_z.
struct NodeGrid {
  double origin_x = 0.0;  // m
  double origin_z = 0.0;  // m
  double spacing = 0.0;   // m, the cell size h
  int n_nodes_x = 0;
  int n_nodes_z = 0;
};

// Writes the grid as image data of dimensions (n_nodes_x, 1, n_nodes_z) with origin
// (origin_x, 0, origin_z), so that it lies in the same x-z plane as the points. Node fields are
// indexed with x fastest: node (i, k) is tuple i + n_nodes_x * k (VTK's own point order).
// Component mapping as in point_field.hpp. Atomic; throws OutputError.
void write_grid_vti(const std::filesystem::path& target, const NodeGrid& grid,
                    const std::vector<PointField>& node_fields, const std::vector<IntegerField>& integer_fields = {},
                    const Provenance& provenance = {});

}  // namespace runout::io
