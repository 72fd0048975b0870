#include "io/summary_figure.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "io/axis_ticks.hpp"
#include "io/output_error.hpp"
#include "io/png_file.hpp"
#include "io/raster_canvas.hpp"
#include "io/raster_text.hpp"

namespace runout::io {
namespace {

constexpr Rgb white{255, 255, 255};
constexpr Rgb black{0, 0, 0};
constexpr Rgb frame_grey{90, 90, 90};
constexpr Rgb grid_grey{228, 228, 228};
constexpr Rgb ground_tan{236, 228, 208};
constexpr Rgb front_blue{20, 60, 150};

// Tableau 10, the categorical palette of matplotlib and Tableau: ten colours that stay distinct
// for colour-blind readers better than a rainbow does.
constexpr std::array<Rgb, 10> palette{{{31, 119, 180},
                                       {255, 127, 14},
                                       {44, 160, 44},
                                       {214, 39, 40},
                                       {148, 103, 189},
                                       {140, 86, 75},
                                       {227, 119, 194},
                                       {127, 127, 127},
                                       {188, 189, 34},
                                       {23, 190, 207}}};

struct Range {
  double low = std::numeric_limits<double>::infinity();
  double high = -std::numeric_limits<double>::infinity();
  void include(double value) {
    if (std::isfinite(value)) {
      low = std::min(low, value);
      high = std::max(high, value);
    }
  }
  bool empty() const { return !(high >= low); }
  double span() const { return high - low; }
  double centre() const { return 0.5 * (low + high); }
};

// Maps section (or plot) coordinates to canvas pixels.
struct AxisMap {
  PixelBox frame;
  double x_low = 0.0, x_high = 1.0, y_low = 0.0, y_high = 1.0;
  double pixel_x(double x) const { return frame.left + (x - x_low) / (x_high - x_low) * frame.width(); }
  double pixel_y(double y) const { return frame.bottom + (y - y_low) / (y_high - y_low) * frame.height(); }
};

// Sizes scale with the picture; the constants are those that read well at 1200 x 800.
struct Layout {
  double unit = 1.0;  // pixels a "design pixel"
  int title_font = 22, label_font = 15, tick_font = 13, text_font = 15;
  PixelBox section, front, text;
};

Layout layout_for(int width, int height) {
  Layout layout;
  layout.unit = std::min(width / 1200.0, height / 800.0);
  const auto font = [&](double size) { return std::max(8, static_cast<int>(std::lround(size * layout.unit))); };
  layout.title_font = font(22);
  layout.label_font = font(15);
  layout.tick_font = font(13);
  layout.text_font = font(15);
  const double w = width, h = height;
  layout.section = {0.075 * w, 0.47 * h, 0.975 * w, 0.915 * h};
  layout.front = {0.075 * w, 0.09 * h, 0.55 * w, 0.35 * h};
  layout.text = {0.60 * w, 0.03 * h, 0.975 * w, 0.37 * h};
  return layout;
}

int material_at(const SectionPoints& points, std::size_t i) {
  return points.material.empty() ? 0 : points.material[i];
}

std::string material_name(const SummaryFigure& figure, int id) {
  if (id >= 0 && static_cast<std::size_t>(id) < figure.material_names.size() && !figure.material_names[id].empty()) {
    return figure.material_names[id];
  }
  return "material " + std::to_string(id);
}

void check(const SummaryFigure& figure, const std::filesystem::path& target) {
  if (figure.width < 300 || figure.height < 200) {
    throw OutputError(target, "a summary figure needs at least 300 x 200 pixels, not " +
                                  std::to_string(figure.width) + " x " + std::to_string(figure.height));
  }
  const auto check_points = [&](const SectionPoints& points, const std::string& which) {
    if (points.xz.size() % 2 != 0) {
      throw OutputError(target, which + " points hold " + std::to_string(points.xz.size()) +
                                    " coordinates, not (x, z) pairs");
    }
    if (!points.material.empty() && points.material.size() != points.xz.size() / 2) {
      throw OutputError(target, which + " points have " + std::to_string(points.material.size()) +
                                    " material ids for " + std::to_string(points.xz.size() / 2) + " points");
    }
  };
  check_points(figure.initial_points, "initial");
  check_points(figure.final_points, "final");
  if (figure.terrain_xz.size() % 2 != 0) {
    throw OutputError(target, "the terrain holds an odd number of coordinates");
  }
  if (figure.front_time.size() != figure.front_position.size()) {
    throw OutputError(target, "the front series has " + std::to_string(figure.front_time.size()) + " times and " +
                                  std::to_string(figure.front_position.size()) + " positions");
  }
}

// Typical neighbour distance: the given one, or the median distance from a sample of the
// initial points to their nearest neighbour (robust to zones far apart and to a few strays, and
// equal to the lattice spacing for seeded points). At most 200 samples against all points:
// 2e7 distance evaluations for 1e5 points, a few tens of milliseconds.
double point_spacing(const SummaryFigure& figure) {
  if (figure.point_spacing > 0.0) {
    return figure.point_spacing;
  }
  const auto& xz = figure.initial_points.xz.empty() ? figure.final_points.xz : figure.initial_points.xz;
  const std::size_t n = xz.size() / 2;
  if (n < 2) {
    return 0.0;
  }
  const std::size_t n_samples = std::min<std::size_t>(n, 200);
  std::vector<double> nearest;
  nearest.reserve(n_samples);
  for (std::size_t sample = 0; sample < n_samples; ++sample) {
    const std::size_t i = sample * n / n_samples;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < n; ++j) {
      const double distance_squared = (xz[2 * j] - xz[2 * i]) * (xz[2 * j] - xz[2 * i]) +
                                      (xz[2 * j + 1] - xz[2 * i + 1]) * (xz[2 * j + 1] - xz[2 * i + 1]);
      if (j != i && distance_squared > 0.0) {
        best = std::min(best, distance_squared);
      }
    }
    if (std::isfinite(best)) {
      nearest.push_back(std::sqrt(best));
    }
  }
  if (nearest.empty()) {
    return 0.0;
  }
  std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 2, nearest.end());
  return nearest[nearest.size() / 2];
}

// Ticks, labels, grid lines and frame of a plot whose data area is map.frame.
void draw_axes(Canvas& canvas, const AxisMap& map, const Layout& layout, const std::string& x_label,
               const std::string& y_label) {
  const double tick_length = 5.0 * layout.unit;
  const int max_x_intervals = std::max(2, static_cast<int>(map.frame.width() / (90.0 * layout.unit)));
  const int max_y_intervals = std::max(2, static_cast<int>(map.frame.height() / (45.0 * layout.unit)));
  const auto x_ticks = nice_ticks(map.x_low, map.x_high, max_x_intervals);
  const auto y_ticks = nice_ticks(map.y_low, map.y_high, max_y_intervals);
  const double x_step = nice_step(map.x_high - map.x_low, max_x_intervals);
  const double y_step = nice_step(map.y_high - map.y_low, max_y_intervals);

  TextStyle tick_style;
  tick_style.size_px = layout.tick_font;
  tick_style.colour = {40, 40, 40};
  canvas.clip_to_image();
  for (const double x : x_ticks) {
    const double px = map.pixel_x(x);
    canvas.draw_line(px, map.frame.bottom, px, map.frame.bottom - tick_length, 1.0 * layout.unit, frame_grey);
    tick_style.horizontal = HorizontalAnchor::centre;
    tick_style.vertical = VerticalAnchor::top;
    draw_text(canvas, tick_label(x, x_step), px, map.frame.bottom - tick_length - 3.0 * layout.unit, tick_style);
  }
  int widest_y_label = 0;
  for (const double y : y_ticks) {
    const double py = map.pixel_y(y);
    canvas.draw_line(map.frame.left, py, map.frame.left - tick_length, py, 1.0 * layout.unit, frame_grey);
    tick_style.horizontal = HorizontalAnchor::right;
    tick_style.vertical = VerticalAnchor::centre;
    const std::string label = tick_label(y, y_step);
    draw_text(canvas, label, map.frame.left - tick_length - 3.0 * layout.unit, py, tick_style);
    widest_y_label = std::max(widest_y_label, measure_text(label, tick_style).width);
  }
  canvas.stroke_rectangle(map.frame, 1.0 * layout.unit, frame_grey);

  TextStyle label_style;
  label_style.size_px = layout.label_font;
  label_style.horizontal = HorizontalAnchor::centre;
  label_style.vertical = VerticalAnchor::top;
  draw_text(canvas, x_label, 0.5 * (map.frame.left + map.frame.right),
            map.frame.bottom - tick_length - 6.0 * layout.unit - 1.3 * layout.tick_font, label_style);
  label_style.vertical = VerticalAnchor::bottom;
  label_style.rotation_deg = 90.0;
  // Rotated by 90 degrees, the text's "bottom" faces right: anchor it left of the widest tick
  // label, but inside the picture.
  const double y_label_x = map.frame.left - tick_length - 8.0 * layout.unit - widest_y_label;
  draw_text(canvas, y_label, std::max(y_label_x, 1.2 * layout.label_font), 0.5 * (map.frame.bottom + map.frame.top),
            label_style);
}

void draw_grid_lines(Canvas& canvas, const AxisMap& map, const Layout& layout) {
  const int max_x_intervals = std::max(2, static_cast<int>(map.frame.width() / (90.0 * layout.unit)));
  const int max_y_intervals = std::max(2, static_cast<int>(map.frame.height() / (45.0 * layout.unit)));
  canvas.clip_to(map.frame);
  for (const double x : nice_ticks(map.x_low, map.x_high, max_x_intervals)) {
    canvas.draw_line(map.pixel_x(x), map.frame.bottom, map.pixel_x(x), map.frame.top, 1.0, grid_grey);
  }
  for (const double y : nice_ticks(map.y_low, map.y_high, max_y_intervals)) {
    canvas.draw_line(map.frame.left, map.pixel_y(y), map.frame.right, map.pixel_y(y), 1.0, grid_grey);
  }
}

// The section at one scale for x and z (a 1 m square stays square): the data's bounding box,
// padded, is fitted into the frame and the other direction widened to fill it.
AxisMap section_map(const SummaryFigure& figure, const PixelBox& frame) {
  Range x, z;
  const auto include = [&](const std::vector<double>& xz) {
    for (std::size_t k = 0; k + 1 < xz.size(); k += 2) {
      x.include(xz[k]);
      z.include(xz[k + 1]);
    }
  };
  include(figure.terrain_xz);
  include(figure.initial_points.xz);
  include(figure.final_points.xz);
  if (x.empty()) {
    x = {0.0, 1.0};
    z = {0.0, 1.0};
  }
  const double largest = std::max({x.span(), z.span(), 1e-9});
  const double padding = 0.03 * largest;
  const double span_x = std::max(x.span(), 1e-9) + 2.0 * padding;
  const double span_z = std::max(z.span(), 1e-9) + 2.0 * padding;
  const double pixels_per_metre = std::min(frame.width() / span_x, frame.height() / span_z);
  AxisMap map;
  map.frame = frame;
  map.x_low = x.centre() - 0.5 * frame.width() / pixels_per_metre;
  map.x_high = x.centre() + 0.5 * frame.width() / pixels_per_metre;
  map.y_low = z.centre() - 0.5 * frame.height() / pixels_per_metre;
  map.y_high = z.centre() + 0.5 * frame.height() / pixels_per_metre;
  return map;
}

void draw_points(Canvas& canvas, const AxisMap& map, const SectionPoints& points, double radius_px, bool initial) {
  for (std::size_t i = 0; i < points.xz.size() / 2; ++i) {
    const int id = material_at(points, i);
    canvas.fill_disc(map.pixel_x(points.xz[2 * i]), map.pixel_y(points.xz[2 * i + 1]), radius_px,
                     initial ? initial_material_colour(id) : material_colour(id));
  }
}

void draw_section(Canvas& canvas, const SummaryFigure& figure, const Layout& layout) {
  const AxisMap map = section_map(figure, layout.section);
  canvas.clip_to(map.frame);
  canvas.fill_rectangle(map.frame, white);
  draw_grid_lines(canvas, map, layout);

  std::vector<double> terrain_px;
  for (std::size_t k = 0; k + 1 < figure.terrain_xz.size(); k += 2) {
    terrain_px.push_back(map.pixel_x(figure.terrain_xz[k]));
    terrain_px.push_back(map.pixel_y(figure.terrain_xz[k + 1]));
  }
  canvas.clip_to(map.frame);
  if (terrain_px.size() >= 4) {
    // The ground: the terrain closed downwards below the frame.
    std::vector<double> ground = terrain_px;
    const double below = map.frame.bottom - 10.0;
    ground.insert(ground.end(), {terrain_px[terrain_px.size() - 2], below, terrain_px[0], below});
    canvas.fill_polygon(ground, ground_tan);
  }
  const double spacing = point_spacing(figure);
  const double pixels_per_metre = map.frame.width() / (map.x_high - map.x_low);
  // A disc of radius 0.7 spacing covers its point's square cell (half diagonal 0.707 spacing), so
  // that neighbours merge into a continuous deposit; kept visible and not blob-like.
  const double radius_px = std::clamp(0.7 * spacing * pixels_per_metre, 0.8 * layout.unit, 8.0 * layout.unit);
  draw_points(canvas, map, figure.initial_points, radius_px, true);
  draw_points(canvas, map, figure.final_points, radius_px, false);
  canvas.draw_polyline(terrain_px, 2.0 * layout.unit, black);
  draw_axes(canvas, map, layout, "x (m)", "z (m)");
}

void draw_front(Canvas& canvas, const SummaryFigure& figure, const Layout& layout) {
  Range t, x;
  for (std::size_t i = 0; i < figure.front_time.size(); ++i) {
    if (std::isfinite(figure.front_time[i]) && std::isfinite(figure.front_position[i])) {
      t.include(figure.front_time[i]);
      x.include(figure.front_position[i]);
    }
  }
  TextStyle caption;
  caption.size_px = layout.label_font;
  caption.bold = true;
  canvas.clip_to_image();
  draw_text(canvas, "Front position x_f against time", layout.front.left, layout.front.top + 8.0 * layout.unit,
            caption);

  AxisMap map;
  map.frame = layout.front;
  if (t.empty()) {
    t = {0.0, 1.0};
    x = {0.0, 1.0};
  }
  t.include(0.0);  // time axis from the release
  if (!(t.span() > 0.0)) {
    t.high = t.low + 1.0;  // a single sample at t = 0: show the first second
  }
  const double x_pad = std::max(0.05 * x.span(), 1e-3 * std::max(1.0, std::abs(x.centre())));
  const int max_t = std::max(2, static_cast<int>(map.frame.width() / (90.0 * layout.unit)));
  const int max_x = std::max(2, static_cast<int>(map.frame.height() / (45.0 * layout.unit)));
  // Axis ends on round numbers (the tick step's multiples just outside the data).
  const double t_step = nice_step(std::max(t.span(), 1e-9), max_t);
  map.x_low = std::floor(t.low / t_step) * t_step;
  map.x_high = std::max(map.x_low + t_step, std::ceil(t.high / t_step) * t_step);
  const double x_step = nice_step(x.span() + 2.0 * x_pad, max_x);
  map.y_low = std::floor((x.low - x_pad) / x_step) * x_step;
  map.y_high = std::ceil((x.high + x_pad) / x_step) * x_step;

  canvas.clip_to(map.frame);
  canvas.fill_rectangle(map.frame, white);
  draw_grid_lines(canvas, map, layout);
  canvas.clip_to(map.frame);
  std::vector<double> curve;
  for (std::size_t i = 0; i < figure.front_time.size(); ++i) {
    if (std::isfinite(figure.front_time[i]) && std::isfinite(figure.front_position[i])) {
      curve.push_back(map.pixel_x(figure.front_time[i]));
      curve.push_back(map.pixel_y(figure.front_position[i]));
    }
  }
  if (curve.size() == 2) {
    canvas.fill_disc(curve[0], curve[1], 3.0 * layout.unit, front_blue);
  }
  canvas.draw_polyline(curve, 2.0 * layout.unit, front_blue);
  if (curve.empty()) {
    TextStyle note;
    note.size_px = layout.text_font;
    note.colour = frame_grey;
    note.horizontal = HorizontalAnchor::centre;
    note.vertical = VerticalAnchor::centre;
    draw_text(canvas, "no front recorded", 0.5 * (map.frame.left + map.frame.right),
              0.5 * (map.frame.bottom + map.frame.top), note);
  }
  draw_axes(canvas, map, layout, "time t (s)", "x_f (m)");
}

// A line wider than `width` pixels broken at its spaces into lines that fit, the continuations
// indented (a single word wider than the panel stays whole and is clipped); one that fits as it is.
std::vector<std::string> wrapped(const std::string& line, const TextStyle& style, double width) {
  if (measure_text(line, style).width <= width) return {line};
  std::vector<std::string> lines;
  std::string current;
  std::istringstream words(line);
  for (std::string word; words >> word;) {
    const std::string longer = current.empty() ? word : current + " " + word;
    if (!current.empty() && measure_text(longer, style).width > width) {
      lines.push_back(current);
      current = "  " + word;
    } else {
      current = longer;
    }
  }
  if (!current.empty()) lines.push_back(current);
  return lines;
}

// The legend (one line a material: initial and final swatches, name), then the key numbers.
void draw_text_panel(Canvas& canvas, const SummaryFigure& figure, const Layout& layout) {
  canvas.clip_to(layout.text);
  TextStyle style;
  style.size_px = layout.text_font;
  style.vertical = VerticalAnchor::centre;
  const double line_height = 1.45 * layout.text_font;
  double y = layout.text.top - 0.5 * line_height;
  const auto next_line = [&] {
    y -= line_height;
    return y > layout.text.bottom + 0.5 * line_height;
  };

  std::set<int> ids;
  for (std::size_t i = 0; i < figure.initial_points.xz.size() / 2; ++i) {
    ids.insert(material_at(figure.initial_points, i));
  }
  for (std::size_t i = 0; i < figure.final_points.xz.size() / 2; ++i) {
    ids.insert(material_at(figure.final_points, i));
  }
  const double swatch = 0.8 * layout.text_font;
  for (const int id : ids) {
    const double x = layout.text.left;
    canvas.fill_rectangle({x, y - 0.5 * swatch, x + swatch, y + 0.5 * swatch}, initial_material_colour(id));
    canvas.fill_rectangle({x + 1.3 * swatch, y - 0.5 * swatch, x + 2.3 * swatch, y + 0.5 * swatch}, material_colour(id));
    draw_text(canvas, material_name(figure, id) + " (initial, final)", x + 2.9 * swatch, y, style);
    if (!next_line()) {
      return;
    }
  }
  if (!ids.empty()) {
    y -= 0.4 * line_height;
  }
  for (const auto& text_line : figure.text_lines) {
    for (const auto& line : wrapped(text_line, style, layout.text.right - layout.text.left)) {
      draw_text(canvas, line, layout.text.left, y, style);
      if (!next_line()) {
        return;
      }
    }
  }
}

RgbImage render(const SummaryFigure& figure) {
  Canvas canvas(figure.width, figure.height, white);
  const Layout layout = layout_for(figure.width, figure.height);
  TextStyle title;
  title.size_px = layout.title_font;
  title.bold = true;
  title.horizontal = HorizontalAnchor::centre;
  title.vertical = VerticalAnchor::centre;
  draw_text(canvas, figure.title, 0.5 * figure.width, figure.height - 0.04 * figure.height, title);
  draw_section(canvas, figure, layout);
  draw_front(canvas, figure, layout);
  draw_text_panel(canvas, figure, layout);
  return canvas.image();
}

}  // namespace

Rgb material_colour(int material_id) {
  if (material_id < 0) {
    return {100, 100, 100};
  }
  return palette[static_cast<std::size_t>(material_id) % palette.size()];
}

Rgb initial_material_colour(int material_id) {
  // The final colour mixed with 65 % white: clearly lighter, still recognisably the same hue.
  const Rgb full = material_colour(material_id);
  const auto lighten = [](std::uint8_t c) { return static_cast<std::uint8_t>(std::lround(0.35 * c + 0.65 * 255.0)); };
  return {lighten(full.r), lighten(full.g), lighten(full.b)};
}

void write_summary_png(const std::filesystem::path& target, const SummaryFigure& figure) {
  check(figure, target);
  RgbImage image;
  try {
    image = render(figure);
  } catch (const std::runtime_error& error) {
    throw OutputError(target, error.what());
  }
  write_png_atomically(target, image);
}

}  // namespace runout::io
