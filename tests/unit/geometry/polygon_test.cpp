// Polygons: area, centroid, containment and validation against hand values.
#include "geometry/polygon.hpp"

#include <gtest/gtest.h>

#include <string>

namespace runout::geometry {
namespace {

// The Arvel slide mass as drawn (clockwise): (0,615) (40,615) (50,486) (35,495).
Polygon arvel_slide_mass() { return Polygon{{{0, 615}, {40, 615}, {50, 486}, {35, 495}}}; }

// Shoelace by hand, sum of x_i z_{i+1} - x_{i+1} z_i over the edges:
//   0*615 - 40*615 = -24600;  40*486 - 50*615 = -11310;  50*495 - 35*486 = 7740;  35*615 - 0*495 = 21525
//   sum = -6645, so the signed area is -3322.5 m2 (clockwise).
constexpr double arvel_area = 3322.5;

TEST(Polygon, ArvelSignedAreaIsNegativeAsDrawnClockwise) {
  // Round-off on products of ~3e4 is ~1e-11; 1e-9 is far above it and far below any real error.
  EXPECT_NEAR(signed_area(arvel_slide_mass()), -arvel_area, 1e-9);
  EXPECT_NEAR(area(arvel_slide_mass()), arvel_area, 1e-9);
}

TEST(Polygon, MakePolygonNormalisesToCounterClockwise) {
  const Polygon ccw = make_polygon(arvel_slide_mass().vertices);
  EXPECT_NEAR(signed_area(ccw), arvel_area, 1e-9);
  ASSERT_EQ(ccw.vertices.size(), 4u);
  // Reversal keeps the same vertex set: (35,495) comes first after reversing the list.
  EXPECT_EQ(ccw.vertices.front(), Point2(35, 495));
  EXPECT_NEAR(signed_area(make_polygon(ccw.vertices)), arvel_area, 1e-9);  // already CCW: unchanged
}

TEST(Polygon, ArvelCentroidMatchesTriangleDecomposition) {
  // Independent reference: split along the diagonal (0,615)-(50,486).
  //   T1 = (0,615) (40,615) (50,486): area |40*(-129) - 0*50| / 2 = 2580, centroid (30, 572)
  //   T2 = (0,615) (50,486) (35,495): area |50*(-120) - (-129)*35| / 2 = 742.5,
  //        centroid (85/3, 532)
  //   centroid = (2580 * (30, 572) + 742.5 * (85/3, 532)) / 3322.5
  const double cx = (2580.0 * 30.0 + 742.5 * 85.0 / 3.0) / 3322.5;
  const double cz = (2580.0 * 572.0 + 742.5 * 532.0) / 3322.5;
  const Point2 c = centroid(arvel_slide_mass());
  // Coordinates ~600 m computed about the first vertex: error ~1e-13; 1e-9 m is a safe bound.
  EXPECT_NEAR(c.x(), cx, 1e-9);  // 29.62754...
  EXPECT_NEAR(c.y(), cz, 1e-9);  // 563.06095...
  const Point2 c_ccw = centroid(make_polygon(arvel_slide_mass().vertices));
  EXPECT_NEAR(c_ccw.x(), cx, 1e-9);
  EXPECT_NEAR(c_ccw.y(), cz, 1e-9);
}

TEST(Polygon, LShapeAreaCentroidAndPerimeterByRectangles) {
  // L = [0,10]x[0,3] plus [0,3]x[3,8]: areas 30 and 15, centroids (5,1.5) and (1.5,5.5).
  const Polygon l_shape = make_polygon({{0, 0}, {10, 0}, {10, 3}, {3, 3}, {3, 8}, {0, 8}});
  EXPECT_NEAR(area(l_shape), 45.0, 1e-12);
  const Point2 c = centroid(l_shape);
  EXPECT_NEAR(c.x(), (30.0 * 5.0 + 15.0 * 1.5) / 45.0, 1e-12);
  EXPECT_NEAR(c.y(), (30.0 * 1.5 + 15.0 * 5.5) / 45.0, 1e-12);
  EXPECT_NEAR(perimeter(l_shape), 10 + 3 + 7 + 5 + 3 + 8, 1e-12);
  const BoundingBox box = bounding_box(l_shape);
  EXPECT_EQ(box.min, Point2(0, 0));
  EXPECT_EQ(box.max, Point2(10, 8));
}

TEST(Polygon, ContainsInsideOutsideNotchAndBoundary) {
  const Polygon l_shape = make_polygon({{0, 0}, {10, 0}, {10, 3}, {3, 3}, {3, 8}, {0, 8}});
  EXPECT_TRUE(contains(l_shape, {1, 1}));
  EXPECT_TRUE(contains(l_shape, {9.9, 2.9}));
  EXPECT_TRUE(contains(l_shape, {1, 7.9}));
  EXPECT_FALSE(contains(l_shape, {5, 5}));  // in the notch
  EXPECT_FALSE(contains(l_shape, {-0.1, 1}));
  EXPECT_FALSE(contains(l_shape, {11, 1}));
  EXPECT_FALSE(contains(l_shape, {1, 8.1}));
  EXPECT_TRUE(contains(l_shape, {0, 4}));  // on an edge: boundary belongs
  EXPECT_TRUE(contains(l_shape, {3, 3}));  // the reflex vertex
  EXPECT_TRUE(contains(l_shape, {6, 3}));  // on the notch's floor
  // Along the horizontal through a vertex (the crossing-number rule's delicate case).
  EXPECT_TRUE(contains(l_shape, {2, 3}));
  EXPECT_FALSE(contains(l_shape, {11, 3}));
  EXPECT_FALSE(contains(l_shape, {-1, 8}));

  const Polygon arvel = arvel_slide_mass();
  EXPECT_TRUE(contains(arvel, {30, 600}));
  EXPECT_TRUE(contains(arvel, {44, 500}));  // right edge at z = 500 is x = 50 - 10*14/129 = 48.9
  EXPECT_FALSE(contains(arvel, {49.5, 500}));
  EXPECT_FALSE(contains(arvel, {35, 490}));  // below the toe (35,495)-(50,486)
}

void expect_invalid(const std::vector<Point2>& vertices, const std::string& fragment) {
  try {
    validate(Polygon{vertices});
    ADD_FAILURE() << "expected GeometryError containing '" << fragment << "'";
  } catch (const GeometryError& error) {
    EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos) << error.what();
  }
}

TEST(Polygon, ValidationNamesTheFault) {
  expect_invalid({{0, 0}, {1, 0}}, "at least 3");
  expect_invalid({{0, 0}, {1, 1}, {1, 0}, {0, 1}}, "self-intersecting");           // bow tie
  expect_invalid({{0, 0}, {2, 0}, {2, 2}, {1, -1}, {0, 2}}, "self-intersecting");  // edge through the base
  expect_invalid({{0, 0}, {2, 0}, {2, 2}, {2, 1}, {0, 2}}, "self-intersecting");   // folds back along x = 2
  expect_invalid({{0, 0}, {4, 0}, {4, 4}, {2, 0}, {0, 4}}, "self-intersecting");  // touches the base at (2,0)
  expect_invalid({{0, 0}, {1, 0}, {2, 0}}, "self-intersecting");                  // collinear: folds back
  // A spike of no width as a user types it: up the line of slope 7/3 from (0.4, 1.23333333333333),
  // 14 digits of 1 + 0.7 / 3, which lies 1e-15 off the line, and back down it to (0.3, 1). The exact
  // tests accepted it (the rounding puts the folded edges on no common point).
  expect_invalid({{0, 0}, {1, 0}, {1, 1}, {0.4, 1.23333333333333}, {0.6, 1.7}, {0.3, 1}, {0, 1}}, "self-intersecting");
  // A real spike, 1e-3 wide at its base, stays a polygon.
  EXPECT_NO_THROW(validate(Polygon{{{0, 0}, {1, 0}, {1, 1}, {0.301, 1}, {0.6, 1.7}, {0.3, 1}, {0, 1}}}));
  expect_invalid({{0, 0}, {1, 0}, {1, 0}, {0, 1}}, "repeats vertex 2");
  expect_invalid({{0, 0}, {1, 0}, {0, std::nan("")}}, "non-finite");
  EXPECT_NO_THROW(validate(arvel_slide_mass()));
  EXPECT_THROW(make_polygon({{0, 0}, {1, 1}, {1, 0}, {0, 1}}), GeometryError);
}

}  // namespace
}  // namespace runout::geometry
