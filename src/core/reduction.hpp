#pragma once
// Deterministic parallel sums over the points (docs/performance.md, "Parallel step"): partial
// sums over fixed blocks of points, added in block order, give the same total for any thread
// count; and the lowest offending point index, whatever thread finds it.
#include <omp.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/grid.hpp"      // worth_parallel
#include "core/transfer.hpp"  // reduction_block

namespace runout::core {

// The blocks of one thread in deterministic_sums: a contiguous share of about equal cost, the
// cost of a block being its time in the previous pass (block_seconds), or its point count when
// no time is known yet. A block goes to the thread whose share holds its middle.
inline std::pair<std::int64_t, std::int64_t> block_share(std::int64_t n_blocks, std::int64_t thread,
                                                         std::int64_t threads,
                                                         const std::vector<double>* block_seconds) {
  double total = 0.0;
  if (block_seconds) {
    for (std::int64_t b = 0; b < n_blocks; ++b) total += (*block_seconds)[static_cast<std::size_t>(b)];
  }
  if (!(total > 0.0)) return {n_blocks * thread / threads, n_blocks * (thread + 1) / threads};
  std::int64_t first = n_blocks, last = n_blocks;
  double before = 0.0;
  for (std::int64_t b = 0; b < n_blocks; ++b) {
    const double cost = (*block_seconds)[static_cast<std::size_t>(b)];
    const auto owner = std::min(threads - 1, static_cast<std::int64_t>((before + 0.5 * cost) / total * threads));
    if (owner == thread && first == n_blocks) first = b;
    if (owner > thread) {
      last = b;
      break;
    }
    before += cost;
  }
  return {std::min(first, last), last};
}

// Adds term(p) over all points in parallel, deterministically: partial sums over fixed blocks of
// points (transfer.hpp, reduction_block), then the blocks in order. The sum does not depend on
// which thread adds which block. Each thread takes one contiguous share of the blocks, near the
// share of the points grid-to-points and the commit give it (and, near enough, the strip runs of
// points-to-grid), so that a point's arrays stay in one core's cache from phase to phase. Handing
// the blocks out dynamically balances the Mohr-Coulomb returns (they cluster where the column
// fails) but spreads every array over both cores, and the next phases paid for it: on 2 threads
// grid-to-points then cost 1.5-1.9 x and the commit 1.3-1.6 x their 1-thread work in CPU samples
// (perf, B-splines; docs/performance.md "Two threads"). With block_seconds, each block's time is
// recorded and the shares of the next call balance those times instead of the point counts.
// term(p) returns K terms (std::array<double, K>), summed each on its own, so that one pass over
// the points gives several sums; block_sum holds K partial sums a block.
template <std::size_t K, class Term>
std::array<double, K> deterministic_sums(std::size_t n, std::vector<double>& block_sum, Term&& term,
                                         std::vector<double>* block_seconds = nullptr) {
  const auto n_blocks = static_cast<std::int64_t>((n + reduction_block - 1) / reduction_block);
#pragma omp parallel if (worth_parallel(n))
  {
    const auto [first, last] = block_share(n_blocks, omp_get_thread_num(), omp_get_num_threads(), block_seconds);
    // Every thread reads the last pass's times before any thread writes this pass's: a thread that
    // started late would otherwise see some new times, take a share that does not fit the others',
    // and blocks would be done twice or not at all (their points not updated, their sums stale).
#pragma omp barrier
    for (std::int64_t b = first; b < last; ++b) {
      const auto start = std::chrono::steady_clock::now();
      std::array<double, K> sum{};
      const std::size_t end = std::min(n, static_cast<std::size_t>(b + 1) * reduction_block);
      for (std::size_t p = static_cast<std::size_t>(b) * reduction_block; p < end; ++p) {
        const std::array<double, K> terms = term(p);
        for (std::size_t k = 0; k < K; ++k) sum[k] += terms[k];
      }
      for (std::size_t k = 0; k < K; ++k) block_sum[K * static_cast<std::size_t>(b) + k] = sum[k];
      if (block_seconds) {
        (*block_seconds)[static_cast<std::size_t>(b)] =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      }
    }
  }
  std::array<double, K> total{};
  for (std::int64_t b = 0; b < n_blocks; ++b) {
    for (std::size_t k = 0; k < K; ++k) total[k] += block_sum[K * static_cast<std::size_t>(b) + k];
  }
  return total;
}

template <class Term>
double deterministic_sum(std::size_t n, std::vector<double>& block_sum, Term&& term) {
  return deterministic_sums<1>(n, block_sum, [&](std::size_t p) { return std::array<double, 1>{term(p)}; })[0];
}

// Lowers `lowest` to p (the first offending point is reported, whatever the thread count).
inline void lower_to(std::atomic<std::int64_t>& lowest, std::int64_t p) {
  std::int64_t seen = lowest.load(std::memory_order_relaxed);
  while (p < seen && !lowest.compare_exchange_weak(seen, p, std::memory_order_relaxed)) {
  }
}

}  // namespace runout::core
