// Isotropic linear elasticity in plane strain and the model-independent queries of material.hpp.
#include "material/material.hpp"
#include "unit/material/mohr_coulomb_support.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace runout {
namespace {

TEST(LinearElastic, ModuliFromYoungAndPoisson) {
  // E = 26 MPa, nu = 0.3: G = E / 2.6 = 10 MPa, K = E / 1.2 = 21.667 MPa, lambda = 15 MPa,
  // M = K + 4G/3 = E (1 - nu) / ((1 + nu)(1 - 2 nu)) = 35 MPa.
  // Tolerances: 1e-6 Pa on moduli of 1e7 Pa is 1e-13 relative, a few roundings of the divisions.
  const ConstitutiveModel model = LinearElastic{26e6, 0.3};
  EXPECT_NEAR(shear_modulus(model), 10e6, 1e-6);
  EXPECT_NEAR(bulk_modulus(model), 26e6 / 1.2, 1e-6);
  EXPECT_NEAR(lame_lambda(26e6, 0.3), 15e6, 1e-6);
  EXPECT_NEAR(p_wave_modulus(model), 26e6 * 0.7 / (1.3 * 0.4), 1e-6);
  EXPECT_NEAR(p_wave_modulus(ConstitutiveModel{make_mohr_coulomb(26e6, 0.3, 1.0, 0.5, 0.0, 0.0)}), 35e6, 1e-6);
}

TEST(LinearElastic, UniaxialStrainAndShear) {
  // eps_zz = e alone: sigma_zz = (lambda + 2G) e, sigma_xx = sigma_yy = lambda e.
  // Tensor shear eps_xz = g: sigma_xz = 2 G g. (lambda = 15 MPa, G = 10 MPa.) Tolerances: 1e-8 Pa on
  // stresses of 1e3-4e3 Pa is 1e-11 relative, the rounding of a product and a sum; 1e-6 Pa on the
  // tangent's 1e7 Pa as above.
  const LinearElastic model{26e6, 0.3};
  const MaterialState start{{-1e3, -2e3, 5e2, -1.5e3}, 0.25};
  const MaterialState result = update(model, start, Sym3{0.0, 1e-4, 2e-4, 0.0});
  EXPECT_NEAR(result.sigma.zz, -2e3 + 35e6 * 1e-4, 1e-8);
  EXPECT_NEAR(result.sigma.xx, -1e3 + 15e6 * 1e-4, 1e-8);
  EXPECT_NEAR(result.sigma.yy, -1.5e3 + 15e6 * 1e-4, 1e-8);
  EXPECT_NEAR(result.sigma.xz, 5e2 + 20e6 * 2e-4, 1e-8);
  EXPECT_EQ(result.eps_p, 0.25);  // elasticity leaves the plastic strain alone
  const UpdateWithTangent with_tangent = update_with_tangent(ConstitutiveModel{model}, start, Sym3{0.0, 1e-4, 2e-4, 0.0});
  EXPECT_EQ(with_tangent.region, ReturnRegion::elastic);
  EXPECT_NEAR(with_tangent.tangent(1, 1), 35e6, 1e-6);
  EXPECT_NEAR(with_tangent.tangent(2, 2), 20e6, 1e-6);
}

TEST(LinearElastic, EnergyDensityIsHalfStressTimesStrain) {
  // From zero stress, sigma = C : eps, so 0.5 sigma : C^-1 : sigma = 0.5 sigma : eps.
  const test::Hooke hooke{26e6, 0.3};
  const Sym3 strain{1e-4, -3e-4, 2e-4, 0.0};
  const Sym3 sigma = hooke.stiffness(strain);
  const double expected = 0.5 * (sigma.xx * strain.xx + sigma.zz * strain.zz + sigma.yy * strain.yy +
                                 2.0 * sigma.xz * strain.xz);
  EXPECT_NEAR(elastic_energy_density(ConstitutiveModel{LinearElastic{26e6, 0.3}}, sigma), expected, 1e-12 * expected);
}

TEST(LinearElastic, RejectsParametersOutOfRange) {
  EXPECT_THROW(validate(LinearElastic{0.0, 0.3}), std::invalid_argument);
  EXPECT_THROW(validate(LinearElastic{1e6, 0.5}), std::invalid_argument);
  EXPECT_THROW(validate(LinearElastic{1e6, -1.0}), std::invalid_argument);
  EXPECT_NO_THROW(validate(ConstitutiveModel{LinearElastic{1e6, 0.2}}));
}

}  // namespace
}  // namespace runout
