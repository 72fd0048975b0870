// Incremental kinematics of the objective stress update: closed-form polar decomposition, the
// in-plane rotation of a stress, the increment DU - I and F-bar.
#include "core/kinematics.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>  // determinant()

#include <cmath>
#include <random>

namespace runout {
namespace {

Mat2 rotation_by(double angle) {
  Mat2 r;
  r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  return r;
}

TEST(Kinematics, PolarDecompositionRecoversAKnownRotationAndStretch) {
  // F = R(theta) U for a known symmetric positive definite U, angles over the whole circle
  // (theta near pi too: the closed form has no branch there). Rounding only: 1e-12.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-3.14, 3.14);
  std::uniform_real_distribution<double> stretch(0.5, 1.5);
  std::uniform_real_distribution<double> shear(-0.3, 0.3);
  for (int sample = 0; sample < 1000; ++sample) {
    Mat2 u;
    const double off = shear(rng);
    u << stretch(rng), off, off, stretch(rng);
    ASSERT_GT(u.determinant(), 0.0);
    const Mat2 r = rotation_by(sample == 0 ? 3.1415926 : angle(rng));
    const PolarDecomposition polar = polar_decompose(r * u);
    EXPECT_LE((polar.rotation - r).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LE((polar.stretch - u).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(polar.stretch(0, 1), polar.stretch(1, 0));
    EXPECT_NEAR(polar.rotation.determinant(), 1.0, 1e-14);
  }
}

TEST(Kinematics, SimpleShearHasTheKnownStretch) {
  // F = [1 g; 0 1]: tan(theta) = -g / 2 and U = [2 g; g 2 + g^2] / sqrt(4 + g^2).
  const double g = 0.4;
  Mat2 f;
  f << 1.0, g, 0.0, 1.0;
  const double root = std::sqrt(4.0 + g * g);
  const ObjectiveIncrement increment = objective_increment(f);
  EXPECT_NEAR(increment.d_eps.xx, 2.0 / root - 1.0, 1e-15);
  EXPECT_NEAR(increment.d_eps.zz, (2.0 + g * g) / root - 1.0, 1e-15);
  EXPECT_NEAR(increment.d_eps.xz, g / root, 1e-15);
  EXPECT_EQ(increment.d_eps.yy, 0.0);
  EXPECT_NEAR(std::atan2(increment.rotation(1, 0), increment.rotation(0, 0)), std::atan(-g / 2.0), 1e-15);
}

TEST(Kinematics, RigidRotationGivesNoStrainAndTurnsTheStress) {
  // dF = R: d_eps = 0, rotation = R. A uniaxial sigma_xx turned by 90 degrees becomes sigma_zz,
  // by 45 degrees splits into xx = zz = xz = sigma / 2; yy is untouched.
  const Mat2 r = rotation_by(0.3);
  const ObjectiveIncrement increment = objective_increment(r);
  EXPECT_LE((increment.rotation - r).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(increment.d_eps.xx, 0.0, 1e-15);
  EXPECT_NEAR(increment.d_eps.zz, 0.0, 1e-15);
  EXPECT_NEAR(increment.d_eps.xz, 0.0, 1e-15);
  const Sym3 uniaxial{-100.0, 0.0, 0.0, -30.0};
  const Sym3 quarter = rotate(uniaxial, rotation_by(std::acos(0.0)));
  EXPECT_NEAR(quarter.xx, 0.0, 1e-12);
  EXPECT_NEAR(quarter.zz, -100.0, 1e-12);
  EXPECT_NEAR(quarter.xz, 0.0, 1e-12);
  EXPECT_EQ(quarter.yy, -30.0);
  const Sym3 eighth = rotate(uniaxial, rotation_by(std::atan(1.0)));
  EXPECT_NEAR(eighth.xx, -50.0, 1e-12);
  EXPECT_NEAR(eighth.zz, -50.0, 1e-12);
  EXPECT_NEAR(eighth.xz, -50.0, 1e-12);
}

TEST(Kinematics, StretchIncrementIsTheStrain) {
  // dF = R diag(1 + a, 1 + b): d_eps = (a, b, 0), whatever R.
  Mat2 stretch = Mat2::Zero();
  stretch(0, 0) = 1.0 + 2e-3;
  stretch(1, 1) = 1.0 - 5e-3;
  const ObjectiveIncrement increment = objective_increment(rotation_by(-1.1) * stretch);
  EXPECT_NEAR(increment.d_eps.xx, 2e-3, 1e-15);
  EXPECT_NEAR(increment.d_eps.zz, -5e-3, 1e-15);
  EXPECT_NEAR(increment.d_eps.xz, 0.0, 1e-15);
}

TEST(Kinematics, FbarTakesTheCellVolumeChangeAndKeepsTheIsochoricPart) {
  Mat2 f;
  f << 1.01, 0.02, -0.005, 0.97;
  const double cell_j = 0.995;
  const Mat2 bar = fbar(f, cell_j);
  EXPECT_NEAR(bar.determinant(), cell_j, 1e-15);
  // Isochoric parts equal: F / sqrt(det F) in two dimensions.
  EXPECT_LE((bar / std::sqrt(bar.determinant()) - f / std::sqrt(f.determinant())).cwiseAbs().maxCoeff(), 1e-15);
  // A point whose J is the cell's is left alone.
  EXPECT_LE((fbar(f, f.determinant()) - f).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Kinematics, AnOpeningBeyondTheLimitIsTakenOutOfTheVolume) {
  Mat2 f;
  f << 3.0, 0.4, -0.2, 2.5;
  const Mat2 before = f;
  // Opened 1.5 (a volume e^1.5 = 4.5 times that parted from), held at ln 2: e^-(1.5 - ln 2) goes,
  // in plane and isotropically, so the shape F / sqrt(det F) stays. Rounding only: 1e-13.
  const double limit = std::log(2.0);
  double opening = 1.5;
  limit_opening(f, opening, limit);
  EXPECT_EQ(opening, limit);
  EXPECT_NEAR(f.determinant(), before.determinant() * 2.0 * std::exp(-1.5), 1e-13 * before.determinant());
  EXPECT_LE((f / std::sqrt(f.determinant()) - before / std::sqrt(before.determinant())).cwiseAbs().maxCoeff(), 1e-13);
  // At or below the limit nothing changes, bit for bit.
  for (const double below : {0.0, 0.3, limit}) {
    Mat2 g = before;
    double o = below;
    limit_opening(g, o, limit);
    EXPECT_EQ(o, below);
    EXPECT_TRUE(g == before);
  }
}

}  // namespace
}  // namespace runout
