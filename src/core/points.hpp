#pragma once
// The material points (Lagrangian): typed fields in contiguous arrays (STYLE.md habit 2).
#include <cstdint>
#include <vector>

#include <Eigen/LU>  // determinant

#include "material/tensor.hpp"

namespace runout::core {

struct Points {
  std::vector<Vec2> x;             // position, m
  std::vector<Vec2> x_start;       // position at release (t = 0), for displacement
  std::vector<Vec2> v;             // velocity, m/s
  std::vector<Mat2> C;             // APIC affine velocity matrix, 1/s
  std::vector<Mat2> F;             // deformation gradient (with F-bar applied)
  std::vector<double> mass;        // kg per metre of width
  std::vector<double> volume0;     // initial area, m2 (volume per metre of width)
  std::vector<Sym3> sigma;         // effective stress, Pa, tension positive
  std::vector<double> eps_p;       // equivalent plastic strain
  std::vector<std::int32_t> material;  // index into the scene's materials
  std::vector<std::int32_t> zone;      // index into the scene's zones

  std::size_t size() const { return x.size(); }
  double volume(std::size_t p) const { return volume0[p] * F[p].determinant(); }
  void add(const Vec2& position, double area, double density, int material_id, int zone_id);
};

}  // namespace runout::core
