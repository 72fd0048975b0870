// Axis ticks (io/axis_ticks.hpp); expected steps worked out by hand from the 1-2-5 rule.
#include "io/axis_ticks.hpp"

#include <gtest/gtest.h>

namespace runout::io {
namespace {

TEST(AxisTicks, StepIsTheSmallestOneTwoFiveMultipleThatFits) {
  EXPECT_DOUBLE_EQ(nice_step(10.0, 5), 2.0);    // raw step 2 is itself nice
  EXPECT_DOUBLE_EQ(nice_step(1.0, 4), 0.5);     // raw 0.25: 0.2 is too small, 0.5 fits
  EXPECT_DOUBLE_EQ(nice_step(1.3, 6), 0.5);     // raw 0.217
  EXPECT_DOUBLE_EQ(nice_step(2300.0, 5), 500.0);  // raw 460
  EXPECT_DOUBLE_EQ(nice_step(0.07, 10), 0.01);  // raw 0.007
  EXPECT_DOUBLE_EQ(nice_step(9.0, 1), 10.0);    // raw 9: past 5, the next power of ten
}

TEST(AxisTicks, TicksAreTheStepsMultiplesInsideTheRange) {
  EXPECT_EQ(nice_ticks(0.0, 10.0, 5), (std::vector<double>{0.0, 2.0, 4.0, 6.0, 8.0, 10.0}));
  EXPECT_EQ(nice_ticks(-0.03, 1.27, 6), (std::vector<double>{0.0, 0.5, 1.0}));
  const auto ticks = nice_ticks(0.1, 0.7, 6);  // step 0.1: 0.1 .. 0.7, each k * 0.1
  ASSERT_EQ(ticks.size(), 7u);
  EXPECT_DOUBLE_EQ(ticks[0], 0.1);
  EXPECT_DOUBLE_EQ(ticks[6], 0.7);  // kept despite 7 * 0.1 = 0.7000000000000001
  EXPECT_TRUE(nice_ticks(1.0, 1.0, 5).empty());
}

TEST(AxisTicks, LabelsHaveTheDecimalsTheStepNeeds) {
  EXPECT_EQ(tick_label(0.15, 0.05), "0.15");
  EXPECT_EQ(tick_label(1.5, 0.5), "1.5");
  EXPECT_EQ(tick_label(1500.0, 500.0), "1500");
  EXPECT_EQ(tick_label(-2.0, 1.0), "-2");
  EXPECT_EQ(tick_label(3.0 * 0.1 - 0.3, 0.1), "0.0");  // -5.55e-17 is zero at this step
  EXPECT_EQ(tick_label(-0.0, 1.0), "0");
}

}  // namespace
}  // namespace runout::io
