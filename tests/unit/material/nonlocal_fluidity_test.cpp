// The point update of the nonlocal granular fluidity ([material.nonlocal], docs/theory.md "Nonlocal
// fluidity"), against closed forms.
//
// Steady simple shear, derived here: start from the isotropic effective stress -p0 and shear at a
// constant rate gamma_dot with no normal strain (d_eps = (0, 0, gamma_dot dt / 2, 0)). The flow is
// deviatoric, so the mean stress stays -p0 and the confinement P = p0 + c cot(phi). The plastic rate
// is along the deviator; once the elastic strain stops changing the plastic rate is the whole rate,
// pure shear in xz, so the deviator is sigma_xz alone and tau = sqrt(s : s / 2) = sigma_xz. The
// plastic shear rate g mu then equals gamma_dot, with g = max(0, g_loc(mu) + c_nl), c_nl the
// nonlocal correction held fixed, and g_loc = k (mu - mu_s) / mu above mu_s, k = sqrt(P / (rho d^2)) / b:
//   k (mu - mu_s)_+ + c_nl mu = gamma_dot.
// With c_nl = 0 this is the local law mu = mu_s + b I, I = gamma_dot d / sqrt(P / rho); with g_loc = 0
// (mu below mu_s, creep) mu = gamma_dot / c_nl; above mu_s, mu = (gamma_dot + k mu_s) / (k + c_nl).
#include "material/material.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "unit/material/steady_shear.hpp"

namespace runout {
namespace {

using namespace steady_shear;

// Kamrin and Koval's (2012) A = 0.48 and b = 0.9377; d = 1 mm.
constexpr NonlocalFluidity beads{1e-3, 0.48, 0.9377};

MohrCoulomb fluid_sand() { return with_nonlocal_fluidity(sand(), beads); }

double confinement(double p0) { return p0 + cohesion / std::tan(phi); }

// sigma_xz / P in steady simple shear at rate gamma_dot under the mean pressure p0, with the
// nonlocal correction held at `correction`, by the steps of the core.
double steady_shear_ratio(const ConstitutiveModel& model, double gamma_dot, double p0, double correction) {
  // 1e-3 of shear a step, 4000 steps: gamma = 4, over a thousand times the elastic shear strain
  // p0 / G (2.6e-3 at p0 = 10 kPa) over which the stress settles.
  const MaterialState state = simple_shear(model, gamma_dot, p0, 4000, correction);
  EXPECT_NEAR(state.sigma.trace(), -3.0 * p0, 1e-9 * p0);
  EXPECT_NEAR(state.sigma.xx, state.sigma.zz, 1e-9 * p0);
  // The equivalent plastic strain is the plastic shear: all of gamma = 4 but the elastic p0 mu / G.
  EXPECT_NEAR(state.eps_p, 4.0 - state.sigma.xz / shear_modulus(model), 1e-9);
  return state.sigma.xz / confinement(p0);
}

double rate_scale(double p0) {
  return std::sqrt(confinement(p0) / density) / (beads.grain_diameter * beads.local_slope);
}

TEST(NonlocalFluidity, SteadySimpleShearFollowsTheLocalLawWithoutACorrection) {
  const ConstitutiveModel model = fluid_sand();
  // I from about 1e-3 to 0.4 (mu up to 0.86), two pressures. Not beyond: in simple shear
  // sigma_1 = -p0 + tau, so mu near 1 puts it at the tension cut-off (the test after next).
  for (const double p0 : {1e3, 1e4}) {
    for (const double gamma_dot : {1.0, 10.0, 100.0, 300.0}) {
      SCOPED_TRACE(testing::Message() << "p0 = " << p0 << " Pa, gamma_dot = " << gamma_dot << " 1/s");
      const double inertial_number = gamma_dot * beads.grain_diameter / std::sqrt(confinement(p0) / density);
      // The update is exact at the steady state (its fixed point is the law), and the transient
      // decays by at least 1 / (1 + G dt k / P) a step, 1 / 1.3 at the fastest: 1e-9 is rounding.
      EXPECT_NEAR(steady_shear_ratio(model, gamma_dot, p0, 0.0), std::sin(phi) + beads.local_slope * inertial_number,
                  1e-9);
    }
  }
}

TEST(NonlocalFluidity, ACorrectionMakesMaterialBelowTheStaticRatioCreepAndHoldsBackMaterialAboveIt) {
  const ConstitutiveModel model = fluid_sand();
  const double p0 = 2e3, gamma_dot = 10.0;
  // Creep: a correction of gamma_dot / 0.3 makes the material flow at mu = 0.3, below mu_s = 0.5,
  // where its local fluidity is 0.
  EXPECT_NEAR(steady_shear_ratio(model, gamma_dot, p0, gamma_dot / 0.3), 0.3, 1e-9);
  // A negative correction (a flowing point beside slower material) raises mu above the local law's.
  const double k = rate_scale(p0);
  const double c = -0.3 * k;
  const double expected = (gamma_dot + k * std::sin(phi)) / (k + c);
  EXPECT_NEAR(steady_shear_ratio(model, gamma_dot, p0, c), expected, 1e-9);
  EXPECT_GT(expected, std::sin(phi) + beads.local_slope * gamma_dot * beads.grain_diameter /
                                          std::sqrt(confinement(p0) / density));
}

TEST(NonlocalFluidity, AShearFasterThanTheLocalLawAllowsWithinTheCutOffIsHeldAtTheCutOff) {
  // The local law would give mu = mu_s + b I = 1.65 at p0 = 1 kPa and 1000 1/s (I = 1.22): in simple
  // shear sigma_1 = -p0 + tau beyond the cut-off t = min(0, c cot(phi)) = 0. The return holds the
  // largest principal stress at t, so tau = p0 + t = p0: sigma_xz / P = p0 / (p0 + c cot(phi)).
  // (The Mohr-Coulomb return would hold it at mu_s = 0.5: slower shear, more friction.)
  const double p0 = 1e3;
  EXPECT_NEAR(steady_shear_ratio(fluid_sand(), 1000.0, p0, 0.0), p0 / confinement(p0), 1e-9);
  // Just below the cut-off the local law holds: mu = 0.95 at I = 0.48 (gamma_dot = 393 1/s).
  const double inertial_number = 0.45 / beads.local_slope;
  const double gamma_dot = inertial_number * std::sqrt(confinement(p0) / density) / beads.grain_diameter;
  EXPECT_NEAR(steady_shear_ratio(fluid_sand(), gamma_dot, p0, 0.0), 0.95, 1e-9);
}

TEST(NonlocalFluidity, AStateThatDoesNotFlowIsStillHeldWithinTheCutOff) {
  // Barely confined (P = 2.2 Pa with c cot(phi) = 1.73 Pa, so the mean stress is -0.47 Pa) and below
  // mu_s (tau / P = 0.41): no flow, but sigma_1 = mean + tau = -0.47 + 0.9 > t = 0 would pass the
  // cut-off. The deviator is scaled to sigma_1 = t: tau = -mean exactly (the deviator is xz alone).
  const double mean = cohesion / std::tan(phi) - 2.2;
  const MaterialState state{{mean, mean, 0.9, mean}, 0.0};
  const MaterialState held = update_with_fluidity(fluid_sand(), density, state, {}, 1e-5, 0.0);
  EXPECT_NEAR(held.sigma.xz, -mean, 1e-12);
  EXPECT_NEAR(held.sigma.trace(), 3.0 * mean, 1e-12);
}

TEST(NonlocalFluidity, AMaterialWithoutItOrAStateInTensionGivesTheMohrCoulombUpdate) {
  const MaterialState state{{-2e3, -1e3, 300.0, -1.5e3}, 0.01};
  const Sym3 d_eps{-2e-4, 1e-4, 3e-4, 0.0};
  const auto same = [](const OpeningUpdate& a, const OpeningUpdate& b) {
    EXPECT_EQ(a.state.sigma.xx, b.state.sigma.xx);
    EXPECT_EQ(a.state.sigma.zz, b.state.sigma.zz);
    EXPECT_EQ(a.state.sigma.xz, b.state.sigma.xz);
    EXPECT_EQ(a.state.sigma.yy, b.state.sigma.yy);
    EXPECT_EQ(a.state.eps_p, b.state.eps_p);
    EXPECT_EQ(a.opening, b.opening);
  };
  // No [material.nonlocal]: the correction is ignored.
  same(update_with_opening(sand(), state, 0.0, d_eps),
       update_with_opening(sand(), density, state, 0.0, d_eps, 1e-5, 7.0));
  // Pulled apart (a trial beyond the cut-off): the Mohr-Coulomb return to it, and its opening.
  const Sym3 pull{2e-3, 2e-3, 0.0, 0.0};
  same(update_with_opening(sand(), state, 0.0, pull),
       update_with_opening(fluid_sand(), density, state, 0.0, pull, 1e-5, 7.0));
}

TEST(NonlocalFluidity, StressRatioLocalFluidityAndLength) {
  // sigma = -P0 I + s with s only xz = 300 Pa: tau = 300, P = 1000 + c cot(phi).
  const StressRatio ratio = stress_ratio({-1e3, -1e3, 300.0, -1e3}, cohesion, phi);
  EXPECT_NEAR(ratio.shear, 300.0, 1e-12);
  EXPECT_NEAR(ratio.confinement, confinement(1e3), 1e-12);
  EXPECT_NEAR(ratio.mu, 300.0 / confinement(1e3), 1e-15);
  EXPECT_NEAR(ratio.static_mu, 0.5, 1e-15);
  EXPECT_EQ(local_fluidity(beads, ratio, density), 0.0);  // below mu_s
  const StressRatio fast = stress_ratio({-1e3, -1e3, 700.0, -1e3}, cohesion, phi);
  EXPECT_NEAR(local_fluidity(beads, fast, density), rate_scale(1e3) * (fast.mu - 0.5) / fast.mu, 1e-9);
  // xi = A d / sqrt(|mu - mu_s|), and at most 10 A d. The inverse squares are of order 1e4-1e6
  // per m2 (A d = 0.48 mm): 1e-6 is below 1e-10 of them, rounding of the few operations on each side.
  const double length = beads.amplitude * beads.grain_diameter;
  EXPECT_NEAR(inverse_square_length(beads, fast), (fast.mu - 0.5) / (length * length), 1e-6);
  const StressRatio at_static = stress_ratio({-1e3, -1e3, 0.5 * confinement(1e3), -1e3}, cohesion, phi);
  EXPECT_NEAR(inverse_square_length(beads, at_static), 0.01 / (length * length), 1e-6);
  EXPECT_EQ(stress_ratio({10.0, 10.0, 0.0, 10.0}, cohesion, phi).mu, 0.0);  // in tension: not confined
}

TEST(NonlocalFluidity, ValidationNamesTheFault) {
  EXPECT_THROW(with_nonlocal_fluidity(sand(), {-1e-3, 0.48, 0.9377}), std::invalid_argument);
  EXPECT_THROW(with_nonlocal_fluidity(sand(), {1e-3, 0.0, 0.9377}), std::invalid_argument);
  EXPECT_THROW(with_nonlocal_fluidity(sand(), {1e-3, 0.48, 0.0}), std::invalid_argument);
  EXPECT_THROW(with_nonlocal_fluidity(make_mohr_coulomb(E, nu, 1e3, 0.0, 0.0, 0.0), beads), std::invalid_argument);
  try {
    with_nonlocal_fluidity(with_inertial_friction(sand(), {1e-3, 0.26, 0.279}), beads);
    ADD_FAILURE() << "mu(I) beside the fluidity was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("mu(I)"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace runout
