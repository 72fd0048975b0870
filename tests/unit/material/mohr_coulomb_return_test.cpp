// One test per return region of the Mohr-Coulomb return with tension cut-off.
//
// Each case is built backwards, which gives its expected stress in closed form: pick the returned
// principal stress X on the facet of the admissible set that names the region (main plane, an
// edge, the cut-off, a corner), pick plastic multipliers gamma >= 0 for the flows of the planes
// that meet there, and set trial = X + sum(gamma_i D n_i) + sum(tau_j e_j): D n for a Mohr-Coulomb
// plane (n with psi for phi), the principal axis e_j for the cut-off sigma_j = t (the cut-off
// truncates). The return of that trial is X (the Kuhn-Tucker conditions hold there, and the
// regions tile stress space, so it is the only such X). The trial is then placed
// on a tensor with its out-of-plane yy at each of the three principal positions and the in-plane
// axes turned by an angle, and reached by the strain increment C^-1 : (trial - sigma_n).
#include "material/material.hpp"
#include "material/principal.hpp"
#include "unit/material/mohr_coulomb_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace runout {
namespace {

using test::degrees;
using test::Hooke;
using test::unit;

// E = 50 MPa, nu = 0.3, c = 20 kPa, phi = 30 deg, psi = 10 deg (non-associated, not zero, so that
// the dilatant terms count), t = 5 kPa, below the apex c cot(phi) = 34.6 kPa.
struct Fixture {
  Hooke hooke{50e6, 0.3};
  double cohesion = 20e3;
  double phi = degrees(30.0);
  double psi = degrees(10.0);
  double tension = 5e3;
  MohrCoulomb model() const { return make_mohr_coulomb(50e6, 0.3, cohesion, phi, psi, tension); }
  test::Strength strength() const { return {cohesion, phi, psi, tension}; }
  double sin_phi() const { return std::sin(phi); }
  double k() const { return 2.0 * cohesion * std::cos(phi); }
  // sigma_1 on the Mohr-Coulomb plane for a given sigma_3.
  double mc_major(double minor) const { return ((1.0 - sin_phi()) * minor + k()) / (1.0 + sin_phi()); }
  double s_star() const { return strength().s_star(); }
};

struct Case {
  Eigen::Vector3d returned;  // X, sorted
  Eigen::Vector3d trial;     // sorted
  ReturnRegion region;
};

// Runs the case for every position of yy and checks the returned tensor against X in the frame
// of the trial.
void expect_return(const MohrCoulomb& model, const Hooke& hooke, const Case& c, const Sym3& sigma_n) {
  // The equivalent plastic strain by its definition (docs/theory.md): sqrt(2 de : de), de the
  // deviator of C^-1 (trial - X).
  const Eigen::Vector3d plastic_strain = hooke.compliance(Eigen::Vector3d(c.trial - c.returned));
  const Eigen::Vector3d deviator = plastic_strain - plastic_strain.mean() * Eigen::Vector3d::Ones();
  const double expected_eps_p = std::sqrt(2.0 * deviator.squaredNorm());
  // Rounding of the construction and of the update: a few ulps of the largest stress, 1e-10 of it.
  const double tolerance = 1e-10 * (c.trial.cwiseAbs().maxCoeff() + 1e5);
  for (int position = 0; position < 3; ++position) {
    const double theta = 0.37;
    const Sym3 trial = test::tensor_from_principal(c.trial, position, theta);
    const Sym3 expected = test::tensor_from_principal(c.returned, position, theta);
    const Sym3 d_eps = hooke.compliance(trial - sigma_n);
    const UpdateWithTangent result = update_with_tangent(model, {sigma_n, 0.0}, d_eps);
    SCOPED_TRACE(std::string("region ") + to_string(c.region) + ", yy at position " + std::to_string(position));
    EXPECT_EQ(result.region, c.region);
    EXPECT_NEAR(result.state.sigma.xx, expected.xx, tolerance);
    EXPECT_NEAR(result.state.sigma.zz, expected.zz, tolerance);
    EXPECT_NEAR(result.state.sigma.xz, expected.xz, tolerance);
    EXPECT_NEAR(result.state.sigma.yy, expected.yy, tolerance);
    const MaterialState plain = update(model, {sigma_n, 0.0}, d_eps);  // the update without tangent agrees
    EXPECT_EQ(plain.sigma.xx, result.state.sigma.xx);
    EXPECT_EQ(plain.sigma.yy, result.state.sigma.yy);
    EXPECT_EQ(plain.eps_p, result.state.eps_p);
    // Rounding of the construction; the floor, 1e-14, is far below any strain the stresses here give (~1e-6).
    EXPECT_NEAR(result.state.eps_p, expected_eps_p, 1e-9 * expected_eps_p + 1e-14);
    // Admissible at the scale c cos(phi) + |p| (p the mean stress).
    const double scale = model.cohesion * std::cos(model.friction_angle) + std::abs(result.state.sigma.trace() / 3.0);
    EXPECT_LE(yield_function(model, result.state), 1e-10 * scale);
  }
}

const Sym3 k0_state{-50e3, -100e3, 0.0, -50e3};  // sigma_zz = -100 kPa, K0 = 0.5: admissible

class MohrCoulombReturn : public ::testing::Test, protected Fixture {
 protected:
  Eigen::Vector3d d_flow(int i, int j) const { return hooke.stiffness(strength().flow(i, j)); }
};

TEST_F(MohrCoulombReturn, AdmissibleTrialIsReturnedUnchanged) {
  // Inside the cone and below the cut-off: the update is the elastic trial C : d_eps exactly.
  const Sym3 d_eps{1e-4, -2e-4, 0.5e-4, 0.0};
  const MaterialState result = update(model(), {k0_state, 0.0}, d_eps);
  const Sym3 expected = k0_state + hooke.stiffness(d_eps);
  EXPECT_LT(yield_function(model(), result), 0.0);
  EXPECT_NEAR(result.sigma.xx, expected.xx, 1e-9);
  EXPECT_NEAR(result.sigma.zz, expected.zz, 1e-9);
  EXPECT_NEAR(result.sigma.xz, expected.xz, 1e-9);
  EXPECT_NEAR(result.sigma.yy, expected.yy, 1e-9);
  EXPECT_EQ(result.eps_p, 0.0);
  // A stress on the surface with zero increment stays put: no drift from rounding.
  const MaterialState on_surface = update(model(), {k0_state, 0.0}, Sym3{0.0, -5e-3, 0.0, 0.0});
  const MaterialState again = update(model(), on_surface, Sym3{});
  EXPECT_EQ(again.sigma.xx, on_surface.sigma.xx);
  EXPECT_EQ(again.sigma.zz, on_surface.sigma.zz);
  EXPECT_EQ(again.sigma.xz, on_surface.sigma.xz);
  EXPECT_EQ(again.sigma.yy, on_surface.sigma.yy);
  EXPECT_EQ(again.eps_p, on_surface.eps_p);
  EXPECT_EQ(update_with_tangent(model(), {k0_state, 0.0}, d_eps).region, ReturnRegion::elastic);
}

TEST_F(MohrCoulombReturn, MainPlane) {
  const Eigen::Vector3d x{mc_major(-150e3), -80e3, -150e3};
  const double gamma = 2e-3;
  const Case c{x, x + gamma * d_flow(0, 2), ReturnRegion::main_plane};
  expect_return(model(), hooke, c, k0_state);
  // Forward, as de Souza Neto et al. (2008) Box 8.4 writes it: gamma = f_trial / a, with
  // a = 4 G (1 + sin phi sin psi / 3) + 4 K sin phi sin psi, and sigma = trial - gamma D n.
  const double sp = sin_phi();
  const double ss = std::sin(psi);
  const double a = 4.0 * hooke.shear() * (1.0 + sp * ss / 3.0) + 4.0 * hooke.bulk() * sp * ss;
  const double forward_gamma = strength().f(c.trial, 0, 2) / a;
  EXPECT_NEAR(forward_gamma, gamma, 1e-12);
}

TEST_F(MohrCoulombReturn, EdgeTriaxialCompression) {
  const double major = mc_major(-150e3);
  const Eigen::Vector3d x{major, major, -150e3};
  const Case c{x, x + 2e-3 * d_flow(0, 2) + 0.5e-3 * d_flow(1, 2), ReturnRegion::edge_triaxial_compression};
  expect_return(model(), hooke, c, k0_state);
  // Forward (Box 8.5, sigma_1 = sigma_2 edge): [a, b; b, a] (gamma_a, gamma_b) = (f13, f23),
  // b = 2 G (1 - sin phi)(1 - sin psi) + 4 (K - 2G/3) sin phi sin psi.
  const double sp = sin_phi();
  const double ss = std::sin(psi);
  const double g = hooke.shear();
  const double a = 4.0 * g * (1.0 + sp * ss / 3.0) + 4.0 * hooke.bulk() * sp * ss;
  const double b = 2.0 * g * (1.0 - sp) * (1.0 - ss) + 4.0 * hooke.lambda() * sp * ss;
  const double fa = strength().f(c.trial, 0, 2);
  const double fb = strength().f(c.trial, 1, 2);
  EXPECT_NEAR((a * fa - b * fb) / (a * a - b * b), 2e-3, 1e-12);
  EXPECT_NEAR((a * fb - b * fa) / (a * a - b * b), 0.5e-3, 1e-12);
}

TEST_F(MohrCoulombReturn, EdgeTriaxialExtension) {
  const double major = mc_major(-150e3);
  const Eigen::Vector3d x{major, -150e3, -150e3};
  const Case c{x, x + 2e-3 * d_flow(0, 2) + 0.5e-3 * d_flow(0, 1), ReturnRegion::edge_triaxial_extension};
  expect_return(model(), hooke, c, k0_state);
}

TEST_F(MohrCoulombReturn, TensionPlane) {
  const Eigen::Vector3d x{tension, -10e3, -30e3};  // -30 kPa > s* = -54.3 kPa: inside the cone
  const Case c{x, x + 50e3 * unit(0), ReturnRegion::tension_plane};
  expect_return(model(), hooke, c, Sym3{});
}

TEST_F(MohrCoulombReturn, TensionEdge) {
  const Eigen::Vector3d x{tension, tension, -30e3};
  const Case c{x, x + 50e3 * unit(0) + 20e3 * unit(1), ReturnRegion::tension_edge};
  expect_return(model(), hooke, c, Sym3{});
}

TEST_F(MohrCoulombReturn, TensionMainCorner) {
  const Eigen::Vector3d x{tension, -20e3, s_star()};
  const Case c{x, x + 1e-3 * d_flow(0, 2) + 20e3 * unit(0), ReturnRegion::tension_main_corner};
  expect_return(model(), hooke, c, Sym3{});
}

TEST_F(MohrCoulombReturn, TensionCompressionCorner) {
  const Eigen::Vector3d x{tension, tension, s_star()};
  const Case c{x, x + 1e-3 * d_flow(0, 2) + 0.5e-3 * d_flow(1, 2) + 10e3 * unit(0) + 5e3 * unit(1), ReturnRegion::tension_compression_corner};
  expect_return(model(), hooke, c, Sym3{});
}

TEST_F(MohrCoulombReturn, TensionExtensionCorner) {
  const Eigen::Vector3d x{tension, s_star(), s_star()};
  const Case c{x, x + 1e-3 * d_flow(0, 2) + 0.5e-3 * d_flow(0, 1) + 15e3 * unit(0),
               ReturnRegion::tension_extension_corner};
  expect_return(model(), hooke, c, Sym3{});
}

TEST_F(MohrCoulombReturn, ApexFromSeparation) {
  // Every trial principal stress above the cut-off (separated material): all three are cut to
  // it, the hydrostatic point (t, t, t).
  const Eigen::Vector3d x{tension, tension, tension};
  const Case c{x, x + Eigen::Vector3d{100e3, 50e3, 1.0}, ReturnRegion::apex};
  expect_return(model(), hooke, c, Sym3{});
  // A large stretch of a K0 state, and a zero cut-off gives zero stress (separated points).
  const MohrCoulomb open = make_mohr_coulomb(50e6, 0.3, cohesion, phi, 0.0, 0.0);
  const MaterialState separated = update(open, {k0_state, 0.0}, Sym3{0.5, 0.7, 0.2, 0.0});
  EXPECT_EQ(separated.sigma.xx, 0.0);
  EXPECT_EQ(separated.sigma.zz, 0.0);
  EXPECT_EQ(separated.sigma.xz, 0.0);
  EXPECT_EQ(separated.sigma.yy, 0.0);
}

TEST_F(MohrCoulombReturn, ApexOfTheConeWithZeroDilatancy) {
  // t above c cot(phi) is capped at the apex. With psi = 0 the Mohr-Coulomb flows are isochoric
  // and cannot carry a hydrostatic excess; the cut-off planes take it and the stress goes to the
  // apex c cot(phi) (the textbook apex return, which divides by sin(psi), is never used).
  const MohrCoulomb capped = make_mohr_coulomb(50e6, 0.3, cohesion, phi, 0.0, 1e9);
  const double apex = cohesion / std::tan(phi);
  EXPECT_NEAR(effective_tension_cutoff(capped, 0.0), apex, 1e-9 * apex);
  const test::Strength s{cohesion, phi, 0.0, apex};
  const Eigen::Vector3d x{apex, apex, apex};
  const Case mixed{x, x + hooke.stiffness(1e-3 * s.flow(0, 2)) + 20e3 * unit(0) + 10e3 * unit(1), ReturnRegion::apex};
  expect_return(capped, hooke, mixed, Sym3{});
  const Case isotropic{x, x + 1e-3 * hooke.stiffness(Eigen::Vector3d::Ones()), ReturnRegion::apex};
  expect_return(capped, hooke, isotropic, Sym3{});
}

TEST_F(MohrCoulombReturn, ZeroDilatancyFlowIsIsochoric) {
  // psi = 0: every Mohr-Coulomb return (main plane and both edges) keeps the trace of the trial,
  // tr(sigma) = tr(trial) - 3 K tr(d eps_p) with tr(n) = 0. (The cut-off returns open the
  // material and do change the volume; the cut-off is put at the apex here to keep out of the way.)
  const MohrCoulomb isochoric = make_mohr_coulomb(50e6, 0.3, cohesion, phi, 0.0, 1e9);
  struct Load {
    Sym3 sigma_n;
    Sym3 d_eps;
    ReturnRegion region;
  };
  const std::vector<Load> loads{
      {k0_state, {0.0, 0.0, 4e-3, 0.0}, ReturnRegion::main_plane},     // simple shear
      {k0_state, {2e-3, -4e-3, 1e-3, 0.0}, ReturnRegion::main_plane},
      // in-plane isotropic extension with yy the minor stress: sigma_xx = sigma_zz = sigma_1 = sigma_2
      {{-50e3, -50e3, 0.0, -150e3}, {1e-3, 1e-3, 0.0, 0.0}, ReturnRegion::edge_triaxial_compression},
      // vertical extension of an isotropic state: sigma_xx = sigma_yy = sigma_2 = sigma_3
      {{-200e3, -200e3, 0.0, -200e3}, {0.0, 3e-3, 0.0, 0.0}, ReturnRegion::edge_triaxial_extension},
  };
  for (const Load& load : loads) {
    const Sym3 trial = load.sigma_n + hooke.stiffness(load.d_eps);
    const UpdateWithTangent result = update_with_tangent(isochoric, {load.sigma_n, 0.0}, load.d_eps);
    EXPECT_EQ(result.region, load.region);
    EXPECT_GT(result.state.eps_p, 0.0);
    // Rounding only: 1e-12 of the largest trial component.
    EXPECT_NEAR(result.state.sigma.trace(), trial.trace(), 1e-12 * 200e3);
  }
}

}  // namespace
}  // namespace runout
