// What a second thread adds on this machine, apart from runout (docs/performance.md, "Two
// threads"): two kinds of floating-point work, each thread doing the same amount.
// - latency: one chain of dependent multiply-adds; a core runs it at the latency of its FP unit,
//   so two hardware threads that share one core (SMT) still run two chains at full speed;
// - throughput: twelve independent chains, which keep a core's FP units busy, so two threads on
//   one shared core run no faster together than one alone, and only two separate cores double it.
// The explicit step is of the second kind (many independent operations a point). With two threads,
// point_updates_per_s near twice the one-thread figure for both means two cores; twice for latency
// and about once for throughput means two SMT threads of one core. Run on a quiet machine:
//
//   build/tests/runout_benchmarks --benchmark_filter=chains
#include <benchmark/benchmark.h>

namespace {

constexpr long chain_length = 1 << 22;

void latency_chains(benchmark::State& state) {
  for (auto _ : state) {
    double x = 1.0;
    for (long i = 0; i < chain_length; ++i) x = x * 0.999999 + 1e-7;
    benchmark::DoNotOptimize(x);
  }
  state.SetItemsProcessed(state.iterations() * chain_length);
}

void throughput_chains(benchmark::State& state) {
  constexpr int n_chains = 12;
  for (auto _ : state) {
    double x[n_chains];
    for (int k = 0; k < n_chains; ++k) x[k] = 1.0 + k;
    for (long i = 0; i < chain_length / n_chains; ++i) {
      for (int k = 0; k < n_chains; ++k) x[k] = x[k] * 0.999999 + 1e-7;
    }
    benchmark::DoNotOptimize(x);
  }
  state.SetItemsProcessed(state.iterations() * (chain_length / n_chains) * n_chains);
}

BENCHMARK(latency_chains)->Threads(1)->Threads(2)->UseRealTime();
BENCHMARK(throughput_chains)->Threads(1)->Threads(2)->UseRealTime();

}  // namespace
