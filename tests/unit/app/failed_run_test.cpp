// A run whose simulation cannot go on: exit status 3 (main.cpp), the reason on stderr and in the
// log, and the outputs up to the failure kept (metrics.json says why the run stopped).
//
// The trigger: a forced step (solver.debug_time_step_s) of 2 ms with linear shape functions and
// PIC transfer. For bilinear elements with lumped mass the explicit step is stable up to
// dt = h / (sqrt(2) c_p) in 2-D (the highest mode of a square element has omega = 2 sqrt(2) c_p / h;
// Belytschko, Liu & Moran 2000, "Nonlinear finite elements for continua and structures", sect.
// 6.3): here h / c_p is 0.54 ms, so 2 ms is 5 times the limit, and the energy guard stops the run
// within 0.02 s. (A step of exactly h / c_p, sqrt(2) beyond the limit, used to fling points out
// of the grid; since parted grains close again at no stress (docs/theory.md, "Opening and
// closing"), that milder instability stays bounded in this short window and is not a sure
// trigger.)
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "unit/app/runout_process.hpp"

namespace runout::app {
namespace {

namespace fs = std::filesystem;
using testing::ProcessResult;
using testing::read_whole_file;
using testing::run_runout;
using testing::ScratchFolder;
using testing::test_data;

TEST(FailedRun, ExitsWithStatus3AndKeepsTheOutputsSoFar) {
  ScratchFolder scratch("failed_run");
  const fs::path output = scratch / "out";
  const ProcessResult result = run_runout(
      {"run", test_data("sites/tiny_step").string(), "-o", output.string(), "-q", "--set", "solver.debug_time_step_s=2e-3", "--set",
       "grid.shape_function=linear", "--set", "solver.velocity_transfer=pic", "--set", "solver.end_time_s=0.1"},
      scratch.path());
  EXPECT_EQ(result.exit_status, 3) << result.err;
  EXPECT_NE(result.err.find("error: simulation failed: "), std::string::npos) << result.err;
  // Not mistaken for bad input: no file or key is blamed.
  EXPECT_EQ(result.err.find("key '"), std::string::npos) << result.err;

  const auto metrics = nlohmann::json::parse(read_whole_file(output / "metrics.json"));
  EXPECT_EQ(metrics["stop_reason"].get<std::string>().rfind("simulation failed: ", 0), 0u) << metrics["stop_reason"];
  EXPECT_LT(metrics["end_time_s"].get<double>(), 0.1);
  EXPECT_NE(read_whole_file(output / "run.log").find("simulation failed: "), std::string::npos);
  // The frames up to the failure, and a last one at the moment it failed, are listed and exist.
  const std::string series = read_whole_file(output / "run.pvd");
  EXPECT_NE(series.find("frames/points_0000.vtp"), std::string::npos);
  EXPECT_NE(series.find("frames/points_0001.vtp"), std::string::npos) << series;
  EXPECT_TRUE(fs::is_regular_file(output / "frames" / "points_0001.vtp"));
  EXPECT_TRUE(fs::is_regular_file(output / "summary.png"));
}

// A simulation that cannot go on already in the initial relaxation: a material of E = 100 Pa
// (0.0001 MPa, the least a material file allows is far below any soil's) under its own weight
// settles by more than its height, and a point's deformation inverts in the first relaxation steps.
// Status 3, and run.log says why (a study points at run.log for a case that stopped), as stderr does.
TEST(FailedRun, AFailureInTheInitialRelaxationIsToldInTheLog) {
  ScratchFolder scratch("failed_relaxation");
  const fs::path output = scratch / "out";
  const ProcessResult result = run_runout({"run", test_data("sites/tiny_step").string(), "-o", output.string(), "-q",
                                           "--set", "material.youngs_modulus_MPa=0.0001"},
                                          scratch.path());
  EXPECT_EQ(result.exit_status, 3) << result.err;
  EXPECT_NE(result.err.find("error: the simulation could not go on: "), std::string::npos) << result.err;
  const std::string log = read_whole_file(output / "run.log");
  EXPECT_NE(log.find("simulation failed in the initial relaxation, before release: "), std::string::npos) << log;
}

}  // namespace
}  // namespace runout::app
