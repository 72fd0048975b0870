// Mohr-Coulomb parameters: softening law, effective cut-off, yield function, validation.
#include "material/material.hpp"
#include "unit/material/mohr_coulomb_support.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace runout {
namespace {

using test::degrees;

const MohrCoulomb softening = with_softening(make_mohr_coulomb(50e6, 0.3, 20e3, degrees(38.0), degrees(6.0), 1e9),
                                             2e3, degrees(30.0), 0.0, 0.04);

TEST(MohrCoulombParameters, SofteningIsLinearThenConstant) {
  // Initial values at eps_p = 0, residual ones at and beyond the reference strain 0.04,
  // linear between: at 0.01 a quarter of the way.
  const StrengthAt initial = strength_at(softening, 0.0);
  EXPECT_EQ(initial.cohesion, 20e3);
  EXPECT_EQ(initial.friction_angle, degrees(38.0));
  EXPECT_EQ(initial.dilatancy_angle, degrees(6.0));
  for (double beyond : {0.04, 0.05, 1.0}) {
    const StrengthAt residual = strength_at(softening, beyond);
    EXPECT_NEAR(residual.cohesion, 2e3, 1e-9);
    EXPECT_NEAR(residual.friction_angle, degrees(30.0), 1e-15);
    EXPECT_NEAR(residual.dilatancy_angle, 0.0, 1e-15);
  }
  const StrengthAt quarter = strength_at(softening, 0.01);
  EXPECT_NEAR(quarter.cohesion, 20e3 - 0.25 * 18e3, 1e-9);
  EXPECT_NEAR(quarter.friction_angle, degrees(38.0 - 0.25 * 8.0), 1e-15);
  EXPECT_NEAR(quarter.dilatancy_angle, degrees(6.0 - 0.25 * 6.0), 1e-15);
  // Without softening the residual fields are never read.
  const MohrCoulomb plain = make_mohr_coulomb(50e6, 0.3, 20e3, degrees(38.0), 0.0, 0.0);
  EXPECT_EQ(strength_at(plain, 5.0).cohesion, 20e3);
}

TEST(MohrCoulombParameters, CutOffIsCappedAtTheApex) {
  // t = min(t_input, c cot(phi)); the apex moves as c and phi soften.
  EXPECT_NEAR(effective_tension_cutoff(softening, 0.0), 20e3 / std::tan(degrees(38.0)), 1e-8);
  EXPECT_NEAR(effective_tension_cutoff(softening, 0.1), 2e3 / std::tan(degrees(30.0)), 1e-8);
  EXPECT_EQ(effective_tension_cutoff(make_mohr_coulomb(50e6, 0.3, 20e3, degrees(38.0), 0.0, 1e3), 0.0), 1e3);
  EXPECT_EQ(effective_tension_cutoff(make_mohr_coulomb(50e6, 0.3, 20e3, 0.0, 0.0, 7e3), 0.0), 7e3);  // Tresca
}

TEST(MohrCoulombParameters, YieldFunctionIsTheLargerOfMohrCoulombAndCutOff) {
  const MohrCoulomb model = make_mohr_coulomb(50e6, 0.3, 10e3, degrees(30.0), 0.0, 2e3);
  // sigma = (0, -10, -30) kPa with yy = -10 kPa: f = 30 + (-30)(0.5) - 2 (10)(cos 30) = -2.3205 kPa;
  // sigma_1 - t = -2 kPa is larger.
  EXPECT_NEAR(yield_function(model, {{0.0, -30e3, 0.0, -10e3}, 0.0}), -2e3, 1e-9);
  // sigma = (-10, -60, -20) kPa: f = 50 - 35 - 17.3205 = -2.3205 kPa, sigma_1 - t = -12 kPa.
  EXPECT_NEAR(yield_function(model, {{-10e3, -60e3, 0.0, -20e3}, 0.0}), 15e3 - 20e3 * std::cos(degrees(30.0)), 1e-9);
}

TEST(MohrCoulombParameters, ValidationNamesTheFault) {
  const auto invalid = [](MohrCoulomb m) {
    try {
      validate(m);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  const MohrCoulomb good = make_mohr_coulomb(50e6, 0.3, 10e3, degrees(30.0), degrees(5.0), 0.0);
  MohrCoulomb m = good;
  m.cohesion = -1.0;
  EXPECT_NE(invalid(m).find("cohesion"), std::string::npos);
  m = good;
  m.dilatancy_angle = degrees(31.0);  // psi > phi
  EXPECT_NE(invalid(m).find("dilatancy"), std::string::npos);
  m = good;
  m.dilatancy_angle = m.residual_dilatancy_angle = degrees(20.0);  // (1 + 0.6) sin 20 = 0.547 > 0.4
  EXPECT_NE(invalid(m).find("1 - 2 nu"), std::string::npos);
  m = good;
  // nu < 0: the cut-off's truncation would create energy (sigma : C^-1 (trial - sigma) = -0.17
  // J/m3 for a return to the cut-off at nu = -0.3; docs/theory.md, "Tension cut-off", (3)).
  m.poisson_ratio = -0.3;
  EXPECT_NE(invalid(m).find("Poisson's ratio must be >= 0"), std::string::npos);
  m = good;
  m.tension_cutoff = -1.0;
  EXPECT_NE(invalid(m).find("tension"), std::string::npos);
  m = good;
  m.friction_angle = m.residual_friction_angle = degrees(90.0);
  EXPECT_NE(invalid(m).find("friction"), std::string::npos);
  m = good;
  m.cohesion = m.residual_cohesion = 0.0;
  m.friction_angle = m.residual_friction_angle = m.dilatancy_angle = m.residual_dilatancy_angle = 0.0;
  EXPECT_NE(invalid(m).find("strength"), std::string::npos);
  EXPECT_EQ(invalid(good), "");
  EXPECT_THROW(make_mohr_coulomb(-1.0, 0.3, 10e3, 0.5, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(validate(ConstitutiveModel{m}), std::invalid_argument);
}

TEST(MohrCoulombParameters, CellSizeRegularisation) {
  // Halving the cell doubles the softening strain (same work per unit area of the band).
  EXPECT_NEAR(scaled_softening_strain(0.02, 0.01, 0.005), 0.04, 1e-15);
}

}  // namespace
}  // namespace runout
