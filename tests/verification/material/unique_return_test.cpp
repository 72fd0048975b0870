// The return regions tile principal stress space: for materials that validate(), every trial has
// exactly one return satisfying the Kuhn-Tucker conditions, and update() finds it. The reference
// is a generic active-set enumeration written here without the region formulas: for each of the
// nine sets of active planes, solve "trial - sum(gamma_i g_i) lies on the active planes" (g = D n
// for a Mohr-Coulomb plane, e_i for a cut-off plane) and accept it when the multipliers are >= 0
// and the result is admissible and ordered; at the corner points, where four planes meet in three
// dimensions, cone membership is decided by Caratheodory (every subset of three generators).
#include "material/material.hpp"
#include "material/principal.hpp"
#include "unit/material/mohr_coulomb_support.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace runout {
namespace {

using test::degrees;
using test::unit;

struct Plane {
  Eigen::Vector3d normal;  // normal . sigma = offset on the plane
  double offset;
  Eigen::Vector3d flow;    // stress-space direction of trial - sigma
};

// All returns that satisfy the Kuhn-Tucker conditions, by brute force.
std::vector<Eigen::Vector3d> kuhn_tucker_returns(const Eigen::Vector3d& trial, const test::Strength& s,
                                                 const test::Hooke& hooke, double tolerance) {
  const double p = 1.0 + s.sin_phi();
  const double q = 1.0 - s.sin_phi();
  const auto mohr_coulomb = [&](int i, int j) {
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    normal[i] = p;
    normal[j] = -q;
    return Plane{normal, s.k(), hooke.stiffness(s.flow(i, j))};
  };
  const auto cut_off = [&](int i) { return Plane{unit(i), s.tension, unit(i)}; };
  const std::vector<std::vector<Plane>> active_sets{
      {mohr_coulomb(0, 2)},
      {mohr_coulomb(0, 2), mohr_coulomb(1, 2)},
      {mohr_coulomb(0, 2), mohr_coulomb(0, 1)},
      {cut_off(0)},
      {cut_off(0), cut_off(1)},
      {mohr_coulomb(0, 2), cut_off(0)},
      {mohr_coulomb(0, 2), mohr_coulomb(1, 2), cut_off(0), cut_off(1)},
      {mohr_coulomb(0, 2), mohr_coulomb(0, 1), cut_off(0)},
      {cut_off(0), cut_off(1), cut_off(2)}};
  std::vector<Eigen::Vector3d> returns;
  for (const std::vector<Plane>& planes : active_sets) {
    const int n = static_cast<int>(planes.size());
    Eigen::MatrixXd normals(n, 3);
    Eigen::VectorXd offsets(n);
    Eigen::MatrixXd flows(3, n);
    for (int i = 0; i < n; ++i) {  // unit normals and flows, so that the multipliers are stresses
      const double normal_size = planes[i].normal.norm();
      normals.row(i) = planes[i].normal.transpose() / normal_size;
      offsets[i] = planes[i].offset / normal_size;
      flows.col(i) = planes[i].flow.normalized();
    }
    const Eigen::MatrixXd system = normals * flows;
    Eigen::Vector3d x;
    bool multipliers_ok = false;
    if (n <= 3 && std::abs(system.determinant()) > 1e-9) {
      const Eigen::VectorXd gamma = system.fullPivLu().solve(normals * trial - offsets);
      x = trial - flows * gamma;
      multipliers_ok = gamma.minCoeff() >= -tolerance;
    } else {  // four planes through a point, or a degenerate set
      x = normals.colPivHouseholderQr().solve(offsets);  // a point
      const Eigen::Vector3d excess = trial - x;
      for (int mask = 1; mask < (1 << n) && !multipliers_ok; ++mask) {
        const int n_chosen = __builtin_popcount(mask);
        if (n_chosen > 3) continue;
        Eigen::MatrixXd basis(3, n_chosen);
        int column = 0;
        for (int g = 0; g < n; ++g) {
          if (mask & (1 << g)) basis.col(column++) = flows.col(g);
        }
        const Eigen::VectorXd gamma = basis.colPivHouseholderQr().solve(excess);
        multipliers_ok = (basis * gamma - excess).norm() <= tolerance && gamma.minCoeff() >= -tolerance;
      }
    }
    const bool on_planes = (normals * x - offsets).cwiseAbs().maxCoeff() <= tolerance;
    const bool admissible = x[0] >= x[1] - tolerance && x[1] >= x[2] - tolerance && x[0] <= s.tension + tolerance &&
                            s.f(x, 0, 2) <= tolerance;
    if (multipliers_ok && on_planes && admissible) returns.push_back(x);
  }
  return returns;
}

TEST(UniqueReturn, RegionsTileStressSpaceForValidMaterials) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> unit_interval(0.0, 1.0);
  std::normal_distribution<double> normal;
  int n_plastic = 0;
  int n_failures = 0;
  for (int sample = 0; sample < 20000 && n_failures < 5; ++sample) {
    // Random materials, psi up to the limit validate() allows.
    const double nu = 0.45 * unit_interval(rng);
    const double phi = degrees(5.0 + 40.0 * unit_interval(rng));
    const double psi_limit = std::min(phi, std::asin(std::min(1.0, (1.0 - 2.0 * nu) / (1.0 + 2.0 * nu))));
    const double psi = unit_interval(rng) < 0.3 ? 0.0 : 0.999 * psi_limit * unit_interval(rng);
    const double cutoff = 2e4 * unit_interval(rng);
    const MohrCoulomb model = make_mohr_coulomb(1e7, nu, 1e4, phi, psi, cutoff);
    const test::Hooke hooke{1e7, nu};
    // t = min(cut-off, c cot(phi)) by the test's own rule, not the code's effective_tension_cutoff.
    const test::Strength strength{1e4, phi, psi, std::min(cutoff, 1e4 / std::tan(phi))};
    // Trials around the surface, over three decades of size.
    const double scale = 1e4 * std::pow(10.0, -1.0 + 2.5 * unit_interval(rng));
    Eigen::Vector3d trial = scale * Eigen::Vector3d(normal(rng), normal(rng), normal(rng)) +
                            scale * normal(rng) * Eigen::Vector3d::Ones();
    std::sort(trial.data(), trial.data() + 3, std::greater<>());
    if (strength.f(trial, 0, 2) <= 0.0 && trial[0] <= strength.tension) continue;
    ++n_plastic;
    // The enumeration's tolerance (feasibility, sign of the multipliers): 1e-9 of the stress scale,
    // far above the round-off of a 3 x 3 solve (1e-15 relative) and far below any real violation.
    // The update is then held to 1e-6 of that scale: its return is iterative where planes meet.
    const double tolerance = 1e-9 * (scale + strength.k());
    const std::vector<Eigen::Vector3d> returns = kuhn_tucker_returns(trial, strength, hooke, tolerance);
    double spread = 0.0;
    for (const Eigen::Vector3d& a : returns) {
      for (const Eigen::Vector3d& b : returns) spread = std::max(spread, (a - b).cwiseAbs().maxCoeff());
    }
    // The update on a tensor with these principal values (yy the intermediate, axes turned).
    const Sym3 trial_tensor = test::tensor_from_principal(trial, 1, 0.4);
    const MaterialState result = update(model, {Sym3{}, 0.0}, hooke.compliance(trial_tensor));
    const std::array<double, 3> got = principal_stresses(result.sigma);
    const bool ok = !returns.empty() && spread <= 1e-6 * (scale + strength.k()) &&
                    (Eigen::Vector3d(got[0], got[1], got[2]) - returns.front()).cwiseAbs().maxCoeff() <= 1e-6 * (scale + strength.k());
    if (!ok) {
      ++n_failures;
      ADD_FAILURE() << returns.size() << " Kuhn-Tucker returns (spread " << spread << ") for trial " << trial.transpose()
                    << ", nu " << nu << ", phi " << phi << ", psi " << psi << ", t " << strength.tension << "; update gave "
                    << got[0] << " " << got[1] << " " << got[2];
    }
  }
  EXPECT_GT(n_plastic, 10000);
}

TEST(UniqueReturn, BeyondTheDilatancyLimitValidationRefuses) {
  // (1 + 2 nu) sin(psi) < 1 - 2 nu fails at nu = 0.3, psi = 20 deg: there the regions of the
  // cut-off plane, the extension edge and the corner line overlap (docs/theory.md).
  EXPECT_THROW(make_mohr_coulomb(1e7, 0.3, 1e4, degrees(30.0), degrees(20.0), 1e3), std::invalid_argument);
  EXPECT_NO_THROW(make_mohr_coulomb(1e7, 0.3, 1e4, degrees(30.0), degrees(14.0), 1e3));
}

}  // namespace
}  // namespace runout
