// Strain paths with hand-derived answers: unconfined plane-strain compression and tension,
// oedometric compression onto the triaxial-compression edge, simple shear with softening.
// Each runs in many small increments, as the solver would, and is checked at every increment.
#include "material/material.hpp"
#include "unit/material/mohr_coulomb_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace runout {
namespace {

using test::degrees;

// One increment with sigma_xx held at zero: d_eps_zz given, d_eps_xx found by Newton on
// sigma_xx(d_eps_xx) = 0 with the consistent tangent, from the elastic guess (plane strain,
// d sigma_xx = (lambda + 2G) d_eps_xx + lambda d_eps_zz = 0).
UpdateWithTangent lateral_stress_free_step(const MohrCoulomb& model, const MaterialState& state, double d_eps_zz,
                                           double stress_tolerance) {
  const test::Hooke hooke{model.youngs_modulus, model.poisson_ratio};
  Sym3 d_eps{-hooke.lambda() / (hooke.lambda() + 2.0 * hooke.shear()) * d_eps_zz, d_eps_zz, 0.0, 0.0};
  d_eps.xx -= state.sigma.xx / (hooke.lambda() + 2.0 * hooke.shear());
  UpdateWithTangent result = update_with_tangent(model, state, d_eps);
  for (int iteration = 0; iteration < 30 && std::abs(result.state.sigma.xx) > stress_tolerance; ++iteration) {
    d_eps.xx -= result.state.sigma.xx / result.tangent(0, 0);
    result = update_with_tangent(model, state, d_eps);
  }
  return result;
}

TEST(LoadingPaths, UnconfinedPlaneStrainCompression) {
  // sigma_xx = 0, eps_yy = 0, shortening in z. Elastic: sigma_zz = E / (1 - nu^2) eps_zz and
  // sigma_yy = nu sigma_zz lies between 0 and sigma_zz, so sigma_1 = sigma_xx = 0 and
  // sigma_3 = sigma_zz; the Mohr-Coulomb plane gives the strength
  // q_u = 2 c cos(phi) / (1 - sin(phi)) = 69.28 kPa (c = 20 kPa, phi = 30 deg), independent of
  // sigma_2 and reached at eps_zz = -q_u (1 - nu^2) / E; perfectly plastic beyond.
  const double c = 20e3;
  const double phi = degrees(30.0);
  const MohrCoulomb model = make_mohr_coulomb(40e6, 0.3, c, phi, 0.0, 1e9);
  const double strength = 2.0 * c * std::cos(phi) / (1.0 - std::sin(phi));
  const double plane_strain_modulus = 40e6 / (1.0 - 0.3 * 0.3);
  const double yield_strain = -strength / plane_strain_modulus;
  MaterialState state{};
  double eps_zz = 0.0;
  const double step = -2e-5;
  int n_plastic = 0;
  for (int i = 0; i < 400; ++i) {
    const UpdateWithTangent result = lateral_stress_free_step(model, state, step, 1e-9);
    eps_zz += step;
    state = result.state;
    // The driver iterates until |sigma_xx| <= 1e-9 Pa; the closed forms then hold to 1e-9 of the
    // strength (69 kPa), which that residual and 400 steps of round-off (1e-13 relative) stay under.
    ASSERT_NEAR(state.sigma.xx, 0.0, 1e-9);
    if (eps_zz > yield_strain) {
      EXPECT_EQ(result.region, ReturnRegion::elastic) << "eps_zz " << eps_zz;
      EXPECT_NEAR(state.sigma.zz, plane_strain_modulus * eps_zz, 1e-9 * strength);
      EXPECT_NEAR(state.sigma.yy, 0.3 * state.sigma.zz, 1e-9 * strength);
    } else if (eps_zz < yield_strain + step) {  // from the step after the one that crosses
      ++n_plastic;
      EXPECT_EQ(result.region, ReturnRegion::main_plane);
      EXPECT_NEAR(state.sigma.zz, -strength, 1e-9 * strength);
    }
  }
  EXPECT_GT(n_plastic, 300);
}

TEST(LoadingPaths, UniaxialTensionMeetsTheCutOffOrTheCone) {
  // sigma_xx = 0, eps_yy = 0, stretching in z: elastic sigma_zz = E' eps_zz, sigma_yy = nu E' eps_zz
  // (E' = E / (1 - nu^2)), sigma_1 = sigma_zz and sigma_3 = sigma_xx = 0. The Mohr-Coulomb plane caps
  // sigma_zz at 2 c cos(phi) / (1 + sin(phi)) = 23.09 kPa (c = 20 kPa, phi = 30 deg). A cut-off t
  // below that caps it at t instead; the cut-off only truncates, so sigma_yy carries on along
  // d sigma_yy = lambda (d eps_xx + d eps_zz) with d eps_xx = -lambda / (lambda + 2G) d eps_zz,
  // which is again nu E' d eps_zz, until it meets t too (the cut-off edge): sigma_yy = min(nu E' eps_zz, t).
  const double c = 20e3;
  const double phi = degrees(30.0);
  const double cone_strength = 2.0 * c * std::cos(phi) / (1.0 + std::sin(phi));
  const double modulus = 40e6 / (1.0 - 0.3 * 0.3);
  for (const double cutoff : {2e3, 1e9}) {
    const MohrCoulomb model = make_mohr_coulomb(40e6, 0.3, c, phi, 0.0, cutoff);
    const double plateau = std::min(cutoff, cone_strength);
    MaterialState state{};
    double eps_zz = 0.0;
    int n_edge = 0;
    for (int i = 0; i < 200; ++i) {
      const UpdateWithTangent result = lateral_stress_free_step(model, state, 1e-5, 1e-9);
      state = result.state;
      eps_zz += 1e-5;
      ASSERT_NEAR(state.sigma.xx, 0.0, 1e-9);
      EXPECT_NEAR(state.sigma.zz, std::min(modulus * eps_zz, plateau), 1e-9 * cone_strength) << "t = " << cutoff;
      if (cutoff < cone_strength) {
        EXPECT_NEAR(state.sigma.yy, std::min(0.3 * modulus * eps_zz, cutoff), 1e-9 * cone_strength);
        if (result.region == ReturnRegion::tension_edge) ++n_edge;
      }
    }
    if (cutoff < cone_strength) {
      EXPECT_GT(n_edge, 100);
    }
  }
}

TEST(LoadingPaths, OedometricCompressionOntoTheCompressionEdge) {
  // eps_xx = eps_yy = 0, shortening in z, from zero stress; nu = 0.2, so that the elastic ratio
  // k = nu / (1 - nu) = 0.25 is below Ka = (1 - sin phi) / (1 + sin phi) = 1/3 (phi = 30 deg).
  // Elastic: sigma_h = k sigma_v with sigma_h = sigma_xx = sigma_yy = sigma_1 = sigma_2. Yield when
  // (k - 1) sigma_v + (k + 1) sigma_v sin(phi) = 2 c cos(phi): sigma_v = -69.28 kPa (c = 5 kPa).
  // Beyond, the edge sigma_1 = sigma_2: sigma_h = Ka sigma_v + 2 c sqrt(Ka); with psi = 0 all the
  // volume change is elastic, p = K eps_zz, so sigma_v = (3 p - 4 c sqrt(Ka)) / (2 Ka + 1).
  const double c = 5e3;
  const double phi = degrees(30.0);
  const MohrCoulomb model = make_mohr_coulomb(30e6, 0.2, c, phi, 0.0, 1e9);
  const test::Hooke hooke{30e6, 0.2};
  const double sin_phi = std::sin(phi);
  const double k = 0.2 / 0.8;
  const double ka = (1.0 - sin_phi) / (1.0 + sin_phi);
  const double yield_vertical = 2.0 * c * std::cos(phi) / ((k - 1.0) + (k + 1.0) * sin_phi);
  const double constrained_modulus = hooke.lambda() + 2.0 * hooke.shear();
  MaterialState state{};
  double eps_zz = 0.0;
  int n_plastic = 0;
  for (int i = 0; i < 300; ++i) {
    const UpdateWithTangent result = update_with_tangent(model, state, Sym3{0.0, -2e-5, 0.0, 0.0});
    state = result.state;
    eps_zz -= 2e-5;
    const double elastic_vertical = constrained_modulus * eps_zz;
    EXPECT_NEAR(state.sigma.xx, state.sigma.yy, 1e-9 * std::abs(state.sigma.zz));
    if (elastic_vertical > yield_vertical) {
      EXPECT_EQ(result.region, ReturnRegion::elastic);
      EXPECT_NEAR(state.sigma.zz, elastic_vertical, 1e-9 * std::abs(yield_vertical));
      EXPECT_NEAR(state.sigma.xx, k * elastic_vertical, 1e-9 * std::abs(yield_vertical));
    } else {
      ++n_plastic;
      EXPECT_EQ(result.region, ReturnRegion::edge_triaxial_compression);
      const double mean = hooke.bulk() * eps_zz;
      const double vertical = (3.0 * mean - 4.0 * c * std::sqrt(ka)) / (2.0 * ka + 1.0);
      EXPECT_NEAR(state.sigma.zz, vertical, 1e-9 * std::abs(vertical));
      EXPECT_NEAR(state.sigma.xx, ka * vertical + 2.0 * c * std::sqrt(ka), 1e-9 * std::abs(vertical));
    }
  }
  EXPECT_GT(n_plastic, 100);
}

// Plane-strain simple shear (d_eps_xz = dgamma / 2) of an isotropic state p0: principal axes at
// 45 degrees, sigma_1,3 = p0 +- tau, sigma_2 = sigma_yy = p0. With psi = 0 the main-plane return
// keeps p0 everywhere, tau = G (gamma - gamma_p), and yield is tau = c cos(phi) - p0 sin(phi) at the
// strength of eps_p = gamma_p (the equivalent plastic strain is the plastic engineering shear
// strain here, by its definition). `plastic_strain_at(gamma)` is the hand solution.
void check_simple_shear(const MohrCoulomb& model, double p0, const std::function<double(double)>& plastic_strain_at) {
  const double g = shear_modulus(model);
  MaterialState state{{p0, p0, 0.0, p0}, 0.0};
  double gamma = 0.0;
  const double step = 1e-4;
  int n_softening = 0;
  for (int i = 0; i < 1500; ++i) {
    const UpdateWithTangent result = update_with_tangent(model, state, Sym3{0.0, 0.0, 0.5 * step, 0.0});
    state = result.state;
    gamma += step;
    const double gamma_p = plastic_strain_at(gamma);
    const double tau = g * (gamma - gamma_p);
    EXPECT_NEAR(state.sigma.xz, tau, 1e-9 * std::abs(p0)) << "gamma " << gamma;
    EXPECT_NEAR(state.eps_p, gamma_p, 1e-9);
    EXPECT_NEAR(state.sigma.xx, p0, 1e-9 * std::abs(p0));
    EXPECT_NEAR(state.sigma.zz, p0, 1e-9 * std::abs(p0));
    EXPECT_NEAR(state.sigma.yy, p0, 1e-9 * std::abs(p0));
    if (gamma_p > 0.0 && gamma_p < model.softening_plastic_strain) ++n_softening;
  }
  EXPECT_GT(n_softening, 50);
  EXPECT_GT(state.eps_p, model.softening_plastic_strain);  // the path goes past the residual strength
}

TEST(LoadingPaths, SimpleShearSofteningOfCohesion) {
  // c from 30 to 5 kPa over eps_ref = 0.02, phi = 30 deg fixed, p0 = -50 kPa. On yield, linear in
  // gamma_p: G (gamma - gamma_p) = (c0 + (c_r - c0) gamma_p / eps_ref) cos(phi) - p0 sin(phi), so
  // gamma_p = (G gamma - c0 cos(phi) + p0 sin(phi)) / (G + (c_r - c0) cos(phi) / eps_ref), then past
  // eps_ref tau = c_r cos(phi) - p0 sin(phi).
  const double c0 = 30e3;
  const double cr = 5e3;
  const double phi = degrees(30.0);
  const double eps_ref = 0.02;
  const double p0 = -50e3;
  const MohrCoulomb model = with_softening(make_mohr_coulomb(20e6, 0.25, c0, phi, 0.0, 1e9), cr, phi, 0.0, eps_ref);
  const double g = shear_modulus(model);
  const double cos_phi = std::cos(phi);
  const double sin_phi = std::sin(phi);
  check_simple_shear(model, p0, [&](double gamma) {
    const double softening = (g * gamma - c0 * cos_phi + p0 * sin_phi) / (g + (cr - c0) * cos_phi / eps_ref);
    if (softening <= 0.0) return 0.0;
    if (softening < eps_ref) return softening;
    return gamma - (cr * cos_phi - p0 * sin_phi) / g;
  });
}

TEST(LoadingPaths, SimpleShearSofteningOfFriction) {
  // phi 40 -> 25 deg and c 10 -> 1 kPa over eps_ref = 0.03: gamma_p solves
  // G (gamma - gamma_p) = c(gamma_p) cos(phi(gamma_p)) - p0 sin(phi(gamma_p)), by bisection here.
  const double eps_ref = 0.03;
  const double p0 = -80e3;
  const MohrCoulomb model = with_softening(make_mohr_coulomb(20e6, 0.25, 10e3, degrees(40.0), 0.0, 1e9), 1e3,
                                           degrees(25.0), 0.0, eps_ref);
  const double g = shear_modulus(model);
  const auto strength = [&](double gamma_p) {
    const double w = std::min(gamma_p / eps_ref, 1.0);
    const double c = 10e3 + w * (1e3 - 10e3);
    const double phi = degrees(40.0 + w * (25.0 - 40.0));
    return c * std::cos(phi) - p0 * std::sin(phi);
  };
  check_simple_shear(model, p0, [&](double gamma) {
    if (g * gamma <= strength(0.0)) return 0.0;
    double lo = 0.0;
    double hi = gamma;  // residual(gamma_p) = G (gamma - gamma_p) - strength(gamma_p) falls from > 0 to < 0
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (g * (gamma - mid) - strength(mid) > 0.0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  });
}

}  // namespace
}  // namespace runout
