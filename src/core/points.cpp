#include "core/points.hpp"

#include <cmath>

#include "core/grid.hpp"

namespace runout::core {

void Points::add(const Vec2& position, double area, double density, int material_id, int zone_id) {
  id.push_back(static_cast<std::int32_t>(x.size()));
  x.push_back(position);
  x_start.push_back(position);
  v.push_back(Vec2::Zero());
  C.push_back(Mat2::Zero());
  J.push_back(1.0);
  mass.push_back(density * area);
  volume0.push_back(area);
  sigma.push_back(Sym3{});
  eps_p.push_back(0.0);
  opening.push_back(0.0);
  material.push_back(material_id);
  zone.push_back(zone_id);
  const double side = std::sqrt(area);
  domain.push_back(side * Mat2::Identity());
}

std::size_t Points::append_copy(std::size_t p) {
  const std::size_t copy = x.size();
  id.push_back(static_cast<std::int32_t>(copy));
  x.push_back(x[p]);
  x_start.push_back(x_start[p]);
  v.push_back(v[p]);
  C.push_back(C[p]);
  J.push_back(J[p]);
  mass.push_back(mass[p]);
  volume0.push_back(volume0[p]);
  sigma.push_back(sigma[p]);
  eps_p.push_back(eps_p[p]);
  opening.push_back(opening[p]);
  material.push_back(material[p]);
  zone.push_back(zone[p]);
  domain.push_back(domain[p]);
  return copy;
}

void Points::reserve(std::size_t n) {
  x.reserve(n);
  x_start.reserve(n);
  v.reserve(n);
  C.reserve(n);
  J.reserve(n);
  mass.reserve(n);
  volume0.reserve(n);
  sigma.reserve(n);
  eps_p.reserve(n);
  opening.reserve(n);
  material.reserve(n);
  zone.reserve(n);
  id.reserve(n);
  domain.reserve(n);
}

namespace {

template <class T>
void permute_field(std::vector<T>& field, const std::vector<std::int32_t>& order, std::vector<T>& scratch) {
  const auto n = static_cast<std::int64_t>(field.size());
#pragma omp parallel for schedule(static) if (worth_parallel(field.size()))
  for (std::int64_t k = 0; k < n; ++k) scratch[k] = field[order[k]];
  field.swap(scratch);
}

}  // namespace

void permute(Points& points, const std::vector<std::int32_t>& order, const PermutationScratch& scratch) {
  permute_field(points.x, order, scratch.vec2);
  permute_field(points.x_start, order, scratch.vec2);
  permute_field(points.v, order, scratch.vec2);
  permute_field(points.C, order, scratch.mat2);
  permute_field(points.J, order, scratch.real);
  permute_field(points.mass, order, scratch.real);
  permute_field(points.volume0, order, scratch.real);
  permute_field(points.sigma, order, scratch.sym3);
  permute_field(points.eps_p, order, scratch.real);
  permute_field(points.opening, order, scratch.real);
  permute_field(points.material, order, scratch.integer);
  permute_field(points.zone, order, scratch.integer);
  permute_field(points.id, order, scratch.integer);
  permute_field(points.domain, order, scratch.mat2);
}

void shrink_to_fit(Points& points) {
  points.x.shrink_to_fit();
  points.x_start.shrink_to_fit();
  points.v.shrink_to_fit();
  points.C.shrink_to_fit();
  points.J.shrink_to_fit();
  points.mass.shrink_to_fit();
  points.volume0.shrink_to_fit();
  points.sigma.shrink_to_fit();
  points.eps_p.shrink_to_fit();
  points.opening.shrink_to_fit();
  points.material.shrink_to_fit();
  points.zone.shrink_to_fit();
  points.id.shrink_to_fit();
  points.domain.shrink_to_fit();
}

}  // namespace runout::core
