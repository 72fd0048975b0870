#pragma once
// The material points (Lagrangian): typed fields in contiguous arrays (STYLE.md habit 2).
#include <cmath>
#include <cstdint>
#include <vector>

#include "material/tensor.hpp"

namespace runout::core {

// The edges (columns) of a point's share of material at seeding: a square of its area, m.
inline Mat2 square_edges(double area) { return std::sqrt(area) * Mat2::Identity(); }

struct Points {
  std::vector<Vec2> x;             // position, m
  std::vector<Vec2> x_start;       // position at release (t = 0), for displacement
  std::vector<Vec2> v;             // velocity, m/s
  std::vector<Mat2> C;             // APIC affine velocity matrix, 1/s
  std::vector<double> J;           // volume ratio V / V0 (core/simulation.cpp, commit_new_state, says why
                                   // a point keeps it and not the product of its steps' dF)
  std::vector<double> mass;        // kg per metre of width
  std::vector<double> volume0;     // initial area, m2 (volume per metre of width)
  std::vector<Sym3> sigma;         // effective stress, Pa, tension positive
  std::vector<double> eps_p;       // equivalent plastic strain
  std::vector<double> opening;     // volumetric strain opened at the tension cut-off, not yet closed
  std::vector<std::int32_t> material;  // index into the scene's materials
  std::vector<std::int32_t> zone;      // index into the scene's zones
  std::vector<std::int32_t> id;        // the point's number: its name in every frame, although the
                                       // solver reorders the arrays for locality (0 .. n - 1; the
                                       // seeding order, then a split point's second half the next)
  std::vector<Mat2> domain;            // edges (columns) of the point's share of material, m: the
                                       // square of its area at seeding, carried by each step's
                                       // increment as a reduced basis (core/splitting.hpp)

  std::size_t size() const { return x.size(); }
  double volume(std::size_t p) const { return volume0[p] * J[p]; }
  void add(const Vec2& position, double area, double density, int material_id, int zone_id);
  // Appends a copy of point p, every field, as point size() with the next id; returns its index.
  std::size_t append_copy(std::size_t p);
  void reserve(std::size_t n);  // room for n points in every field (exactly: no growth by doubling)
};

// Calls f on every per-point field of `points` (Points or const Points), so that what is done to
// them all (reserve, copy, reorder, shrink, check) misses none when a field is added.
template <class AnyPoints, class F>
void for_each_field(AnyPoints& points, F&& f) {
  f(points.x), f(points.x_start), f(points.v), f(points.C), f(points.J), f(points.mass), f(points.volume0);
  f(points.sigma), f(points.eps_p), f(points.opening), f(points.material), f(points.zone), f(points.id);
  f(points.domain);
}

// Buffers of the points' size to reorder through without allocating (borrowed from the solver's
// workspace; they are swapped with the fields, so their contents change).
struct PermutationScratch {
  std::vector<Vec2>& vec2;
  std::vector<Mat2>& mat2;
  std::vector<Sym3>& sym3;
  std::vector<double>& real;
  std::vector<std::int32_t>& integer;
};

// Reorders every field: afterwards point k is the point order[k] was.
void permute(Points& points, const std::vector<std::int32_t>& order, const PermutationScratch& scratch);
// Frees the spare capacity left by seeding (push_back), so memory is what the points need.
void shrink_to_fit(Points& points);

}  // namespace runout::core
