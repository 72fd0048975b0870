#pragma once
// The OpenMP thread count a scope runs on. Here, in the lowest module that runs code touching it
// (the gmsh seeding), so that the seeding and the core's time step share one mechanism.
#include <omp.h>

namespace runout::geometry {

// The parallel loops inside the scope run on `threads` threads; on leaving it the caller has its
// own count back. OpenMP's count is the calling thread's setting, shared by everything else that
// thread runs: a simulation that set it and left it so would set it for the next one in the same
// process (a study plans and runs many), and one with the default count would take whatever the
// last had asked. ThreadCountScope(omp_get_max_threads()) changes nothing and undoes what a library
// called inside sets (gmsh sets its own count: seeding.cpp).
class ThreadCountScope {
 public:
  explicit ThreadCountScope(int threads) : previous_(omp_get_max_threads()) {
    if (threads != previous_) omp_set_num_threads(threads);
  }
  ~ThreadCountScope() {
    if (omp_get_max_threads() != previous_) omp_set_num_threads(previous_);
  }
  ThreadCountScope(const ThreadCountScope&) = delete;
  ThreadCountScope& operator=(const ThreadCountScope&) = delete;

 private:
  int previous_;
};

}  // namespace runout::geometry
