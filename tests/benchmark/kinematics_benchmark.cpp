// Google Benchmark kernels of the objective stress update's kinematics (docs/performance.md,
// "Kernels"): the closed-form polar decomposition of a step's DF and the logarithm of its stretch,
// and the update of a point's edges (DF R, reduced: core/splitting.hpp), over 20,000 increments of the size a flowing step has (entries of dt L up to 1e-4), the count of
// the step kernels' problem, so that their times a point compare with stress_update's.
//
//   build/tests/runout_benchmarks --benchmark_filter='polar|logarithm|edges'
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "core/kinematics.hpp"
#include "core/splitting.hpp"

namespace runout {
namespace {

constexpr std::size_t n_increments = 20000;

std::vector<Mat2> flowing_increments() {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> entry(-1e-4, 1e-4);
  std::vector<Mat2> increments(n_increments);
  for (auto& dF : increments) dF << 1.0 + entry(rng), entry(rng), entry(rng), 1.0 + entry(rng);
  return increments;
}

void set_rate(benchmark::State& state) {
  state.counters["points"] = static_cast<double>(n_increments);
  state.counters["point_updates_per_s"] =
      benchmark::Counter(static_cast<double>(n_increments) * state.iterations(), benchmark::Counter::kIsRate);
}

void polar_decomposition(benchmark::State& state) {
  const std::vector<Mat2> increments = flowing_increments();
  for (auto _ : state) {
    for (const Mat2& dF : increments) {
      const PolarDecomposition polar = polar_decompose(dF);
      benchmark::DoNotOptimize(polar);
    }
  }
  set_rate(state);
}

void logarithm_of_the_stretch(benchmark::State& state) {
  std::vector<Mat2> stretches;
  for (const Mat2& dF : flowing_increments()) stretches.push_back(polar_decompose(dF).stretch);
  for (auto _ : state) {
    for (const Mat2& U : stretches) {
      const Mat2 log_u = logarithm_of_stretch(U);
      benchmark::DoNotOptimize(log_u);
    }
  }
  set_rate(state);
}

// What each step adds to the commit of a point's state: its edges carried by DF and kept reduced.
// The edges start sheared (gamma = 3.4) so that the reduction has work to do at every step.
void edges_carried_and_reduced(benchmark::State& state) {
  const std::vector<Mat2> increments = flowing_increments();
  Mat2 sheared;
  sheared << 0.00625, 3.4 * 0.00625, 0.0, 0.00625;
  for (auto _ : state) {
    for (std::size_t p = 0; p < n_increments; ++p) {
      const Mat2 carried = core::reduced_lattice_basis(increments[p] * sheared);
      benchmark::DoNotOptimize(carried);
    }
  }
  set_rate(state);
}

BENCHMARK(polar_decomposition);
BENCHMARK(edges_carried_and_reduced);
BENCHMARK(logarithm_of_the_stretch);

}  // namespace
}  // namespace runout
