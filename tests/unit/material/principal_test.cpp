// The closed-form plane-strain principal decomposition against Eigen's general symmetric
// eigensolver on the full 3x3 tensor, and the rebuilding of a tensor from new principal values.
#include "material/principal.hpp"
#include "unit/material/mohr_coulomb_support.hpp"

#include <gtest/gtest.h>

#include <random>

namespace runout {
namespace {

TEST(Principal, ValuesMatchTheGeneralEigensolver) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> component(-1e5, 1e5);
  for (int sample = 0; sample < 1000; ++sample) {
    Sym3 s{component(rng), component(rng), component(rng), component(rng)};
    if (sample % 10 == 0) s.xz = 0.0, s.zz = s.xx;  // a repeated in-plane pair
    const PrincipalDecomposition p = principal_decomposition(s);
    const test::Eigen3 reference = test::eigen_decomposition(s);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(p.values[i], reference.values[i], 1e-10 * 1e5);
    EXPECT_EQ(p.values[p.out_of_plane_index], s.yy);
  }
}

TEST(Principal, ComposeKeepsTheEigenvectors) {
  // New values on the same axes: V diag(new) V^T with V from the reference eigensolver.
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> component(-1e5, 1e5);
  for (int sample = 0; sample < 1000; ++sample) {
    const Sym3 s{component(rng), component(rng), component(rng), component(rng)};
    const PrincipalDecomposition p = principal_decomposition(s);
    std::array<double, 3> values{component(rng), component(rng), component(rng)};
    std::sort(values.begin(), values.end(), std::greater<>());
    const Sym3 rebuilt = compose(p, values);
    const test::Eigen3 reference = test::eigen_decomposition(s);
    const Eigen::Matrix3d expected =
        reference.vectors * Eigen::Vector3d(values[0], values[1], values[2]).asDiagonal() * reference.vectors.transpose();
    EXPECT_NEAR(rebuilt.xx, expected(0, 0), 1e-9 * 1e5);
    EXPECT_NEAR(rebuilt.yy, expected(1, 1), 1e-9 * 1e5);
    EXPECT_NEAR(rebuilt.zz, expected(2, 2), 1e-9 * 1e5);
    EXPECT_NEAR(rebuilt.xz, expected(0, 2), 1e-9 * 1e5);
  }
  // The original values give back the tensor.
  const Sym3 s{-3e4, -7e4, 1.5e4, -5e4};
  const Sym3 same = compose(principal_decomposition(s), principal_decomposition(s).values);
  EXPECT_NEAR(same.xx, s.xx, 1e-10);
  EXPECT_NEAR(same.zz, s.zz, 1e-10);
  EXPECT_NEAR(same.xz, s.xz, 1e-10);
  EXPECT_EQ(same.yy, s.yy);
}

}  // namespace
}  // namespace runout
