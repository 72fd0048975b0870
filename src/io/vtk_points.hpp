#pragma once
// Material points as a VTK XML poly data file (.vtp) that ParaView opens directly or through a
// .pvd series (pvd_series.hpp).
#include <filesystem>
#include <span>
#include <vector>

#include "io/point_field.hpp"

namespace runout::io {

// Writes n points at (x, 0, z), positions_xz = (x0, z0, x1, z1, ...) in metres, each a vertex
// cell so that ParaView renders them (as points, or as discs with "Point Gaussian"), with the
// fields as point data (component mapping in point_field.hpp) and the provenance as field data.
// Atomic (atomic_file.hpp). Throws OutputError when a size does not fit or the file cannot be
// written. n = 0 writes a valid empty file.
void write_points_vtp(const std::filesystem::path& target, std::span<const double> positions_xz,
                      const std::vector<PointField>& fields, const std::vector<IntegerField>& integer_fields = {},
                      const Provenance& provenance = {});

}  // namespace runout::io
