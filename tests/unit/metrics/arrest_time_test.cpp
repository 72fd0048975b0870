// The arrest time t_fin (ARCHITECTURE.md "Front and stop"): the front has stopped once it advances
// by less than `advance` over every window of length `window` from then on. Closed forms for a
// front that runs at speed U until t1 and then stops, creeps, or retreats.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "metrics/deposit.hpp"

namespace runout::metrics {
namespace {

constexpr double U = 1.0;         // m/s, the front's speed until t1
constexpr double t1 = 0.5;        // s
constexpr double advance = 0.01;  // m
constexpr double window = 0.05;   // s: the arrest speed is advance / window = 0.2 m/s
constexpr double dt = 1e-3;       // s, the sampling interval
// The samples fall on a 1 ms grid, so a computed t_fin is the first sample past the closed form:
// within one interval of it (plus the rounding of k * dt).
constexpr double one_sample = 1.0001 * dt;

double arrest_of(const std::function<double(double)>& front_at, double end_time) {
  std::vector<double> times, front;
  for (int k = 0; k * dt <= end_time + 1e-12; ++k) {
    times.push_back(k * dt);
    front.push_back(front_at(k * dt));
  }
  return arrest_time(times, front, advance, window);
}

TEST(ArrestTime, FrontThatStopsArrestsWhenLessThanTheAdvanceIsLeftToRun) {
  // Still from t_k on once the run left, U (t1 - t_k), is below `advance`: t_k > t1 - advance / U.
  const double t_fin = arrest_of([](double t) { return U * std::min(t, t1); }, 2.0);
  EXPECT_GT(t_fin, t1 - advance / U);
  EXPECT_LE(t_fin, t1 - advance / U + one_sample);
}

TEST(ArrestTime, FrontThatCreepsSlowerThanAdvanceOverWindowArrests) {
  // Creep at u after t1, u window < advance: over a window from t_k < t1 the front advances
  // U (t1 - t_k) + u (t_k + window - t1), below `advance` once t1 - t_k < (advance - u window) / (U - u).
  // The front never stops, so a total-advance rule would put t_fin near the end of the record.
  const double u = 0.1;
  const double expected = t1 - (advance - u * window) / (U - u);
  const double t_fin = arrest_of([&](double t) { return t < t1 ? U * t : U * t1 + u * (t - t1); }, 3.0);
  EXPECT_GT(t_fin, expected);
  EXPECT_LE(t_fin, expected + one_sample);
}

TEST(ArrestTime, FrontThatCreepsFasterHasNotArrested) {
  const double u = 0.3;  // u window = 0.015 > advance
  EXPECT_TRUE(std::isnan(arrest_of([&](double t) { return t < t1 ? U * t : U * t1 + u * (t - t1); }, 3.0)));
}

TEST(ArrestTime, FrontThatRetreatsArrestsAsOneThatStops) {
  // The tip thinning below the front threshold moves the front back: no advance.
  const double t_fin = arrest_of([](double t) { return t < t1 ? U * t : U * t1 - 0.05 * (t - t1); }, 2.0);
  EXPECT_GT(t_fin, t1 - advance / U);
  EXPECT_LE(t_fin, t1 - advance / U + one_sample);
}

TEST(ArrestTime, NotArrestedUntilStillForAWholeWindow) {
  // Still from 0.49 s on, but the record ends 0.03 s later (< window), then 0.06 s later.
  EXPECT_TRUE(std::isnan(arrest_of([](double t) { return U * std::min(t, t1); }, t1 + 0.02)));
  EXPECT_FALSE(std::isnan(arrest_of([](double t) { return U * std::min(t, t1); }, t1 + 0.05)));
  EXPECT_TRUE(std::isnan(arrest_time({}, {}, advance, window)));
}

TEST(ArrestTime, SampledMoreSparselyThanTheWindowTheNextSampleStillCounts) {
  // Samples every 0.02 s, a window of 0.0124 s (0.05 t_c of a column 6 cm high): no later sample
  // lies inside any window. The front runs at U until t1 = 0.5 s and stops: the first still
  // sample is t1 itself (from 0.48 s the next sample is 0.02 m ahead, more than `advance`). Before
  // the next sample was counted, every sample was still and t_fin was the first, 0.
  std::vector<double> times, front;
  for (int k = 0; k <= 50; ++k) {
    times.push_back(0.02 * k);
    front.push_back(U * std::min(0.02 * k, t1));
  }
  EXPECT_NEAR(arrest_time(times, front, advance, 0.0124), t1, 1e-12);
}

TEST(ArrestTime, ALaterSurgeRestartsTheClock) {
  // Stopped at t1, then a second surge of 0.02 m at 1.0-1.02 s: the arrest is after the surge.
  const auto front = [](double t) {
    double x = U * std::min(t, t1);
    if (t > 1.0) x += U * std::min(t - 1.0, 0.02);
    return x;
  };
  const double t_fin = arrest_of(front, 2.0);
  EXPECT_GT(t_fin, 1.02 - advance / U);
  EXPECT_LE(t_fin, 1.02 - advance / U + one_sample);
}

}  // namespace
}  // namespace runout::metrics
