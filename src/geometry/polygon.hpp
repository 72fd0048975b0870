#pragma once
// Plane geometry of a section: polygons (the zones a site fills with material) and polylines (the
// terrain). Coordinates (x, z) in metres: x horizontal along the section, z vertical, up.
#include <Eigen/Core>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace runout::geometry {

using Point2 = Eigen::Vector2d;  // (x, z)

// Invalid geometry (too few vertices, self-intersection, zero area, a point outside a profile).
// The message says which vertex or segment is at fault.
class GeometryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct BoundingBox {
  Point2 min;
  Point2 max;
};

// A simple polygon, closed implicitly (the last vertex connects to the first). make_polygon
// accepts either orientation and stores the vertices counter-clockwise.
struct Polygon {
  std::vector<Point2> vertices;
};

// Validates (see validate) and returns the polygon with its vertices counter-clockwise.
Polygon make_polygon(std::vector<Point2> vertices);

// Throws GeometryError unless the polygon has >= 3 vertices, finite coordinates, no repeated
// consecutive vertex, no two edges that touch or cross (other than neighbours at their shared
// vertex) and a non-zero area. Either orientation passes. O(n^2) in the number of vertices.
void validate(const Polygon& polygon);

// Shoelace formula; > 0 for counter-clockwise vertices.
double signed_area(const Polygon& polygon);
double area(const Polygon& polygon);
double perimeter(const Polygon& polygon);
// Centre of area (first moments of the shoelace triangles); either orientation.
Point2 centroid(const Polygon& polygon);
BoundingBox bounding_box(const Polygon& polygon);

// True for points inside the polygon or exactly on its boundary (the closed set); crossing-number
// rule inside, exact on-segment test for the boundary.
bool contains(const Polygon& polygon, const Point2& point);

// An open polyline. A terrain profile is ordered by increasing x, so that its left side, where
// signed distances are positive, is above the ground.
struct Polyline {
  std::vector<Point2> points;
};

// Throws GeometryError unless the polyline has >= 2 points, finite coordinates and no
// zero-length segment.
void validate(const Polyline& polyline);

double length(const Polyline& polyline);

struct PolylineDistance {
  // Distance to the nearest point of the polyline, positive on the left of the direction of
  // travel (above a terrain ordered by increasing x), negative on the right.
  double distance = 0.0;
  Point2 closest_point = Point2::Zero();
  // Unit normal of the nearest segment pointing to its left (out of the ground, for terrain).
  Point2 normal = Point2::Zero();
  std::size_t segment = 0;  // the nearest segment runs from points[segment] to points[segment + 1]
};

// Nearest point, signed distance and normal. Where the nearest point is an interior vertex the
// sign comes from the vertex's pseudo-normal (sum of the two segment normals), which is right on
// both sides of sharp peaks and valleys (Baerentzen and Aanaes 2005); the reported segment is
// then the one of the two whose normal points most nearly at the query point. Beyond the ends
// the end segments count as extended. O(n) in the number of points.
PolylineDistance signed_distance(const Polyline& polyline, const Point2& point);

// True when x increases strictly from point to point (a profile z(x)).
bool is_x_monotone(const Polyline& polyline);

// Elevation z(x) by linear interpolation between the points of a profile ordered by strictly
// increasing x. Throws GeometryError for other polylines and for x outside [x_first, x_last].
double elevation_at(const Polyline& profile, double x);

}  // namespace runout::geometry
