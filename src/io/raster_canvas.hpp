#pragma once
// Drawing on an RgbImage for the summary figure: anti-aliased lines and discs, filled
// rectangles and polygons, all limited to a clip box.
//
// Coordinates are in pixels, continuous, from the bottom-left corner of the image: pixel (i, j)
// covers [i, i + 1) x [j, j + 1) and its centre is (i + 0.5, j + 0.5). Edges are anti-aliased
// by the coverage of a pixel estimated from the distance of its centre to the shape's outline
// (a one-pixel ramp), which is exact for straight edges at any angle to within a few percent.
#include <span>

#include "io/rgb_image.hpp"

namespace runout::io {

struct PixelBox {
  double left = 0.0;
  double bottom = 0.0;
  double right = 0.0;
  double top = 0.0;
  double width() const { return right - left; }
  double height() const { return top - bottom; }
};

class Canvas {
 public:
  Canvas(int width, int height, Rgb background);

  int width() const { return image_.width(); }
  int height() const { return image_.height(); }
  const RgbImage& image() const { return image_; }

  // Later drawing only touches pixels whose centre lies in box (and in the image).
  void clip_to(const PixelBox& box);
  void clip_to_image();

  // Mixes colour into pixel (x, y) with weight coverage in [0, 1] (1 replaces the pixel).
  void blend(int x, int y, Rgb colour, double coverage);

  // A straight stroke line_width pixels wide with round ends.
  void draw_line(double x0, double y0, double x1, double y1, double line_width, Rgb colour);
  // Strokes through the vertices xy = (x0, y0, x1, y1, ...).
  void draw_polyline(std::span<const double> xy, double line_width, Rgb colour);
  void fill_disc(double centre_x, double centre_y, double radius, Rgb colour);
  void fill_rectangle(const PixelBox& box, Rgb colour);
  void stroke_rectangle(const PixelBox& box, double line_width, Rgb colour);
  // Even-odd fill of the closed polygon through xy (not anti-aliased).
  void fill_polygon(std::span<const double> xy, Rgb colour);

 private:
  RgbImage image_;
  int clip_x_begin_ = 0, clip_x_end_ = 0, clip_y_begin_ = 0, clip_y_end_ = 0;  // pixel index ranges
};

}  // namespace runout::io
