#pragma once
// Test-side algebra for the constitutive tests, written independently of src/material: Hooke's
// law in E and nu, principal frames built from an angle, the Mohr-Coulomb flow vectors, and a
// check of the Kuhn-Tucker conditions of a return in principal stresses.
#include "material/mohr_coulomb.hpp"
#include "material/tensor.hpp"

#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <numbers>
#include <ostream>
#include <vector>

namespace runout {
// GoogleTest prints regions by name.
inline void PrintTo(ReturnRegion region, std::ostream* os) { *os << to_string(region); }
}  // namespace runout

namespace runout::test {

inline constexpr double pi = std::numbers::pi;
inline double degrees(double angle_deg) { return angle_deg * pi / 180.0; }

// Isotropic elasticity from E and nu (Timoshenko's forms).
struct Hooke {
  double youngs_modulus;
  double poisson_ratio;

  double shear() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }
  double bulk() const { return youngs_modulus / (3.0 * (1.0 - 2.0 * poisson_ratio)); }
  double lambda() const {
    return youngs_modulus * poisson_ratio / ((1.0 + poisson_ratio) * (1.0 - 2.0 * poisson_ratio));
  }
  // Principal space: D v = lambda tr(v) 1 + 2 G v.
  Eigen::Vector3d stiffness(const Eigen::Vector3d& strain) const {
    return lambda() * strain.sum() * Eigen::Vector3d::Ones() + 2.0 * shear() * strain;
  }
  // eps = ((1 + nu) sigma - nu tr(sigma) 1) / E.
  Eigen::Vector3d compliance(const Eigen::Vector3d& stress) const {
    return ((1.0 + poisson_ratio) * stress - poisson_ratio * stress.sum() * Eigen::Vector3d::Ones()) /
           youngs_modulus;
  }
  Sym3 compliance(const Sym3& s) const {
    const double nu = poisson_ratio;
    const double tr = s.trace();
    return {((1.0 + nu) * s.xx - nu * tr) / youngs_modulus, ((1.0 + nu) * s.zz - nu * tr) / youngs_modulus,
            (1.0 + nu) * s.xz / youngs_modulus, ((1.0 + nu) * s.yy - nu * tr) / youngs_modulus};
  }
  Sym3 stiffness(const Sym3& e) const {
    const double tr = e.trace();
    return {lambda() * tr + 2.0 * shear() * e.xx, lambda() * tr + 2.0 * shear() * e.zz, 2.0 * shear() * e.xz,
            lambda() * tr + 2.0 * shear() * e.yy};
  }
};

// A plane-strain tensor with principal values `sorted` (descending), the value at position
// out_of_plane_index on yy and the other two in-plane, the larger along (cos theta, sin theta).
inline Sym3 tensor_from_principal(const Eigen::Vector3d& sorted, int out_of_plane_index, double theta) {
  std::array<double, 2> in_plane{};
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    if (i != out_of_plane_index) in_plane[n++] = sorted[i];
  }
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  const double major = in_plane[0];
  const double minor = in_plane[1];
  return {major * c * c + minor * s * s, major * s * s + minor * c * c, (major - minor) * c * s,
          sorted[out_of_plane_index]};
}

inline Eigen::Matrix3d full_matrix(const Sym3& s) {
  Eigen::Matrix3d m;  // axes (x, y, z)
  m << s.xx, 0.0, s.xz, 0.0, s.yy, 0.0, s.xz, 0.0, s.zz;
  return m;
}

// R s R^T for a rotation by `angle` in the (x, z) plane; yy unchanged.
inline Sym3 rotate_in_plane(const Sym3& s, double angle) {
  Eigen::Matrix2d rotation;
  rotation << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  return Sym3::from_in_plane(rotation * s.in_plane() * rotation.transpose(), s.yy);
}

// Eigenvalues (descending) by Eigen's general symmetric solver, and the matrix of eigenvectors.
struct Eigen3 {
  Eigen::Vector3d values;   // descending
  Eigen::Matrix3d vectors;  // columns
};
inline Eigen3 eigen_decomposition(const Sym3& s) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(full_matrix(s));
  Eigen3 e;
  for (int i = 0; i < 3; ++i) {
    e.values[i] = solver.eigenvalues()[2 - i];
    e.vectors.col(i) = solver.eigenvectors().col(2 - i);
  }
  return e;
}

// Mohr-Coulomb strength in the form of the tests.
struct Strength {
  double cohesion;
  double friction_angle;
  double dilatancy_angle;
  double tension;  // effective cut-off

  double sin_phi() const { return std::sin(friction_angle); }
  double k() const { return 2.0 * cohesion * std::cos(friction_angle); }
  // f for the pair (i major, j minor).
  double f(const Eigen::Vector3d& s, int i, int j) const {
    return (s[i] - s[j]) + (s[i] + s[j]) * sin_phi() - k();
  }
  // sigma_3 where the Mohr-Coulomb plane meets sigma_1 = t.
  double s_star() const { return ((1.0 + sin_phi()) * tension - k()) / (1.0 - sin_phi()); }
  // Flow vector of the pair (i, j): d g / d sigma with psi for phi.
  Eigen::Vector3d flow(int i, int j) const {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    n[i] = 1.0 + std::sin(dilatancy_angle);
    n[j] = -(1.0 - std::sin(dilatancy_angle));
    return n;
  }
};

inline Eigen::Vector3d unit(int i) {
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  e[i] = 1.0;
  return e;
}

// True when trial - s (sorted principal stresses) is a non-negative combination of the flows of
// the surfaces active at s: D n_ij for each Mohr-Coulomb pair with |f_ij| <= stress_tolerance and
// the axis e_i for each cut-off plane with |s_i - t| <= stress_tolerance. Cone membership by
// trying every subset of at most three generators (Caratheodory) in a least-squares solve.
inline bool in_flow_cone(const Eigen::Vector3d& s, const Eigen::Vector3d& trial, const Strength& strength,
                         const Hooke& hooke, double stress_tolerance) {
  std::vector<Eigen::Vector3d> generators;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (i != j && s[i] >= s[j] - stress_tolerance && std::abs(strength.f(s, i, j)) <= stress_tolerance) {
        generators.push_back(hooke.stiffness(strength.flow(i, j)) / (2.0 * hooke.shear()));
      }
    }
    if (std::abs(s[i] - strength.tension) <= stress_tolerance) generators.push_back(unit(i));
  }
  const Eigen::Vector3d excess = trial - s;
  if (excess.norm() <= stress_tolerance) return true;
  const int n = static_cast<int>(generators.size());
  for (int mask = 1; mask < (1 << n); ++mask) {
    const int n_chosen = __builtin_popcount(mask);
    if (n_chosen > 3) continue;
    Eigen::MatrixXd basis(3, n_chosen);
    int column = 0;
    for (int g = 0; g < n; ++g) {
      if (mask & (1 << g)) basis.col(column++) = generators[g];
    }
    const Eigen::VectorXd multipliers = basis.colPivHouseholderQr().solve(excess);
    if ((basis * multipliers - excess).norm() <= stress_tolerance && multipliers.minCoeff() >= -stress_tolerance) {
      return true;
    }
  }
  return false;
}

}  // namespace runout::test
