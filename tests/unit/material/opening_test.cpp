// The opening and closing of a granular material at the tension cut-off (update_with_opening,
// docs/theory.md "Opening and closing"), against closed forms of isotropic Hooke's law in plane
// strain: lambda = E nu / ((1 + nu)(1 - 2 nu)), G = E / (2 (1 + nu)), K = lambda + 2 G / 3. An
// in-plane isotropic strain (e, e, 0) gives sigma_xx = sigma_zz = 2 (lambda + G) e and
// sigma_yy = 2 lambda e.
#include "material/material.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace runout {
namespace {

constexpr double E = 10e6;
constexpr double nu = 0.3;
constexpr double lambda = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
constexpr double G = E / (2.0 * (1.0 + nu));
constexpr double K = lambda + 2.0 * G / 3.0;
constexpr double degree = std::numbers::pi / 180.0;

// A dry granular material as in the step collapse: c = 1 Pa, phi = 30 deg, psi = 0, no tension
// (t = min(0, c cot phi) = 0).
ConstitutiveModel sand() { return make_mohr_coulomb(E, nu, 1.0, 30.0 * degree, 0.0, 0.0); }

Sym3 isotropic_in_plane(double e) { return {e, e, 0.0, 0.0}; }

// Rounding: the stresses come out of a principal decomposition and back, a few ulps of the trial
// stress (here up to 2 (lambda + G) 2e-3 = 4e4 Pa): 1e-9 Pa is far below anything the model does.
constexpr double stress_tolerance = 1e-9;
// The opening is a sum of strains of 1e-3: rounding of 1e-18; 1e-15 leaves room for the trace.
constexpr double strain_tolerance = 1e-15;

TEST(Opening, PullingApartOpensTheWholeVolumetricStrainAtNoStress) {
  const double e = 1e-3;
  const OpeningUpdate pulled = update_with_opening(sand(), MaterialState{}, 0.0, isotropic_in_plane(e));
  // The trial (2 (lambda + G) e, twice, and 2 lambda e) is all tension: the return is the apex, 0.
  EXPECT_NEAR(pulled.state.sigma.xx, 0.0, stress_tolerance);
  EXPECT_NEAR(pulled.state.sigma.zz, 0.0, stress_tolerance);
  EXPECT_NEAR(pulled.state.sigma.yy, 0.0, stress_tolerance);
  EXPECT_NEAR(pulled.opening, 2.0 * e, strain_tolerance);
}

TEST(Opening, CompressionClosesTheOpeningBeforeItLoadsTheGrains) {
  const double e = 1e-3;
  const ConstitutiveModel model = sand();
  const OpeningUpdate pulled = update_with_opening(model, MaterialState{}, 0.0, isotropic_in_plane(e));
  // Half of it back: the grains do not touch yet, the stress stays 0, half the opening is left.
  const OpeningUpdate half = update_with_opening(model, pulled.state, pulled.opening, isotropic_in_plane(-0.5 * e));
  EXPECT_NEAR(half.state.sigma.xx, 0.0, stress_tolerance);
  EXPECT_NEAR(half.state.sigma.yy, 0.0, stress_tolerance);
  EXPECT_NEAR(half.opening, e, strain_tolerance);
  // The plain return has no memory of the parting: the same half step compresses at once, by
  // 2 (lambda + G) e / 2; this is what the opening changes.
  const MaterialState plain = update(model, pulled.state, isotropic_in_plane(-0.5 * e));
  EXPECT_NEAR(plain.sigma.xx, -(lambda + G) * e, 1e-9 * (lambda + G) * e);
  // A step of -e on each axis closes the remaining e of volume, and the last -e/2 a side loads
  // the grains elastically from zero (the state it reaches lies inside the cone: sigma_1 - sigma_3
  // = G e/2 against (sigma_1 + sigma_3) sin(phi) of (2 lambda + G) e/4).
  const OpeningUpdate closed = update_with_opening(model, half.state, half.opening, isotropic_in_plane(-e));
  EXPECT_NEAR(closed.opening, 0.0, strain_tolerance);
  EXPECT_NEAR(closed.state.sigma.xx, -(lambda + G) * e, 1e-9 * (lambda + G) * e);
  EXPECT_NEAR(closed.state.sigma.zz, -(lambda + G) * e, 1e-9 * (lambda + G) * e);
  EXPECT_NEAR(closed.state.sigma.yy, -lambda * e, 1e-9 * lambda * e);
  EXPECT_EQ(closed.state.eps_p, pulled.state.eps_p);  // closing is not plastic flow
}

TEST(Opening, ATensileStrengthIsReachedElasticallyAndOnlyTheRestOpens) {
  // A cohesive material with a cut-off t = 5 kPa. The in-plane stretch takes sigma_xx = sigma_zz
  // past t while sigma_yy = 2 lambda e stays below it: the cut-off truncates the two in-plane
  // values to t (its flow is along the principal axes), sigma_yy stays, and the state is inside
  // the cone. The elastic volumetric strain is then tr(sigma) / 3K, and the rest opens.
  const double t = 5e3;
  const ConstitutiveModel rock = make_mohr_coulomb(E, nu, 20e3, 30.0 * degree, 10.0 * degree, t);
  const double e = 1.5 * t / (2.0 * (lambda + G));
  ASSERT_LT(2.0 * lambda * e, t);
  const OpeningUpdate pulled = update_with_opening(rock, MaterialState{}, 0.0, isotropic_in_plane(e));
  EXPECT_NEAR(pulled.state.sigma.xx, t, 1e-9 * t);
  EXPECT_NEAR(pulled.state.sigma.zz, t, 1e-9 * t);
  EXPECT_NEAR(pulled.state.sigma.yy, 2.0 * lambda * e, 1e-9 * t);
  EXPECT_NEAR(pulled.opening, 2.0 * e - (2.0 * t + 2.0 * lambda * e) / (3.0 * K), strain_tolerance);
  EXPECT_GT(pulled.opening, 0.2 * e);  // not a rounding remainder
}

TEST(Opening, DilationInShearIsNotAnOpening) {
  // Confined at 100 kPa and sheared hard: the return lands on the cone, far from the cut-off, and
  // with psi = 10 deg the plastic flow dilates; that dilation is the model's, not a parting.
  const ConstitutiveModel dilatant = make_mohr_coulomb(E, nu, 1.0, 30.0 * degree, 10.0 * degree, 0.0);
  const MaterialState confined{Sym3{-1e5, -1e5, 0.0, -1e5}, 0.0};
  const Sym3 shear{1e-2, -1e-2, 0.0, 0.0};
  const OpeningUpdate sheared = update_with_opening(dilatant, confined, 0.0, shear);
  const double plastic_dilation = shear.trace() - (sheared.state.sigma.trace() - confined.sigma.trace()) / (3.0 * K);
  EXPECT_GT(plastic_dilation, 1e-4);  // the shear did dilate (so the check below can fail)
  EXPECT_EQ(sheared.opening, 0.0);
  EXPECT_GT(sheared.state.eps_p, 0.0);
}

TEST(Opening, AnElasticMaterialNeverOpens) {
  const ConstitutiveModel elastic = LinearElastic{E, nu};
  const OpeningUpdate pulled = update_with_opening(elastic, MaterialState{}, 0.0, isotropic_in_plane(1e-3));
  EXPECT_EQ(pulled.opening, 0.0);
  EXPECT_NEAR(pulled.state.sigma.xx, 2.0 * (lambda + G) * 1e-3, 1e-9 * (lambda + G));
  EXPECT_EQ(tension_limit(elastic, 0.0), std::numeric_limits<double>::infinity());
}

TEST(Opening, APointOpenedToTheLimitIsSeparatedAndCarriesNoStress) {
  // A cohesive material (c = 20 kPa, t = 5 kPa) holding stress, opened to max_opening (twice the
  // volume it parted from): separated. A shear then loads nothing, a stretch only opens it further,
  // and a compression first closes it, from zero stress.
  const double t = 5e3;
  const ConstitutiveModel rock = make_mohr_coulomb(E, nu, 20e3, 30.0 * degree, 0.0, t);
  const MaterialState held{Sym3{t, -1e4, 0.0, -5e3}, 0.02};
  const Sym3 shear{1e-3, -1e-3, 2e-3, 0.0};
  const OpeningUpdate sheared = update_with_opening(rock, held, max_opening, shear);
  EXPECT_EQ(sheared.state.sigma.xx, 0.0);
  EXPECT_EQ(sheared.state.sigma.zz, 0.0);
  EXPECT_EQ(sheared.state.sigma.xz, 0.0);
  EXPECT_EQ(sheared.state.sigma.yy, 0.0);
  EXPECT_EQ(sheared.state.eps_p, held.eps_p);
  EXPECT_EQ(sheared.opening, max_opening);
  const OpeningUpdate stretched = update_with_opening(rock, sheared.state, max_opening, isotropic_in_plane(1e-3));
  EXPECT_EQ(stretched.state.sigma.xx, 0.0);
  EXPECT_NEAR(stretched.opening, max_opening + 2e-3, strain_tolerance);
  // Compressed by -1e-3 a side: 2e-3 of the opening closes, at zero stress (the state it starts
  // from), and the point is no longer separated.
  const OpeningUpdate closing = update_with_opening(rock, sheared.state, max_opening, isotropic_in_plane(-1e-3));
  EXPECT_NEAR(closing.opening, max_opening - 2e-3, strain_tolerance);
  EXPECT_NEAR(closing.state.sigma.xx, 0.0, stress_tolerance);
  EXPECT_NEAR(closing.state.sigma.yy, 0.0, stress_tolerance);
  // Just below the limit, the same shear loads the grains: the contrast the rule makes. Elastic
  // trial 2 G (1e-3, -1e-3, 2e-3) on top of the held stress; the state it reaches is on or inside
  // the cone, and its shear is nonzero either way.
  const OpeningUpdate below = update_with_opening(rock, held, max_opening - 1e-3, shear);
  EXPECT_GT(std::abs(below.state.sigma.xz), 1e3);
}

}  // namespace
}  // namespace runout
