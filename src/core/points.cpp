#include "core/points.hpp"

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
  domain.push_back(square_edges(area));
}

std::size_t Points::append_copy(std::size_t p) {
  const std::size_t copy = x.size();
  for_each_field(*this, [p](auto& field) { field.push_back(field[p]); });
  id.back() = static_cast<std::int32_t>(copy);
  return copy;
}

void Points::reserve(std::size_t n) {
  for_each_field(*this, [n](auto& field) { field.reserve(n); });
}

namespace {

template <class T>
void permute_field(std::vector<T>& field, const std::vector<std::int32_t>& order, std::vector<T>& scratch) {
  const auto n = static_cast<std::int64_t>(field.size());
#pragma omp parallel for schedule(static) if (worth_parallel(field.size()))
  for (std::int64_t k = 0; k < n; ++k) scratch[k] = field[order[k]];
  field.swap(scratch);
}

// The scratch buffer of a field's element type.
std::vector<Vec2>& scratch_for(const PermutationScratch& scratch, const std::vector<Vec2>&) { return scratch.vec2; }
std::vector<Mat2>& scratch_for(const PermutationScratch& scratch, const std::vector<Mat2>&) { return scratch.mat2; }
std::vector<Sym3>& scratch_for(const PermutationScratch& scratch, const std::vector<Sym3>&) { return scratch.sym3; }
std::vector<double>& scratch_for(const PermutationScratch& scratch, const std::vector<double>&) { return scratch.real; }
std::vector<std::int32_t>& scratch_for(const PermutationScratch& scratch, const std::vector<std::int32_t>&) {
  return scratch.integer;
}

}  // namespace

void permute(Points& points, const std::vector<std::int32_t>& order, const PermutationScratch& scratch) {
  for_each_field(points, [&](auto& field) { permute_field(field, order, scratch_for(scratch, field)); });
}

void shrink_to_fit(Points& points) {
  for_each_field(points, [](auto& field) { field.shrink_to_fit(); });
}

}  // namespace runout::core
