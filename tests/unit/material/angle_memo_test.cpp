// The memo of a material's angles (material/angle_memo.hpp) must give exactly what std::sin,
// std::cos and std::tan give, whichever angles came before: results may not depend on it.
#include "material/angle_memo.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace runout {
namespace {

void expect_exact(detail::AngleMemo& memo, double angle) {
  const detail::AngleFunctions f = memo(angle);
  EXPECT_EQ(f.sine, std::sin(angle)) << angle;
  EXPECT_EQ(f.cosine, std::cos(angle)) << angle;
  EXPECT_EQ(f.tangent, std::tan(angle)) << angle;
}

TEST(AngleMemo, GivesTheStandardValuesForRememberedAndEvictedAngles) {
  detail::AngleMemo memo;
  // More angles than the memo holds (8), each asked twice in a row (the second from the memo),
  // then all again in the same order (each evicted by then) and in reverse (some remembered).
  std::vector<double> angles;
  for (int k = 0; k < 11; ++k) angles.push_back(0.1 + 0.07 * k);
  angles.push_back(0.0);
  for (const double angle : angles) {
    expect_exact(memo, angle);
    expect_exact(memo, angle);
  }
  for (const double angle : angles) expect_exact(memo, angle);
  for (auto it = angles.rbegin(); it != angles.rend(); ++it) expect_exact(memo, *it);
}

TEST(AngleMemo, ANotANumberAngleIsNeverTakenForARememberedOne) {
  // The empty slots hold NaN, which equals nothing; a NaN angle gives NaN, not a slot's values.
  detail::AngleMemo memo;
  const detail::AngleFunctions f = memo(std::nan(""));
  EXPECT_TRUE(std::isnan(f.sine) && std::isnan(f.cosine) && std::isnan(f.tangent));
  expect_exact(memo, 0.5);
}

}  // namespace
}  // namespace runout
