#pragma once
// One ParallelEnvironment (MPI + Kokkos) per porepressure test program, without a custom main.
// A test that builds a SparseSystem calls require_parallel_environment() first (SparseSystem throws
// a clear std::logic_error if it is forgotten); the environment starts then, on first need, so
// tests without Trilinos (and CTest's `--gtest_list_tests` discovery) never pay for MPI's start-up
// (about a second on a loaded machine, in every CTest process). A GoogleTest event listener
// finalises it when the test program ends, inside RUN_ALL_TESTS and so before main returns and
// before static destruction; a listener's program end runs once even with --gtest_repeat.
// Include this header from each test source that builds a SparseSystem; the inline variable
// registers the listener once per executable.
#include <gtest/gtest.h>

#include <memory>

#include "porepressure/parallel_environment.hpp"

namespace runout::porepressure::testing {

inline std::unique_ptr<ParallelEnvironment>& parallel_environment_holder() {
  static std::unique_ptr<ParallelEnvironment> holder;
  return holder;
}

inline void require_parallel_environment() {
  if (!parallel_environment_holder()) {
    parallel_environment_holder() = std::make_unique<ParallelEnvironment>();
  }
}

class ParallelEnvironmentListener : public ::testing::EmptyTestEventListener {
 public:
  void OnTestProgramEnd(const ::testing::UnitTest&) override { parallel_environment_holder().reset(); }
};

inline const bool parallel_environment_listener_registered = [] {
  ::testing::UnitTest::GetInstance()->listeners().Append(new ParallelEnvironmentListener);
  return true;
}();

// Base fixture for tests that build a SparseSystem.
class WithParallelEnvironment : public ::testing::Test {
 protected:
  void SetUp() override { require_parallel_environment(); }
};

}  // namespace runout::porepressure::testing
