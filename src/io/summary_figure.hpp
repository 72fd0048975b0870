#pragma once
// The one-figure summary of a run (ARCHITECTURE.md, "What a run reports"), as a PNG beside the
// outputs: the section with its terrain, the initial deposit (light) and the final one coloured
// by material at equal scale in x and z; the front position against time; the key numbers.
// Drawn into a raster without any render window (none exists on a headless machine).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "io/rgb_image.hpp"

namespace runout::io {

struct SectionPoints {
  std::vector<double> xz;              // (x0, z0, x1, z1, ...), m
  std::vector<std::int32_t> material;  // one material id a point (empty: all material 0)
};

struct SummaryFigure {
  std::string title;
  std::vector<double> terrain_xz;           // the terrain (base and walls) polyline, m
  SectionPoints initial_points;
  SectionPoints final_points;
  std::vector<std::string> material_names;  // legend names by material id ("material <id>" if missing)
  std::vector<double> front_time;           // s
  std::vector<double> front_position;       // x_f at those times, m
  std::vector<std::string> text_lines;      // key numbers, one a line, UTF-8 (those that do not fit are left out)
  // Typical distance between neighbouring points (h / n), m; sets the size of the dots. 0: the
  // median nearest-neighbour distance of (a sample of) the initial points.
  double point_spacing = 0.0;
  int width = 1200;   // pixels
  int height = 800;   // pixels
};

// Renders the figure and writes it as an RGB PNG (atomically). Throws OutputError when the
// figure's arrays do not fit together (odd coordinate counts, ids or times of the wrong length,
// a size under 300 x 200) or the file cannot be written.
void write_summary_png(const std::filesystem::path& target, const SummaryFigure& figure);

// The colours the figure gives material id in the final deposit, and (lighter) in the initial
// one. Ids cycle through ten distinct colours (Tableau 10); negative ids are grey.
Rgb material_colour(int material_id);
Rgb initial_material_colour(int material_id);

}  // namespace runout::io
