// The summary figure (io/summary_figure.hpp), read back from its PNG. The scene is two
// rectangles of points whose sizes and places are known, so that where their colours appear in
// the picture can be predicted: sizes, ratios and offsets test the equal x-z scale.
#include "io/summary_figure.hpp"

#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "io/output_error.hpp"
#include "io/png_file.hpp"
#include "unit/io/temporary_folder.hpp"

namespace runout::io {
namespace {

using testing::TemporaryFolder;

constexpr double spacing = 0.05;  // m between lattice points

// Points on a lattice of the given spacing filling [x0, x1] x [z0, z1] (centres half a spacing in).
void fill_rectangle(SectionPoints& points, double x0, double x1, double z0, double z1, int material) {
  for (double x = x0 + 0.5 * spacing; x < x1; x += spacing) {
    for (double z = z0 + 0.5 * spacing; z < z1; z += spacing) {
      points.xz.insert(points.xz.end(), {x, z});
      points.material.push_back(material);
    }
  }
}

SummaryFigure two_blocks() {
  SummaryFigure figure;
  figure.title = "two blocks";
  figure.terrain_xz = {0.0, 0.0, 10.0, 0.0};
  fill_rectangle(figure.initial_points, 0.0, 2.0, 1.0, 4.0, 0);  // 2 m x 3 m, material 0
  fill_rectangle(figure.final_points, 6.0, 8.0, 1.0, 2.0, 1);    // 2 m x 1 m, material 1
  figure.material_names = {"rock", "alluvium"};
  figure.front_time = {0.0, 1.0, 2.0};
  figure.front_position = {2.0, 6.0, 8.0};
  figure.text_lines = {"runout 6.0 m"};
  figure.point_spacing = spacing;
  figure.width = 900;
  figure.height = 600;
  return figure;
}

// Where pixels of exactly one colour lie, in rows [y_begin, y_end) (counted from the bottom) and
// columns [0, x_end) (the whole width when x_end < 0).
struct Blob {
  int n = 0;
  int x_min = 1 << 30, x_max = -1, y_min = 1 << 30, y_max = -1;
  double x_sum = 0.0, y_sum = 0.0;
  int width() const { return x_max - x_min + 1; }
  int height() const { return y_max - y_min + 1; }
  double centre_x() const { return x_sum / n; }
  double centre_y() const { return y_sum / n; }
};

Blob find(const RgbImage& image, Rgb colour, int y_begin, int y_end, int x_end = -1) {
  Blob blob;
  for (int y = y_begin; y < y_end; ++y) {
    for (int x = 0; x < (x_end < 0 ? image.width() : x_end); ++x) {
      if (image.at(x, y) == colour) {
        ++blob.n;
        blob.x_min = std::min(blob.x_min, x);
        blob.x_max = std::max(blob.x_max, x);
        blob.y_min = std::min(blob.y_min, y);
        blob.y_max = std::max(blob.y_max, y);
        blob.x_sum += x;
        blob.y_sum += y;
      }
    }
  }
  return blob;
}

TEST(SummaryFigure, HasTheRequestedSize) {
  TemporaryFolder folder;
  write_summary_png(folder / "summary.png", two_blocks());
  const RgbImage image = read_png(folder / "summary.png");
  EXPECT_EQ(image.width(), 900);
  EXPECT_EQ(image.height(), 600);

  SummaryFigure default_size = two_blocks();
  default_size.width = SummaryFigure{}.width;
  default_size.height = SummaryFigure{}.height;
  write_summary_png(folder / "default.png", default_size);
  const RgbImage default_image = read_png(folder / "default.png");
  EXPECT_EQ(default_image.width(), 1200);
  EXPECT_EQ(default_image.height(), 800);
  EXPECT_EQ(folder.entries(), (std::vector<std::string>{"default.png", "summary.png"}));
}

TEST(SummaryFigure, IsNotBlank) {
  TemporaryFolder folder;
  write_summary_png(folder / "summary.png", two_blocks());
  const RgbImage image = read_png(folder / "summary.png");
  std::set<std::tuple<int, int, int>> colours;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const Rgb c = image.at(x, y);
      colours.insert({c.r, c.g, c.b});
    }
  }
  // White, black, the two deposit colours, ground, grid and frame greys, the front curve, and the
  // anti-aliased shades between them.
  EXPECT_GT(colours.size(), 20u);
  EXPECT_TRUE(colours.count({0, 0, 0}));
}

TEST(SummaryFigure, DepositsAppearWhereThePointsAreAtEqualScale) {
  TemporaryFolder folder;
  write_summary_png(folder / "summary.png", two_blocks());
  const RgbImage image = read_png(folder / "summary.png");
  // The section is the top panel: search the upper half (the legend swatches, bottom right,
  // carry the same colours and are left out).
  const Blob final_deposit = find(image, material_colour(1), image.height() / 2, image.height());
  const Blob initial_deposit = find(image, initial_material_colour(0), image.height() / 2, image.height());
  ASSERT_GT(final_deposit.n, 1000);
  ASSERT_GT(initial_deposit.n, 1000);

  // Each block paints its lattice (width - spacing) plus a dot radius of 0.7 spacing on either
  // side: (2 + 0.4 * 0.05) m by (1 + 0.4 * 0.05) m for the final block, 2.02 x 3.02 m for the
  // initial one. At about 58 px/m the bounding box of exact-colour pixels is within 2 px of that
  // on each axis (anti-aliased edge pixels are not the exact colour): 2 px of the 59 px height
  // is 3.4 %, so the ratios are checked to 5 %.
  EXPECT_NEAR(static_cast<double>(final_deposit.width()) / final_deposit.height(), 2.02 / 1.02, 0.05 * 2.02 / 1.02);
  EXPECT_NEAR(static_cast<double>(initial_deposit.width()) / initial_deposit.height(), 2.02 / 3.02,
              0.05 * 2.02 / 3.02);

  // The centres are (1, 2.5) m and (7, 1.5) m: 6 m right and 1 m down, i.e. a direction of
  // slope -1/6 in the picture if and only if x and z share one scale. Centroids of ~7000 and
  // ~20000 pixels are good to a fraction of a pixel over a 350 px offset: 0.01.
  const double dx = final_deposit.centre_x() - initial_deposit.centre_x();
  const double dy = final_deposit.centre_y() - initial_deposit.centre_y();
  EXPECT_GT(dx, 0.0);  // x grows to the right
  EXPECT_NEAR(dy / dx, -1.0 / 6.0, 0.01);
  // ... and that scale makes the 6 m offset 6 / 2.02 final-block widths long (to 5 %).
  EXPECT_NEAR(dx / final_deposit.width(), 6.0 / 2.02, 0.05 * 6.0 / 2.02);

  // Nothing of the deposit colours in the lower-left panel (the front plot).
  EXPECT_EQ(find(image, material_colour(1), 0, image.height() / 3, image.width() / 2).n, 0);
}

TEST(SummaryFigure, WithoutAGivenSpacingTheDotsAreSizedByTheLattice) {
  TemporaryFolder folder;
  SummaryFigure given = two_blocks();
  SummaryFigure estimated = two_blocks();
  estimated.point_spacing = 0.0;  // the nearest-neighbour distance of a lattice is its spacing
  write_summary_png(folder / "given.png", given);
  write_summary_png(folder / "estimated.png", estimated);
  const RgbImage image_given = read_png(folder / "given.png");
  const RgbImage image_estimated = read_png(folder / "estimated.png");
  const int top = image_given.height();
  const Blob blob_given = find(image_given, material_colour(1), top / 2, top);
  const Blob blob_estimated = find(image_estimated, material_colour(1), top / 2, top);
  // The estimate differs from 0.05 m only by the rounding of the lattice coordinates (1e-16 m),
  // so the painted blocks are the same to the pixel.
  EXPECT_EQ(blob_estimated.width(), blob_given.width());
  EXPECT_EQ(blob_estimated.height(), blob_given.height());
  EXPECT_NEAR(blob_estimated.n, blob_given.n, 0.01 * blob_given.n);
}

TEST(SummaryFigure, TheTitleIsAtTheTop) {
  TemporaryFolder folder;
  const auto dark_pixels_in_top_band = [&](const SummaryFigure& figure) {
    write_summary_png(folder / "summary.png", figure);
    const RgbImage image = read_png(folder / "summary.png");
    int n_dark = 0;
    for (int y = static_cast<int>(0.93 * image.height()); y < image.height(); ++y) {
      for (int x = 0; x < image.width(); ++x) {
        const Rgb c = image.at(x, y);
        n_dark += c.r < 60 && c.g < 60 && c.b < 60 ? 1 : 0;
      }
    }
    return n_dark;
  };
  SummaryFigure figure = two_blocks();
  EXPECT_GT(dark_pixels_in_top_band(figure), 100);
  figure.title.clear();
  EXPECT_EQ(dark_pixels_in_top_band(figure), 0);  // the band holds nothing else
}

// Dark (text) pixels in the text panel, which layout_for puts at x in [0.60, 0.975] of the width and
// y in [0.03, 0.37] of the height (from the bottom).
Blob dark_text(const RgbImage& image) {
  Blob blob;
  for (int y = static_cast<int>(0.03 * image.height()); y < static_cast<int>(0.37 * image.height()); ++y) {
    for (int x = static_cast<int>(0.60 * image.width()); x < image.width(); ++x) {
      const Rgb c = image.at(x, y);
      if (c.r < 100 && c.g < 100 && c.b < 100) {
        ++blob.n;
        blob.x_max = std::max(blob.x_max, x);
        blob.y_min = std::min(blob.y_min, y);
        blob.y_max = std::max(blob.y_max, y);
      }
    }
  }
  return blob;
}

// A line wider than the text panel (as "bounded by the domain's end (x = ..., reached at t = ...)"
// is) is broken onto further lines rather than cut at the panel's edge.
TEST(SummaryFigure, ALineWiderThanThePanelIsBrokenNotCut) {
  TemporaryFolder folder;
  SummaryFigure one_line = two_blocks();
  one_line.material_names.clear();
  write_summary_png(folder / "short.png", one_line);
  SummaryFigure long_line = one_line;
  long_line.text_lines = {"runout 6.0 m, bounded by the domain's end (x = 0.321 m, reached at t = 0.203 s), "
                          "and enough words after it to take up at least two more lines of the panel, "
                          "which is about a third of the figure's width"};
  write_summary_png(folder / "long.png", long_line);
  const Blob short_text = dark_text(read_png(folder / "short.png"));
  const Blob long_text = dark_text(read_png(folder / "long.png"));
  ASSERT_GT(short_text.n, 0);
  ASSERT_GT(long_text.n, 0);
  // The same lines but one broken in three or more: the text is taller than the short one's by two
  // line spacings (1.45 font sizes; the font is 15 px at 1200 x 800, 11 px here: 16 px), so by more
  // than 24 px with room for the glyphs' own heights. Cut at the panel's edge instead, it would be
  // as tall as the short one (measured: 49 against 47 px).
  EXPECT_GT(long_text.height(), short_text.height() + 24);
}

TEST(SummaryFigure, InconsistentInputIsRefused) {
  TemporaryFolder folder;
  const auto target = folder / "summary.png";
  SummaryFigure figure = two_blocks();
  figure.terrain_xz.push_back(1.0);
  EXPECT_THROW(write_summary_png(target, figure), OutputError);
  figure = two_blocks();
  figure.final_points.material.pop_back();
  EXPECT_THROW(write_summary_png(target, figure), OutputError);
  figure = two_blocks();
  figure.front_time.pop_back();
  EXPECT_THROW(write_summary_png(target, figure), OutputError);
  figure = two_blocks();
  figure.width = 100;
  EXPECT_THROW(write_summary_png(target, figure), OutputError);
  EXPECT_TRUE(folder.entries().empty());
}

TEST(SummaryFigure, AnEmptyRunStillGivesAFigure) {
  TemporaryFolder folder;
  SummaryFigure figure;
  figure.title = "nothing yet";
  write_summary_png(folder / "summary.png", figure);
  EXPECT_EQ(read_png(folder / "summary.png").width(), 1200);
}

}  // namespace
}  // namespace runout::io
