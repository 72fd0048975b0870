#pragma once
// Text on a Canvas, rendered by FreeType through VTK (vtkFreeTypeTools) with the fonts compiled
// into VTK (Arial), so no display, render window or system font is needed and the picture is
// the same on every machine. Strings are UTF-8.
#include <string_view>

#include "io/raster_canvas.hpp"

namespace runout::io {

enum class HorizontalAnchor { left, centre, right };
enum class VerticalAnchor { bottom, centre, top };

struct TextStyle {
  int size_px = 14;  // font size (points at 72 dpi, i.e. pixels)
  Rgb colour{0, 0, 0};
  bool bold = false;
  HorizontalAnchor horizontal = HorizontalAnchor::left;
  VerticalAnchor vertical = VerticalAnchor::bottom;
  double rotation_deg = 0.0;  // counter-clockwise about the anchor
};

// Draws text with its anchor at (x, y) (canvas pixels, from the bottom left). Throws
// std::runtime_error when FreeType cannot render it.
void draw_text(Canvas& canvas, std::string_view text, double x, double y, const TextStyle& style);

// Width and height in pixels of text's unrotated bounding box.
struct TextSize {
  int width = 0;
  int height = 0;
};
TextSize measure_text(std::string_view text, const TextStyle& style);

}  // namespace runout::io
