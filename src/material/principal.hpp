#pragma once
// Principal stresses of a plane-strain tensor in closed form.
//
// xy = yz = 0, so yy is already principal; the in-plane 2x2 block has the eigenvalues
// m +- r with m = (xx + zz) / 2, r = sqrt(((xx - zz) / 2)^2 + xz^2). The three values are then
// sorted. An isotropic return mapping changes the eigenvalues and keeps the eigenvectors, so the
// tensor is rebuilt from new values by scaling the in-plane deviator (compose below) without
// ever forming an angle.
#include "material/tensor.hpp"

#include <array>
#include <cmath>

namespace runout {

struct PrincipalDecomposition {
  std::array<double, 3> values{};  // sigma_1 >= sigma_2 >= sigma_3
  int out_of_plane_index = 2;      // position of yy among the sorted values
  double mean_in_plane = 0.0;      // m = (xx + zz) / 2
  double half_difference = 0.0;    // d = (xx - zz) / 2
  double shear = 0.0;              // xz
  double radius = 0.0;             // r = sqrt(d^2 + xz^2), half the in-plane eigenvalue gap

  // Sorted position of the larger (a) and smaller (b) in-plane eigenvalue.
  int in_plane_major_index() const { return out_of_plane_index == 0 ? 1 : 0; }
  int in_plane_minor_index() const { return out_of_plane_index == 2 ? 1 : 2; }
};

inline PrincipalDecomposition principal_decomposition(const Sym3& s) {
  PrincipalDecomposition p;
  p.mean_in_plane = 0.5 * (s.xx + s.zz);
  p.half_difference = 0.5 * (s.xx - s.zz);
  p.shear = s.xz;
  // sqrt rather than std::hypot: stresses are far from overflow and hypot costs several times more.
  p.radius = std::sqrt(p.half_difference * p.half_difference + p.shear * p.shear);
  const double major = p.mean_in_plane + p.radius;
  const double minor = p.mean_in_plane - p.radius;
  if (s.yy >= major) {
    p.values = {s.yy, major, minor};
    p.out_of_plane_index = 0;
  } else if (s.yy >= minor) {
    p.values = {major, s.yy, minor};
    p.out_of_plane_index = 1;
  } else {
    p.values = {major, minor, s.yy};
    p.out_of_plane_index = 2;
  }
  return p;
}

// sigma_1 >= sigma_2 >= sigma_3 of a plane-strain stress.
inline std::array<double, 3> principal_stresses(const Sym3& s) { return principal_decomposition(s).values; }

// The tensor with the eigenvectors of the decomposed one and the given sorted eigenvalues.
// In-plane: sigma = m' I + (r' / r) (in-plane deviator), with m', r' the mean and half gap of the
// new in-plane pair. With r = 0 every in-plane direction is principal and the pair must be equal
// (an isotropic map keeps equal eigenvalues equal), so the in-plane block is m' I.
inline Sym3 compose(const PrincipalDecomposition& p, const std::array<double, 3>& values) {
  const double major = values[p.in_plane_major_index()];
  const double minor = values[p.in_plane_minor_index()];
  const double mean = 0.5 * (major + minor);
  const double scale = p.radius > 0.0 ? 0.5 * (major - minor) / p.radius : 0.0;
  return {mean + scale * p.half_difference, mean - scale * p.half_difference, scale * p.shear,
          values[p.out_of_plane_index]};
}

}  // namespace runout
