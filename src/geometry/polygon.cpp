#include "geometry/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>

namespace runout::geometry {
namespace {

double cross(const Point2& a, const Point2& b) { return a.x() * b.y() - a.y() * b.x(); }

// > 0 when c lies to the left of the directed line a -> b.
double orientation(const Point2& a, const Point2& b, const Point2& c) { return cross(b - a, c - a); }

std::string format_point(const Point2& p) {
  std::ostringstream text;
  text.precision(10);
  text << "(" << p.x() << ", " << p.y() << ")";
  return text.str();
}

// p on the closed segment a-b, given that a, b, p are collinear.
bool within_segment_box(const Point2& a, const Point2& b, const Point2& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

bool on_segment(const Point2& a, const Point2& b, const Point2& p) {
  return orientation(a, b, p) == 0.0 && within_segment_box(a, b, p);
}

// The closed segments a-b and c-d share at least one point.
bool segments_touch(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
  const double o1 = orientation(a, b, c);
  const double o2 = orientation(a, b, d);
  const double o3 = orientation(c, d, a);
  const double o4 = orientation(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) {
    return true;
  }
  return (o1 == 0.0 && within_segment_box(a, b, c)) || (o2 == 0.0 && within_segment_box(a, b, d)) ||
         (o3 == 0.0 && within_segment_box(c, d, a)) || (o4 == 0.0 && within_segment_box(c, d, b));
}

// Edges a-b and b-c meet at b; they overlap beyond b when the path folds straight back. Straight
// within rounding: a vertex given in decimals (1.23333333333333 for 1 + 0.7 / 3) lies a few ulps
// off the line it folds back along, a spike of no width that the exact test let through.
bool adjacent_edges_overlap(const Point2& a, const Point2& b, const Point2& c) {
  const Point2 back = a - b;
  const Point2 on = c - b;
  return std::abs(cross(back, on)) <= 1e-12 * back.norm() * on.norm() && back.dot(on) > 0.0;
}

std::string edge_name(std::size_t edge, std::size_t n_vertices) {
  return "edge " + std::to_string(edge + 1) + " (vertex " + std::to_string(edge + 1) + " -> " +
         std::to_string((edge + 1) % n_vertices + 1) + ")";
}

// Twice the signed area and the first moments, taken about the first vertex so that far-off
// coordinates (z ~ 600 m with metre-sized cells) do not cancel digits away.
struct ShoelaceSums {
  double twice_area = 0.0;
  Point2 moment = Point2::Zero();
};

ShoelaceSums shoelace(const std::vector<Point2>& vertices) {
  ShoelaceSums sums;
  if (vertices.empty()) return sums;
  const Point2 origin = vertices.front();
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Point2 p = vertices[i] - origin;
    const Point2 q = vertices[(i + 1) % vertices.size()] - origin;
    const double c = cross(p, q);
    sums.twice_area += c;
    sums.moment += (p + q) * c;
  }
  return sums;
}

Point2 left_normal(const Point2& a, const Point2& b) {
  const Point2 direction = (b - a).normalized();
  return {-direction.y(), direction.x()};
}

}  // namespace

Polygon make_polygon(std::vector<Point2> vertices) {
  Polygon polygon{std::move(vertices)};
  validate(polygon);
  if (signed_area(polygon) < 0.0) std::reverse(polygon.vertices.begin(), polygon.vertices.end());
  return polygon;
}

void validate(const Polygon& polygon) {
  const auto& v = polygon.vertices;
  const std::size_t n = v.size();
  if (n < 3) {
    throw GeometryError("polygon has " + std::to_string(n) + " vertices; at least 3 are needed");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!v[i].allFinite()) {
      throw GeometryError("polygon vertex " + std::to_string(i + 1) + " has a non-finite coordinate");
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (v[i] == v[(i + 1) % n]) {
      throw GeometryError("polygon vertex " + std::to_string((i + 1) % n + 1) + " repeats vertex " +
                          std::to_string(i + 1) + " at " + format_point(v[i]) + " (zero-length edge)");
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& a = v[i];
    const Point2& b = v[(i + 1) % n];
    for (std::size_t j = i + 1; j < n; ++j) {
      const Point2& c = v[j];
      const Point2& d = v[(j + 1) % n];
      const bool j_follows_i = j == i + 1;
      const bool i_follows_j = i == 0 && j == n - 1;
      bool faulty = false;
      if (j_follows_i) {
        faulty = adjacent_edges_overlap(a, b, d);
      } else if (i_follows_j) {
        faulty = adjacent_edges_overlap(c, a, b);
      } else {
        faulty = segments_touch(a, b, c, d);
      }
      if (faulty) {
        throw GeometryError("polygon is self-intersecting: " + edge_name(i, n) + " from " + format_point(a) +
                            " to " + format_point(b) + " meets " + edge_name(j, n) + " from " +
                            format_point(c) + " to " + format_point(d));
      }
    }
  }
  const BoundingBox box = bounding_box(polygon);
  const double diagonal = (box.max - box.min).norm();
  // With no self-intersection only collinear vertices can give a zero area; this is the safety net.
  if (!(std::abs(signed_area(polygon)) > 1e-12 * diagonal * diagonal)) {
    throw GeometryError("polygon has zero area (its vertices are collinear)");
  }
}

double signed_area(const Polygon& polygon) { return 0.5 * shoelace(polygon.vertices).twice_area; }

double area(const Polygon& polygon) { return std::abs(signed_area(polygon)); }

double perimeter(const Polygon& polygon) {
  const auto& v = polygon.vertices;
  double sum = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) sum += (v[(i + 1) % v.size()] - v[i]).norm();
  return sum;
}

Point2 centroid(const Polygon& polygon) {
  const ShoelaceSums sums = shoelace(polygon.vertices);
  if (sums.twice_area == 0.0) throw GeometryError("centroid of a polygon with zero area");
  // C = (1 / 6A) sum (p_i + p_{i+1}) cross(p_i, p_{i+1}), with 2A = twice_area.
  return polygon.vertices.front() + sums.moment / (3.0 * sums.twice_area);
}

BoundingBox bounding_box(const Polygon& polygon) {
  if (polygon.vertices.empty()) throw GeometryError("bounding box of a polygon without vertices");
  BoundingBox box{polygon.vertices.front(), polygon.vertices.front()};
  for (const Point2& p : polygon.vertices) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

bool contains(const Polygon& polygon, const Point2& point) {
  const auto& v = polygon.vertices;
  const std::size_t n = v.size();
  bool inside = false;
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& a = v[i];
    const Point2& b = v[(i + 1) % n];
    if (on_segment(a, b, point)) return true;
    // Crossing number: count edges that straddle the horizontal through the point to its right.
    if ((a.y() > point.y()) != (b.y() > point.y())) {
      const double x_crossing = a.x() + (point.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (point.x() < x_crossing) inside = !inside;
    }
  }
  return inside;
}

void validate(const Polyline& polyline) {
  const auto& p = polyline.points;
  if (p.size() < 2) {
    throw GeometryError("polyline has " + std::to_string(p.size()) + " points; at least 2 are needed");
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p[i].allFinite()) {
      throw GeometryError("polyline point " + std::to_string(i + 1) + " has a non-finite coordinate");
    }
    if (i > 0 && p[i] == p[i - 1]) {
      throw GeometryError("polyline point " + std::to_string(i + 1) + " repeats point " + std::to_string(i) +
                          " at " + format_point(p[i]));
    }
  }
}

double length(const Polyline& polyline) {
  double sum = 0.0;
  for (std::size_t i = 1; i < polyline.points.size(); ++i) {
    sum += (polyline.points[i] - polyline.points[i - 1]).norm();
  }
  return sum;
}

PolylineDistance signed_distance(const Polyline& polyline, const Point2& point) {
  const auto& p = polyline.points;
  if (p.size() < 2) throw GeometryError("signed distance to a polyline with fewer than 2 points");

  std::size_t nearest = 0;
  double nearest_t = 0.0;
  double nearest_squared = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const Point2 direction = p[i + 1] - p[i];
    const double length_squared = direction.squaredNorm();
    if (length_squared == 0.0) continue;
    const double t = std::clamp((point - p[i]).dot(direction) / length_squared, 0.0, 1.0);
    const double squared = (point - (p[i] + t * direction)).squaredNorm();
    if (squared < nearest_squared) {
      nearest_squared = squared;
      nearest = i;
      nearest_t = t;
    }
  }

  PolylineDistance result;
  result.segment = nearest;
  result.closest_point = p[nearest] + nearest_t * (p[nearest + 1] - p[nearest]);
  result.normal = left_normal(p[nearest], p[nearest + 1]);
  double side = (point - p[nearest]).dot(result.normal);  // extended segment line at the ends

  const bool at_vertex = nearest_t == 0.0 || nearest_t == 1.0;
  const std::size_t vertex = nearest_t == 0.0 ? nearest : nearest + 1;
  if (at_vertex && vertex > 0 && vertex + 1 < p.size()) {
    const Point2 before = left_normal(p[vertex - 1], p[vertex]);
    const Point2 after = left_normal(p[vertex], p[vertex + 1]);
    const Point2 pseudo_normal = before + after;
    const Point2 offset = point - p[vertex];
    if (pseudo_normal.squaredNorm() > 1e-24) side = offset.dot(pseudo_normal);
    const double sign = side >= 0.0 ? 1.0 : -1.0;
    const bool after_fits_better = sign * offset.dot(after) > sign * offset.dot(before);
    result.segment = after_fits_better ? vertex : vertex - 1;
    result.normal = after_fits_better ? after : before;
  }
  const double distance = std::sqrt(nearest_squared);
  result.distance = side >= 0.0 ? distance : -distance;
  return result;
}

bool is_x_monotone(const Polyline& polyline) {
  const auto& p = polyline.points;
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (!(p[i].x() > p[i - 1].x())) return false;
  }
  return true;
}

double elevation_at(const Polyline& profile, double x) {
  const auto& p = profile.points;
  if (p.size() < 2) throw GeometryError("elevation on a profile with fewer than 2 points");
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (!(p[i].x() > p[i - 1].x())) {
      std::ostringstream text;
      text << "elevation z(x) needs a profile with strictly increasing x; point " << i + 1
           << " has x = " << p[i].x() << " after x = " << p[i - 1].x() << " at point " << i;
      throw GeometryError(text.str());
    }
  }
  if (!(x >= p.front().x() && x <= p.back().x())) {
    std::ostringstream text;
    text << "x = " << x << " m lies outside the profile, which spans [" << p.front().x() << ", "
         << p.back().x() << "] m";
    throw GeometryError(text.str());
  }
  const auto upper =
      std::upper_bound(p.begin(), p.end(), x, [](double value, const Point2& q) { return value < q.x(); });
  if (upper == p.end()) return p.back().y();
  const Point2& b = *upper;
  const Point2& a = *std::prev(upper);
  const double t = (x - a.x()) / (b.x() - a.x());
  return a.y() + t * (b.y() - a.y());
}

}  // namespace runout::geometry
