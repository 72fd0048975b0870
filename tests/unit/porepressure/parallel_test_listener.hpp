#pragma once
// Gives every porepressure test program one ParallelEnvironment (MPI + Kokkos) for its whole run,
// without a custom main: a GoogleTest event listener starts it when the test program starts and
// finalises it when the program ends, inside RUN_ALL_TESTS and so before main returns. Unlike a
// global test Environment, a listener's program start and end run once even with --gtest_repeat;
// and `--gtest_list_tests` (CTest's test discovery) returns before them, so discovery never starts
// MPI. Include this header from at least one source file of each test executable that builds a
// SparseSystem; the inline variable registers the listener once per executable.
#include <gtest/gtest.h>

#include <memory>

#include "porepressure/parallel_environment.hpp"

namespace runout::porepressure::testing {

class ParallelEnvironmentListener : public ::testing::EmptyTestEventListener {
 public:
  void OnTestProgramStart(const ::testing::UnitTest&) override {
    environment_ = std::make_unique<ParallelEnvironment>();
  }
  void OnTestProgramEnd(const ::testing::UnitTest&) override { environment_.reset(); }

 private:
  std::unique_ptr<ParallelEnvironment> environment_;
};

inline const bool parallel_environment_listener_registered = [] {
  ::testing::UnitTest::GetInstance()->listeners().Append(new ParallelEnvironmentListener);
  return true;
}();

}  // namespace runout::porepressure::testing
