#include "core/kinematics.hpp"

#include <Eigen/LU>  // determinant()

#include <cmath>

namespace runout {

PolarDecomposition polar_decompose(const Mat2& F) {
  // R = [c -s; s c] makes R^T F symmetric when c (F_xz - F_zx) + s (F_xx + F_zz) = 0, i.e.
  // (c, s) parallel to (F_xx + F_zz, F_zx - F_xz); the positive orientation gives
  // tr(R^T F) = norm > 0, which with det(R^T F) = det F > 0 makes U positive definite.
  const double cosine_part = F(0, 0) + F(1, 1);
  const double sine_part = F(1, 0) - F(0, 1);
  const double norm = std::sqrt(cosine_part * cosine_part + sine_part * sine_part);
  const double c = cosine_part / norm;
  const double s = sine_part / norm;
  Mat2 rotation;
  rotation << c, -s, s, c;
  Mat2 stretch = rotation.transpose() * F;
  const double shear = 0.5 * (stretch(0, 1) + stretch(1, 0));  // symmetric up to rounding
  stretch(0, 1) = shear;
  stretch(1, 0) = shear;
  return {rotation, stretch};
}

Sym3 rotate(const Sym3& s, const Mat2& R) {
  return Sym3::from_in_plane(R * s.in_plane() * R.transpose(), s.yy);
}

ObjectiveIncrement objective_increment(const Mat2& dF) {
  const PolarDecomposition polar = polar_decompose(dF);
  return {polar.rotation, Sym3::from_in_plane(polar.stretch - Mat2::Identity(), 0.0)};
}

Mat2 fbar(const Mat2& dF, double cell_average_J) {
  return std::sqrt(cell_average_J / dF.determinant()) * dF;
}

void limit_opening(Mat2& F, double& opening, double limit) {
  if (!(opening > limit)) return;
  F *= std::exp(-0.5 * (opening - limit));
  opening = limit;
}

}  // namespace runout
