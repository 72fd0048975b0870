#include "io/raster_canvas.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace runout::io {
namespace {

std::uint8_t mix(std::uint8_t under, std::uint8_t over, double weight) {
  return static_cast<std::uint8_t>(std::lround(under + weight * (static_cast<double>(over) - under)));
}

// Coverage of a pixel whose centre lies at signed distance `inside` within an edge (negative:
// outside): a linear ramp one pixel wide centred on the edge.
double coverage_from_depth(double inside) { return std::clamp(inside + 0.5, 0.0, 1.0); }

}  // namespace

Canvas::Canvas(int width, int height, Rgb background) : image_(width, height, background) { clip_to_image(); }

void Canvas::clip_to(const PixelBox& box) {
  // Pixel i is inside when its centre i + 0.5 lies in [left, right).
  const auto first = [](double edge) { return static_cast<int>(std::ceil(edge - 0.5)); };
  clip_x_begin_ = std::max(0, first(box.left));
  clip_x_end_ = std::min(width(), first(box.right));
  clip_y_begin_ = std::max(0, first(box.bottom));
  clip_y_end_ = std::min(height(), first(box.top));
}

void Canvas::clip_to_image() {
  clip_x_begin_ = 0;
  clip_x_end_ = width();
  clip_y_begin_ = 0;
  clip_y_end_ = height();
}

void Canvas::blend(int x, int y, Rgb colour, double coverage) {
  if (x < clip_x_begin_ || x >= clip_x_end_ || y < clip_y_begin_ || y >= clip_y_end_ || !(coverage > 0.0)) {
    return;
  }
  if (coverage >= 1.0) {
    image_.set(x, y, colour);
    return;
  }
  const Rgb under = image_.at(x, y);
  image_.set(x, y, {mix(under.r, colour.r, coverage), mix(under.g, colour.g, coverage), mix(under.b, colour.b, coverage)});
}

void Canvas::draw_line(double x0, double y0, double x1, double y1, double line_width, Rgb colour) {
  const double half_width = 0.5 * line_width;
  const double dx = x1 - x0;
  const double dy = y1 - y0;
  const double length_squared = dx * dx + dy * dy;
  // Visit the pixels near the line piece by piece (pieces at most 16 px long) so that a long
  // diagonal does not scan its whole bounding box; a pixel is drawn by the one piece that holds
  // the foot of its perpendicular on the line (ends clamped), so none is blended twice.
  const int n_pieces = std::max(1, static_cast<int>(std::ceil(std::sqrt(length_squared) / 16.0)));
  const double reach = half_width + 1.0;
  for (int piece = 0; piece < n_pieces; ++piece) {
    const double t_begin = static_cast<double>(piece) / n_pieces;
    const double t_end = static_cast<double>(piece + 1) / n_pieces;
    const double ax = x0 + t_begin * dx, ay = y0 + t_begin * dy;
    const double bx = x0 + t_end * dx, by = y0 + t_end * dy;
    const int i_begin = static_cast<int>(std::floor(std::min(ax, bx) - reach));
    const int i_end = static_cast<int>(std::ceil(std::max(ax, bx) + reach));
    const int j_begin = static_cast<int>(std::floor(std::min(ay, by) - reach));
    const int j_end = static_cast<int>(std::ceil(std::max(ay, by) + reach));
    for (int j = std::max(j_begin, clip_y_begin_); j < std::min(j_end, clip_y_end_); ++j) {
      for (int i = std::max(i_begin, clip_x_begin_); i < std::min(i_end, clip_x_end_); ++i) {
        const double px = i + 0.5 - x0;
        const double py = j + 0.5 - y0;
        const double t = length_squared > 0.0 ? (px * dx + py * dy) / length_squared : 0.0;
        const int owner = std::clamp(static_cast<int>(std::floor(t * n_pieces)), 0, n_pieces - 1);
        if (owner != piece) {
          continue;
        }
        const double foot = std::clamp(t, 0.0, 1.0);
        const double distance = std::hypot(px - foot * dx, py - foot * dy);
        blend(i, j, colour, coverage_from_depth(half_width - distance));
      }
    }
  }
}

void Canvas::draw_polyline(std::span<const double> xy, double line_width, Rgb colour) {
  for (std::size_t k = 0; k + 3 < xy.size(); k += 2) {
    draw_line(xy[k], xy[k + 1], xy[k + 2], xy[k + 3], line_width, colour);
  }
}

void Canvas::fill_disc(double centre_x, double centre_y, double radius, Rgb colour) {
  const int i_begin = std::max(clip_x_begin_, static_cast<int>(std::floor(centre_x - radius - 1.0)));
  const int i_end = std::min(clip_x_end_, static_cast<int>(std::ceil(centre_x + radius + 1.0)));
  const int j_begin = std::max(clip_y_begin_, static_cast<int>(std::floor(centre_y - radius - 1.0)));
  const int j_end = std::min(clip_y_end_, static_cast<int>(std::ceil(centre_y + radius + 1.0)));
  for (int j = j_begin; j < j_end; ++j) {
    for (int i = i_begin; i < i_end; ++i) {
      const double distance = std::hypot(i + 0.5 - centre_x, j + 0.5 - centre_y);
      blend(i, j, colour, coverage_from_depth(radius - distance));
    }
  }
}

void Canvas::fill_rectangle(const PixelBox& box, Rgb colour) {
  const auto first = [](double edge) { return static_cast<int>(std::ceil(edge - 0.5)); };
  for (int j = std::max(clip_y_begin_, first(box.bottom)); j < std::min(clip_y_end_, first(box.top)); ++j) {
    for (int i = std::max(clip_x_begin_, first(box.left)); i < std::min(clip_x_end_, first(box.right)); ++i) {
      image_.set(i, j, colour);
    }
  }
}

void Canvas::stroke_rectangle(const PixelBox& box, double line_width, Rgb colour) {
  const double xy[] = {box.left, box.bottom, box.right, box.bottom, box.right, box.top,
                       box.left, box.top,    box.left,  box.bottom};
  draw_polyline(xy, line_width, colour);
}

void Canvas::fill_polygon(std::span<const double> xy, Rgb colour) {
  const std::size_t n = xy.size() / 2;
  if (n < 3) {
    return;
  }
  std::vector<double> crossings;
  for (int j = clip_y_begin_; j < clip_y_end_; ++j) {
    const double y = j + 0.5;
    crossings.clear();
    for (std::size_t a = 0; a < n; ++a) {
      const std::size_t b = (a + 1) % n;
      const double ya = xy[2 * a + 1], yb = xy[2 * b + 1];
      // Half-open rule: an edge counts when y lies in [min, max), so a vertex is crossed once.
      if ((ya <= y && y < yb) || (yb <= y && y < ya)) {
        const double xa = xy[2 * a], xb = xy[2 * b];
        crossings.push_back(xa + (y - ya) / (yb - ya) * (xb - xa));
      }
    }
    std::sort(crossings.begin(), crossings.end());
    for (std::size_t k = 0; k + 1 < crossings.size(); k += 2) {
      const int i_begin = std::max(clip_x_begin_, static_cast<int>(std::ceil(crossings[k] - 0.5)));
      const int i_end = std::min(clip_x_end_, static_cast<int>(std::ceil(crossings[k + 1] - 0.5)));
      for (int i = i_begin; i < i_end; ++i) {
        image_.set(i, j, colour);
      }
    }
  }
}

}  // namespace runout::io
