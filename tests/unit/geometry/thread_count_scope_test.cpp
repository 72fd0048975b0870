// geometry::ThreadCountScope: the loops inside run on the count asked for, and the caller has its own
// back after, so that one simulation's count does not become the next one's.
#include "geometry/thread_count.hpp"

#include <gtest/gtest.h>
#include <omp.h>

namespace runout::geometry {
namespace {

// The threads a parallel region gets, counted by the region itself.
int threads_in_a_region() {
  int count = 0;
#pragma omp parallel
  {
#pragma omp single
    count = omp_get_num_threads();
  }
  return count;
}

TEST(ThreadCountScope, RunsItsLoopsOnTheCountAskedForAndGivesTheCallersBack) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  {
    const ThreadCountScope scope(3);  // 3: neither the caller's 1 nor a default of this machine or CI
    EXPECT_EQ(threads_in_a_region(), 3);
    {
      const ThreadCountScope inner(2);
      EXPECT_EQ(threads_in_a_region(), 2);
    }
    EXPECT_EQ(threads_in_a_region(), 3);
  }
  EXPECT_EQ(omp_get_max_threads(), 1);
  EXPECT_EQ(threads_in_a_region(), 1);
  omp_set_num_threads(before);
}

}  // namespace
}  // namespace runout::geometry
