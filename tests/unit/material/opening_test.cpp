// The opening and closing of a granular material at the tension cut-off (update_with_opening,
// docs/theory.md "Opening and closing"), against closed forms of isotropic Hooke's law in plane
// strain: lambda = E nu / ((1 + nu)(1 - 2 nu)), G = E / (2 (1 + nu)), K = lambda + 2 G / 3. An
// in-plane isotropic strain (e, e, 0) gives sigma_xx = sigma_zz = 2 (lambda + G) e and
// sigma_yy = 2 lambda e.
#include "material/material.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <ostream>
#include <string>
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

// At a corner of the cone and the cut-off the cone's flow dilates (psi > 0) and the cut-off's opens;
// only the latter is an opening. For a trial with principal axes x, z, y (no shear, so trial_i =
// sigma_i + lambda tr(d_eps) + 2 G d_eps_i), the cut-off's multipliers follow from the principal
// values AT the cut-off (docs/theory.md, the table of returns): Delta = trial - returned, D n13 =
// (A, B, C), and the cone's multipliers taken out of Delta at t leave the cut-offs' stress
// multipliers, whose plastic strain is D^-1 e_i, volumetric 1 / (3K) each. The code takes the cone's
// share from the values below t instead (cone_dilation), so the two paths check each other.
struct CornerCase {
  Sym3 start;     // principal stress at the start (xx, zz, 0, yy)
  Sym3 d_eps;     // principal strain increment (xx, zz, 0, 0)
  ReturnRegion region;
};

void PrintTo(const CornerCase& corner, std::ostream* out) { *out << to_string(corner.region); }

class CornerOpening : public ::testing::TestWithParam<CornerCase> {};

TEST_P(CornerOpening, OnlyTheCutOffsFlowOpensNotTheConesDilation) {
  const double t = 1e3;
  const double c = 10e3;
  const double phi = 30.0 * degree;
  const double psi = 10.0 * degree;
  const MohrCoulomb rock = make_mohr_coulomb(E, nu, c, phi, psi, t);
  const CornerCase& corner = GetParam();
  const MaterialState start{corner.start, 0.0};
  ASSERT_EQ(update_with_tangent(rock, start, corner.d_eps).region, corner.region);

  const double s_star = ((1.0 + std::sin(phi)) * t - 2.0 * c * std::cos(phi)) / (1.0 - std::sin(phi));
  const double A = 2.0 * lambda * std::sin(psi) + 2.0 * G * (1.0 + std::sin(psi));
  const double B = 2.0 * lambda * std::sin(psi);
  const double C = 2.0 * lambda * std::sin(psi) - 2.0 * G * (1.0 - std::sin(psi));
  const double volumetric = corner.d_eps.trace();
  std::array<double, 3> trial{corner.start.xx + lambda * volumetric + 2.0 * G * corner.d_eps.xx,
                              corner.start.zz + lambda * volumetric + 2.0 * G * corner.d_eps.zz,
                              corner.start.yy + lambda * volumetric};
  std::sort(trial.begin(), trial.end(), std::greater<>());
  double cut_off_multipliers = 0.0;  // stress
  double cone_multipliers = 0.0;     // strain
  switch (corner.region) {
    case ReturnRegion::tension_main_corner: {  // (t, trial_2 - gamma_a B, s*)
      const double gamma_a = (trial[2] - s_star) / C;
      cut_off_multipliers = trial[0] - t - gamma_a * A;
      cone_multipliers = gamma_a;
      break;
    }
    case ReturnRegion::tension_extension_corner: {  // (t, s*, s*): cones 13 and 12
      const double d2 = trial[1] - s_star;
      const double d3 = trial[2] - s_star;
      const double gamma_a = (B * d2 - C * d3) / (B * B - C * C);
      const double gamma_c = (B * d3 - C * d2) / (B * B - C * C);
      cut_off_multipliers = trial[0] - t - A * (gamma_a + gamma_c);
      cone_multipliers = gamma_a + gamma_c;
      break;
    }
    case ReturnRegion::tension_compression_corner: {  // (t, t, s*): cones 13 and 23, D n23 = (B, A, C)
      // Each cut-off's multiplier alone is not unique here; their sum is: the cones' sum is
      // Delta_3 / C, and the values at t take (A + B) of it.
      const double gammas = (trial[2] - s_star) / C;
      cut_off_multipliers = (trial[0] - t) + (trial[1] - t) - (A + B) * gammas;
      cone_multipliers = gammas;
      break;
    }
    default: FAIL() << "not a corner of the cone and the cut-off";
  }
  ASSERT_GT(cut_off_multipliers, 0.0);
  const double cut_off_opening = cut_off_multipliers / (3.0 * K);
  const double cone_volume = 2.0 * std::sin(psi) * cone_multipliers;
  // Strains of 1e-3 to 1e-2 through a principal decomposition: rounding of a few 1e-18; the two
  // paths differ by the cancellation in the multipliers (stresses of 1e5 Pa, over 3K = 2.5e7 Pa):
  // about 1e-15 of a strain. 1e-13 is far below the cone's share, so the check can fail.
  constexpr double tolerance = 1e-13;
  ASSERT_GT(cone_volume, 1e6 * tolerance);
  const OpeningUpdate opened = update_with_opening(ConstitutiveModel{rock}, start, 0.0, corner.d_eps);
  EXPECT_NEAR(opened.opening, cut_off_opening, tolerance);
  EXPECT_NEAR(cone_dilation(rock, start, corner.d_eps, opened.state), cone_volume, tolerance);
}

INSTANTIATE_TEST_SUITE_P(
    Corners, CornerOpening,
    ::testing::Values(
        // Admissible starting states (sigma_1 <= t, f_13 <= 0), stretched along z and shortened along x.
        CornerCase{Sym3{-40e3, -40e3, 0.0, -5e3}, Sym3{-1e-3, 3.5e-3, 0.0, 0.0}, ReturnRegion::tension_main_corner},
        CornerCase{Sym3{-35e3, -35e3, 0.0, -10e3}, Sym3{-1.5e-3, 4e-3, 0.0, 0.0},
                   ReturnRegion::tension_compression_corner},
        CornerCase{Sym3{-20e3, -20e3, 0.0, -35e3}, Sym3{-3e-3, 4e-3, 0.0, 0.0},
                   ReturnRegion::tension_extension_corner}),
    [](const ::testing::TestParamInfo<CornerCase>& info) { return std::string(to_string(info.param.region)); });

}  // namespace
}  // namespace runout
