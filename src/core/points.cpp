#include "core/points.hpp"

namespace runout::core {

void Points::add(const Vec2& position, double area, double density, int material_id, int zone_id) {
  x.push_back(position);
  x_start.push_back(position);
  v.push_back(Vec2::Zero());
  C.push_back(Mat2::Zero());
  F.push_back(Mat2::Identity());
  mass.push_back(density * area);
  volume0.push_back(area);
  sigma.push_back(Sym3{});
  eps_p.push_back(0.0);
  material.push_back(material_id);
  zone.push_back(zone_id);
}

}  // namespace runout::core
