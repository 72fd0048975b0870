#pragma once
// Terrain sections from files, read with GDAL: a profile given directly (CSV, or a LineString with
// elevations in a GeoJSON file or Shapefile), or a DEM (GeoTIFF) sampled along a map trace.
// Section coordinates are (chainage or x, z) in metres.
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/polygon.hpp"

namespace runout::geometry {

// A terrain file that is missing, unreadable or not what it should be. what() starts with the
// file's path; file() gives it alone.
class TerrainError : public GeometryError {
 public:
  TerrainError(std::filesystem::path file, const std::string& message);
  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
};

// Reads a section profile.
// - CSV (by extension .csv): a header row naming columns "x" and "z", or "x_m" and "z_m" (any
//   letter case, other columns ignored, separator detected by GDAL: comma, semicolon, tab or
//   space); one point a row, in metres, in file order.
// - Anything else GDAL reads as vectors (GeoJSON, Shapefile, GeoPackage, ...): the first
//   LineString feature of the first layer that has one. Its vertices must carry elevations
//   (x, y, z): the section runs along the line, with chainage (the cumulative horizontal
//   distance from the first vertex) as its x and the elevation as its z. The layer's CRS must be
//   projected in metres (or absent, then metres are assumed); geographic coordinates (degrees,
//   which GeoJSON files without a "crs" member are by definition) are refused, as are 2-D lines
//   (sample a DEM along those with sample_dem_along_line). Elevations are taken as metres; a
//   compound CRS whose vertical part is in another unit (feet) is refused.
// Consecutive repeated points are dropped; x (or chainage) must then increase from point to point:
// a section is z as a function of x. Throws TerrainError naming the file and the fault (missing,
// unreadable, wrong columns with the columns found, a bad number with its line, x not increasing
// with its line or vertex, no LineString, no elevations, fewer than 2 points).
Polyline read_polyline(const std::filesystem::path& file);

// Samples band 1 of a DEM (GeoTIFF, or any raster GDAL reads) along a map polyline given in the
// raster's CRS, and returns the section: chainage along the line vs elevation. Samples lie every
// `step` metres of chainage from 0, at every vertex of the line and at its end. Elevations are
// bilinear in the four surrounding pixel centres (pixel-is-area convention, the band's scale and
// offset applied); within half a pixel of the raster's edge, where four centres do not surround
// the point, the nearest 2 x 2 block is extended linearly, so planes stay exact everywhere. The
// CRS must be projected in metres (or absent), the band's unit metres (or unset). Throws
// TerrainError for a missing or unreadable file, no georeferencing, a raster smaller than 2 x 2,
// a sample outside the raster or touching a nodata pixel (both naming the chainage and the map
// point), and GeometryError for a bad line or step.
Polyline sample_dem_along_line(const std::filesystem::path& geotiff, const std::vector<Point2>& map_line_xy,
                               double step);

}  // namespace runout::geometry
