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

Mat2 logarithm_of_stretch(const Mat2& U) {
  // Eigenvalues m + r and m - r; ln U = (1/2) ln(det U) I + g (U - m I) with
  // g = (ln(m + r) - ln(m - r)) / (2 r) = atanh(r / m) / r. With e = m - 1, det U = (1 + e)^2 - r^2,
  // so ln det U = log1p(z), z = 2 e + e^2 - r^2: a strain of 1e-10 keeps its digits. The steps of a
  // flow are small, and there both functions are their series, a third of the library's cost:
  // for |z| < 1e-3, log1p(z) = z - z^2/2 + ... - z^6/6 (the first term left out, z^7/7, is below
  // 1.5e-19 of z); for q = r / m < 1e-2, atanh(q) / q = 1 + q^2/3 + ... + q^8/9 (q^10/11 < 1e-21).
  const double half_difference = 0.5 * (U(0, 0) - U(1, 1));
  const double r_squared = half_difference * half_difference + U(0, 1) * U(0, 1);
  const double e = 0.5 * ((U(0, 0) - 1.0) + (U(1, 1) - 1.0));
  const double inverse_m = 1.0 / (1.0 + e);
  const double z = 2.0 * e + e * e - r_squared;
  const double half_log_det =
      0.5 * (std::abs(z) < 1e-3
                 ? z * (1.0 - z * (1.0 / 2.0 - z * (1.0 / 3.0 - z * (1.0 / 4.0 - z * (1.0 / 5.0 - z / 6.0)))))
                 : std::log1p(z));
  const double y = r_squared * inverse_m * inverse_m;  // q^2
  double g;
  if (y < 1e-4) {
    g = (1.0 + y * (1.0 / 3.0 + y * (1.0 / 5.0 + y * (1.0 / 7.0 + y / 9.0)))) * inverse_m;
  } else {
    const double r = std::sqrt(r_squared);
    g = std::atanh(r * inverse_m) / r;
  }
  Mat2 log_u;  // U - m I from the half-difference and the shear, without cancelling against m
  log_u << half_log_det + g * half_difference, g * U(0, 1), g * U(0, 1), half_log_det - g * half_difference;
  return log_u;
}

ObjectiveIncrement objective_increment(const Mat2& dF) {
  const PolarDecomposition polar = polar_decompose(dF);
  // ln DU is the strain in the frame at the start of the step; the stress it is added to has been
  // turned into the frame at its end (DR sigma DR^T), so the strain is turned with it:
  // DR ln(DU) DR^T = ln DV, DF = DV DR.
  const Mat2 log_stretch = logarithm_of_stretch(polar.stretch);
  return {polar.rotation, Sym3::from_in_plane(polar.rotation * log_stretch * polar.rotation.transpose(), 0.0)};
}

Mat2 fbar(const Mat2& dF, double cell_average_J) {
  return std::sqrt(cell_average_J / dF.determinant()) * dF;
}

double next_volume_ratio(double J, const Mat2& dF) { return J * dF.determinant(); }

void limit_opening(double& J, double& opening, double limit) {
  if (!(opening > limit)) return;
  J *= std::exp(-(opening - limit));
  opening = limit;
}

}  // namespace runout
