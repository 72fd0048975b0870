// Polylines: length, signed distance with normals, elevation z(x), against hand values.
#include <gtest/gtest.h>

#include <cmath>

#include "geometry/polygon.hpp"

namespace runout::geometry {
namespace {

// Flat for 10 m, then a 45-degree slope up to (20, 10).
Polyline flat_then_slope() { return Polyline{{{0, 0}, {10, 0}, {20, 10}}}; }

const double sqrt2 = std::sqrt(2.0);
// Distances here are sums and products of O(10) numbers: round-off ~1e-15; 1e-12 leaves margin.
constexpr double tolerance = 1e-12;

TEST(Polyline, LengthIsTheSumOfSegments) {
  EXPECT_NEAR(length(flat_then_slope()), 10.0 + 10.0 * sqrt2, tolerance);
}

TEST(Polyline, SignedDistanceAboveAndBelowTheFlat) {
  const PolylineDistance above = signed_distance(flat_then_slope(), {5, 3});
  EXPECT_NEAR(above.distance, 3.0, tolerance);
  EXPECT_EQ(above.segment, 0u);
  EXPECT_NEAR(above.normal.x(), 0.0, tolerance);
  EXPECT_NEAR(above.normal.y(), 1.0, tolerance);  // outward = up for a profile along +x
  EXPECT_NEAR(above.closest_point.x(), 5.0, tolerance);
  EXPECT_NEAR(above.closest_point.y(), 0.0, tolerance);

  EXPECT_NEAR(signed_distance(flat_then_slope(), {5, -2}).distance, -2.0, tolerance);
}

TEST(Polyline, SignedDistanceInsideTheSlopeIsToTheSlope) {
  // (15, 0) lies under the slope: to the slope's line through (10,0) with normal (-1,1)/sqrt2 the
  // signed distance is (5,0).(-1,1)/sqrt2 = -5/sqrt2 = -3.54, nearer than the flat's end (5 m).
  const PolylineDistance d = signed_distance(flat_then_slope(), {15, 0});
  EXPECT_NEAR(d.distance, -5.0 / sqrt2, tolerance);
  EXPECT_EQ(d.segment, 1u);
  EXPECT_NEAR(d.normal.x(), -1.0 / sqrt2, tolerance);
  EXPECT_NEAR(d.normal.y(), 1.0 / sqrt2, tolerance);
  EXPECT_NEAR(d.closest_point.x(), 12.5, tolerance);  // (10,0) + 2.5 (1,1)
  EXPECT_NEAR(d.closest_point.y(), 2.5, tolerance);
}

TEST(Polyline, SignedDistanceBeyondTheEndsUsesTheEndPoints) {
  // Left of (0,0) and up: nearest is the end point, distance sqrt(4 + 1), above the flat's line.
  EXPECT_NEAR(signed_distance(flat_then_slope(), {-2, 1}).distance, std::sqrt(5.0), tolerance);
  EXPECT_NEAR(signed_distance(flat_then_slope(), {-2, -1}).distance, -std::sqrt(5.0), tolerance);
  // Beyond (20,10): nearest is the end point, (22,11) - (20,10) = (2,1), and (2,1).(-1,1)/sqrt2 < 0
  // puts it below the extended slope line, so the distance is negative.
  EXPECT_NEAR(signed_distance(flat_then_slope(), {22, 11}).distance, -std::sqrt(5.0), tolerance);
}

TEST(Polyline, SharpPeakSignComesFromThePseudoNormal) {
  // A needle peak (0,0) (1,10) (2,0). The query (1.9, 10.2) is nearest to the apex (1,10), at
  // distance sqrt(0.81 + 0.04); it is outside (above) the ground, although it lies on the right
  // of the first segment's line: (0.9,0.2).(-10,1)/sqrt(101) < 0. The pseudo-normal decides.
  const Polyline peak{{{0, 0}, {1, 10}, {2, 0}}};
  const PolylineDistance d = signed_distance(peak, {1.9, 10.2});
  EXPECT_NEAR(d.distance, std::sqrt(0.85), tolerance);
  EXPECT_NEAR(d.closest_point.x(), 1.0, tolerance);
  EXPECT_NEAR(d.closest_point.y(), 10.0, tolerance);
  // The reported normal is the second segment's, (10, 1)/sqrt(101), the one facing the point.
  EXPECT_EQ(d.segment, 1u);
  EXPECT_NEAR(d.normal.x(), 10.0 / std::sqrt(101.0), tolerance);
  EXPECT_NEAR(d.normal.y(), 1.0 / std::sqrt(101.0), tolerance);
  // Mirror image below the apex inside the needle: (1, 9.5) is 0.5 below the apex, inside.
  EXPECT_LT(signed_distance(peak, {1, 9.5}).distance, 0.0);
}

TEST(Polyline, ValleyBottomBelowIsNegative) {
  // V-shaped valley (0,10) (10,0) (20,10); (10,-3) is 3 m straight below its bottom vertex.
  const Polyline valley{{{0, 10}, {10, 0}, {20, 10}}};
  EXPECT_NEAR(signed_distance(valley, {10, -3}).distance, -3.0, tolerance);
  // (10, 2): 2 m above the vertex; nearest are the two flanks at 2 / sqrt2 each.
  EXPECT_NEAR(signed_distance(valley, {10, 2}).distance, 2.0 / sqrt2, tolerance);
}

TEST(Polyline, ElevationByLinearInterpolation) {
  const Polyline profile = flat_then_slope();
  EXPECT_TRUE(is_x_monotone(profile));
  EXPECT_NEAR(elevation_at(profile, 0.0), 0.0, tolerance);
  EXPECT_NEAR(elevation_at(profile, 7.0), 0.0, tolerance);
  EXPECT_NEAR(elevation_at(profile, 10.0), 0.0, tolerance);
  EXPECT_NEAR(elevation_at(profile, 13.25), 3.25, tolerance);  // slope 1 from (10,0)
  EXPECT_NEAR(elevation_at(profile, 20.0), 10.0, tolerance);
  const Polyline uneven{{{-5, 100}, {-1, 92}, {3, 93}}};
  EXPECT_NEAR(elevation_at(uneven, -2.0), 100.0 - 8.0 * 3.0 / 4.0, tolerance);  // 94
  EXPECT_NEAR(elevation_at(uneven, 1.0), 92.0 + 0.5, tolerance);
}

TEST(Polyline, ElevationRefusesOutOfRangeAndNonMonotone) {
  EXPECT_THROW(elevation_at(flat_then_slope(), -0.1), GeometryError);
  EXPECT_THROW(elevation_at(flat_then_slope(), 20.1), GeometryError);
  const Polyline overhang{{{0, 0}, {5, 1}, {4, 2}, {8, 3}}};
  EXPECT_FALSE(is_x_monotone(overhang));
  try {
    elevation_at(overhang, 1.0);
    ADD_FAILURE() << "expected GeometryError";
  } catch (const GeometryError& error) {
    EXPECT_NE(std::string(error.what()).find("point 3"), std::string::npos) << error.what();
  }
}

TEST(Polyline, ValidationRejectsShortAndRepeated) {
  EXPECT_THROW(validate(Polyline{{{0, 0}}}), GeometryError);
  EXPECT_THROW(validate(Polyline{{{0, 0}, {1, 1}, {1, 1}}}), GeometryError);
  EXPECT_NO_THROW(validate(flat_then_slope()));
}

}  // namespace
}  // namespace runout::geometry
