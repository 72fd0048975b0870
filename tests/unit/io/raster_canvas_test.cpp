// Drawing primitives (io/raster_canvas.hpp, io/raster_text.hpp). "Ink" is the coverage summed
// over pixels: black on white, (255 - grey) / 255 a pixel; it is compared with the area of the
// shape worked out by hand.
#include "io/raster_canvas.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "io/raster_text.hpp"

namespace runout::io {
namespace {

constexpr Rgb white{255, 255, 255};
constexpr Rgb black{0, 0, 0};

double ink(const RgbImage& image, int x_begin = 0, int x_end = -1) {
  if (x_end < 0) {
    x_end = image.width();
  }
  double sum = 0.0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = x_begin; x < x_end; ++x) {
      sum += (255.0 - image.at(x, y).r) / 255.0;
    }
  }
  return sum;
}

TEST(RasterCanvas, DiscInkIsItsArea) {
  Canvas canvas(100, 100, white);
  const double radius = 10.0;
  canvas.fill_disc(50.3, 49.6, radius, black);
  // The edge ramp c(d) = clamp(r + 1/2 - d, 0, 1) integrates over the plane to
  // pi (r - 1/2)^2 + 2 pi int_0^1 (1 - u)(r - 1/2 + u) du = pi r^2 + pi / 12. Pixel sampling and
  // 8-bit rounding (at most 1/510 on each of ~130 edge pixels) stay well below 0.5.
  EXPECT_NEAR(ink(canvas.image()), std::numbers::pi * radius * radius + std::numbers::pi / 12.0, 0.5);
}

TEST(RasterCanvas, HorizontalLineCoversItsWidthExactly) {
  Canvas canvas(100, 40, white);
  canvas.draw_line(10.0, 20.5, 90.0, 20.5, 3.0, black);
  // Rows 19, 20, 21 have centres at distance 1, 0, 1 <= 1.5 from the line: coverage 1; rows 18 and
  // 22 are at distance 2: coverage clamp(1.5 + 0.5 - 2) = 0. Away from the ends, 3 a column.
  EXPECT_EQ(canvas.image().at(50, 21), black);
  EXPECT_EQ(canvas.image().at(50, 19), black);
  EXPECT_EQ(canvas.image().at(50, 22), white);
  EXPECT_EQ(canvas.image().at(50, 18), white);
  EXPECT_NEAR(ink(canvas.image(), 20, 80), 3.0 * 60.0, 1e-12);
}

TEST(RasterCanvas, LongSlantedLineIsBlendedOnce) {
  Canvas canvas(200, 200, white);
  const double width = 2.0;
  const double x0 = 20.3, y0 = 30.1, x1 = 171.7, y1 = 160.9;  // 200 px long: drawn in 13 pieces
  canvas.draw_line(x0, y0, x1, y1, width, black);
  // A stroke with round ends: width * length + pi (width/2)^2 (+ pi/12 from the edge ramp at the
  // ends). Along the sides the ramp integrates to the width exactly, and at this generic slope
  // the pixel centres sample all offsets from the line evenly, so the sampling error averages
  // out (at exactly 45 degrees it would not: every row then sees the same offsets). A pixel
  // blended twice where two pieces meet would add ink along the edges (about 1 px^2 a joint, 12
  // joints): a tolerance of 2 catches that.
  const double length = std::hypot(x1 - x0, y1 - y0);
  EXPECT_NEAR(ink(canvas.image()), width * length + std::numbers::pi * (1.0 + 1.0 / 12.0), 2.0);
}

TEST(RasterCanvas, PolygonFillCountsPixelCentresInside) {
  Canvas canvas(50, 50, white);
  const std::vector<double> triangle{0.0, 0.0, 40.0, 0.0, 0.0, 40.0};
  canvas.fill_polygon(triangle, black);
  // Centres (i + 1/2, j + 1/2) with x + y < 40, i.e. i + j <= 38: sum_{s=0}^{38} (s + 1) = 780.
  // Centres on the hypotenuse (i + j = 39) lie on the right edge of their row: excluded.
  EXPECT_EQ(ink(canvas.image()), 780.0);
}

TEST(RasterCanvas, NothingIsDrawnOutsideTheClipBox) {
  Canvas canvas(60, 60, white);
  canvas.clip_to({10.0, 10.0, 30.0, 50.0});
  canvas.fill_disc(30.0, 30.0, 25.0, black);
  // The disc (radius 25 about (30, 30)) reaches far beyond the box [10, 30) x [10, 50): every
  // pixel outside the box stays white, and one inside both is black.
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < 60; ++x) {
      if (x < 10 || x >= 30 || y < 10 || y >= 50) {
        ASSERT_EQ(canvas.image().at(x, y), white) << x << ", " << y;
      }
    }
  }
  EXPECT_EQ(canvas.image().at(20, 30), black);
}

TEST(RasterText, NonAsciiCharactersAreRendered) {
  TextStyle style;
  style.size_px = 20;
  // VTK 9.1 drops everything after the first non-ASCII byte through its std::string path; the
  // two extra characters must widen the text by at least one glyph each (at 20 px, > 8 px).
  const int plain = measure_text("ab", style).width;
  const int greek = measure_text("a\xCE\x94\xCF\x86" "b", style).width;  // "aΔφb"
  EXPECT_GT(greek, plain + 16);
}

TEST(RasterText, TextIsDrawnAtItsAnchor) {
  Canvas canvas(200, 60, white);
  TextStyle style;
  style.size_px = 20;
  style.horizontal = HorizontalAnchor::left;
  style.vertical = VerticalAnchor::bottom;
  draw_text(canvas, "Runout 1.0 m", 100.0, 20.0, style);
  const TextSize size = measure_text("Runout 1.0 m", style);
  // Every dark pixel lies right of and above the anchor, within the measured box (1 px slack
  // for the rounding of the anchor and of anti-aliased edges).
  int n_dark = 0;
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < 200; ++x) {
      if (canvas.image().at(x, y).r < 128) {
        ++n_dark;
        EXPECT_GE(x, 99);
        EXPECT_LE(x, 100 + size.width + 1);
        EXPECT_GE(y, 19);
        EXPECT_LE(y, 20 + size.height + 1);
      }
    }
  }
  EXPECT_GT(n_dark, 50);
}

}  // namespace
}  // namespace runout::io
