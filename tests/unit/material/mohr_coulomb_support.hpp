#pragma once
// Test-side algebra for the constitutive tests, written independently of src/material: Hooke's
// law in E and nu, principal frames built from an angle, the Mohr-Coulomb flow vectors, and a
// check of the Kuhn-Tucker conditions of a return in principal stresses.
#include "material/mohr_coulomb.hpp"
#include "material/tensor.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <ostream>
#include <random>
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

namespace runout::test {

// A trial stress built backwards in the interior of a return region, with its return.
struct RegionSample {
  Eigen::Vector3d returned;  // sorted
  Eigen::Vector3d trial;     // sorted
  double plastic_strain_increment = 0.0;  // sqrt(2 dev(d eps_p) : dev(d eps_p)), d eps_p = C^-1 (trial - returned)
};

// The returned stress strictly inside the facet that names `region` and multipliers in
// [0.2, 1] of `stress_scale` (as stress) for the flows of the planes meeting there, so that the
// trial lies inside the region, away from its boundaries. Needs s* < t (the cut-off below the apex).
inline RegionSample sample_region(ReturnRegion region, const Hooke& hooke, const Strength& s, double stress_scale,
                                  std::mt19937& rng) {
  std::uniform_real_distribution<double> fraction(0.2, 0.8);
  std::uniform_real_distribution<double> amount(0.2, 1.0);
  const double t = s.tension;
  const double s_star = s.s_star();
  const double sin_phi = s.sin_phi();
  const auto mc_major = [&](double minor) { return ((1.0 - sin_phi) * minor + s.k()) / (1.0 + sin_phi); };
  const auto shear_flow = [&](int i, int j) -> Eigen::Vector3d { return amount(rng) * stress_scale / (2.0 * hooke.shear()) * hooke.stiffness(s.flow(i, j)); };
  const auto cut = [&](int i) -> Eigen::Vector3d { return amount(rng) * stress_scale * unit(i); };
  const double below = s_star - stress_scale * (0.2 + 2.0 * fraction(rng));  // a sigma_3 below the corner
  const double between = s_star + fraction(rng) * (t - s_star);              // s* < . < t
  Eigen::Vector3d x;
  Eigen::Vector3d excess = Eigen::Vector3d::Zero();
  switch (region) {
    case ReturnRegion::main_plane: {
      const double major = mc_major(below);
      x = {major, below + fraction(rng) * (major - below), below};
      excess = shear_flow(0, 2);
      break;
    }
    case ReturnRegion::edge_triaxial_compression:
      x = {mc_major(below), mc_major(below), below};
      excess = shear_flow(0, 2) + shear_flow(1, 2);
      break;
    case ReturnRegion::edge_triaxial_extension:
      x = {mc_major(below), below, below};
      excess = shear_flow(0, 2) + shear_flow(0, 1);
      break;
    case ReturnRegion::tension_plane:
      x = {t, between + fraction(rng) * (t - between), between};
      excess = cut(0);
      break;
    case ReturnRegion::tension_edge:
      x = {t, t, between};
      excess = cut(0) + cut(1);
      break;
    case ReturnRegion::tension_main_corner:
      x = {t, between, s_star};
      excess = shear_flow(0, 2) + cut(0);
      break;
    case ReturnRegion::tension_compression_corner:
      x = {t, t, s_star};
      excess = shear_flow(0, 2) + shear_flow(1, 2) + cut(0) + cut(1);
      break;
    case ReturnRegion::tension_extension_corner:
      x = {t, s_star, s_star};
      excess = shear_flow(0, 2) + shear_flow(0, 1) + cut(0);
      break;
    case ReturnRegion::apex:
      x = {t, t, t};
      excess = cut(0) + cut(1) + cut(2);
      break;
    case ReturnRegion::elastic:  // hydrostatic below t <= c cot(phi): admissible, nothing to return
      x = {between, between, between};
      break;
  }
  const Eigen::Vector3d plastic_strain = hooke.compliance(excess);
  const Eigen::Vector3d deviator = plastic_strain - plastic_strain.mean() * Eigen::Vector3d::Ones();
  return {x, x + excess, std::sqrt(2.0 * deviator.squaredNorm())};
}

inline constexpr ReturnRegion plastic_regions[] = {
    ReturnRegion::main_plane,          ReturnRegion::edge_triaxial_compression, ReturnRegion::edge_triaxial_extension,
    ReturnRegion::tension_plane,       ReturnRegion::tension_edge,              ReturnRegion::tension_main_corner,
    ReturnRegion::tension_compression_corner, ReturnRegion::tension_extension_corner, ReturnRegion::apex};

}  // namespace runout::test

namespace runout::test {

// Parameters of a Mohr-Coulomb material as the tests hold them, and its strength at a plastic
// strain: linear from initial to residual over [0, softening_plastic_strain], constant beyond;
// t = min(tension_cutoff, c cot(phi)).
struct MaterialParameters {
  double youngs_modulus, poisson_ratio;
  double cohesion, friction_angle, dilatancy_angle;
  double residual_cohesion, residual_friction_angle, residual_dilatancy_angle;
  double softening_plastic_strain;
  double tension_cutoff;

  Hooke hooke() const { return {youngs_modulus, poisson_ratio}; }
  MohrCoulomb model() const {
    return {youngs_modulus, poisson_ratio, cohesion, friction_angle, dilatancy_angle, residual_cohesion,
            residual_friction_angle, residual_dilatancy_angle, softening_plastic_strain, tension_cutoff};
  }
  Strength at(double eps_p) const {
    const double w = softening_plastic_strain > 0.0 ? std::clamp(eps_p / softening_plastic_strain, 0.0, 1.0) : 0.0;
    const double c = cohesion + w * (residual_cohesion - cohesion);
    const double phi = friction_angle + w * (residual_friction_angle - friction_angle);
    const double psi = dilatancy_angle + w * (residual_dilatancy_angle - dilatancy_angle);
    const double apex = phi > 0.0 ? c / std::tan(phi) : tension_cutoff;
    return {c, phi, psi, std::min(tension_cutoff, apex)};
  }
};

}  // namespace runout::test
