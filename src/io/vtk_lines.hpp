#pragma once
// Geometry of a scene as VTK XML poly data (.vtp): the terrain, the base and walls as polylines,
// the zones as polygons. Coordinates are (x, z) pairs in metres, written at (x, 0, z) like the
// points (point_field.hpp).
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "io/point_field.hpp"

namespace runout::io {

// One polyline through the vertices xz = (x0, z0, x1, z1, ...), at least two of them.
void write_polyline_vtp(const std::filesystem::path& target, std::span<const double> xz,
                        const Provenance& provenance = {});

// Several polylines (e.g. base, back wall and gate) in one file, one line cell each, in order.
void write_polylines_vtp(const std::filesystem::path& target, const std::vector<std::vector<double>>& lines_xz,
                         const Provenance& provenance = {});

// Closed polygons (zones), one polygon cell each, the ring given without repeating its first
// vertex (a repeated closing vertex is dropped). ids (one a polygon, or empty) become the
// integer cell field id_name, so that ParaView colours zones by it.
void write_polygons_vtp(const std::filesystem::path& target, const std::vector<std::vector<double>>& rings_xz,
                        const std::vector<std::int32_t>& ids = {}, const std::string& id_name = "zone",
                        const Provenance& provenance = {});

}  // namespace runout::io
