// What `runout run` does with an output folder that already holds something (run_command.cpp,
// "--overwrite removes exactly these, nothing else of the user's"): without --overwrite it refuses
// and changes nothing; with it, the outputs of the earlier run are replaced and the user's own
// files stay. The runs are the tiny site, cut to 0.03 s or 0.05 s so that they differ in their
// number of frames (0, 0.02 and the end: 3 frames for 0.03 s; 4 for 0.05 s, see run_outputs_test).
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
using testing::snapshot;
using testing::test_data;
using testing::write_whole_file;

constexpr int exit_bad_input = 2;

class OutputFolder : public ::testing::Test {
 protected:
  ScratchFolder scratch{"output_folder"};
  const fs::path output = scratch / "out";
  const std::string site = test_data("sites/tiny_step").string();

  ProcessResult run(const std::string& end_time, bool overwrite) {
    std::vector<std::string> arguments = {"run", site, "-o", output.string(), "-q", "--set",
                                          "solver.end_time_s=" + end_time};
    if (overwrite) arguments.push_back("--overwrite");
    return run_runout(arguments, scratch.path());
  }
  int n_frames() const {
    int n = 0;
    for (const auto& entry : fs::directory_iterator(output / "frames")) n += entry.path().extension() == ".vtp";
    return n;
  }
  double metrics_end_time() const {
    return nlohmann::json::parse(read_whole_file(output / "metrics.json"))["end_time_s"].get<double>();
  }
};

TEST_F(OutputFolder, SecondRunWithoutOverwriteIsRefusedAndChangesNothing) {
  ASSERT_EQ(run("0.05", false).exit_status, 0);
  const auto first = snapshot(output);
  ASSERT_FALSE(first.empty());
  const ProcessResult second = run("0.03", false);
  EXPECT_EQ(second.exit_status, exit_bad_input);
  EXPECT_NE(second.err.find("is not empty"), std::string::npos) << second.err;
  EXPECT_NE(second.err.find("--overwrite"), std::string::npos) << second.err;  // says how to go on
  EXPECT_NE(second.err.find(output.string()), std::string::npos) << second.err;
  EXPECT_EQ(second.out, "");
  EXPECT_EQ(snapshot(output), first);
}

TEST_F(OutputFolder, OverwriteReplacesTheRunAndKeepsTheUsersFiles) {
  ASSERT_EQ(run("0.05", false).exit_status, 0);
  ASSERT_EQ(n_frames(), 4);
  write_whole_file(output / "my_notes.txt", "field notes, not runout's\n");
  fs::create_directories(output / "my_figures");
  write_whole_file(output / "my_figures" / "sketch.svg", "<svg/>\n");

  const ProcessResult second = run("0.03", true);
  ASSERT_EQ(second.exit_status, 0) << second.err;
  EXPECT_EQ(read_whole_file(output / "my_notes.txt"), "field notes, not runout's\n");
  EXPECT_EQ(read_whole_file(output / "my_figures" / "sketch.svg"), "<svg/>\n");
  // The new run's outputs, not a mix: 3 frames (no stale frames/points_0003.vtp of the first run),
  // and the metrics of the 0.03 s run (its end lies within one time step, 1.635e-4 s, of 0.03).
  EXPECT_EQ(n_frames(), 3);
  EXPECT_FALSE(fs::exists(output / "frames" / "points_0003.vtp"));
  EXPECT_FALSE(fs::exists(output / "frames" / "grid_0003.vti"));
  EXPECT_NEAR(metrics_end_time(), 0.03, 1.635e-4);
  EXPECT_EQ(read_whole_file(output / "run.pvd").find("points_0003"), std::string::npos);
}

TEST_F(OutputFolder, AnEmptyExistingFolderIsUsedAsIs) {
  fs::create_directories(output);
  const ProcessResult result = run("0.01", false);
  EXPECT_EQ(result.exit_status, 0) << result.err;
  EXPECT_TRUE(fs::is_regular_file(output / "metrics.json"));
}

TEST_F(OutputFolder, AFileInPlaceOfTheFolderIsRefused) {
  write_whole_file(output, "not a folder\n");
  const ProcessResult result = run("0.01", true);
  EXPECT_EQ(result.exit_status, exit_bad_input);
  EXPECT_NE(result.err.find("is not a folder"), std::string::npos) << result.err;
  EXPECT_EQ(read_whole_file(output), "not a folder\n");
}

TEST_F(OutputFolder, AFolderThatCannotBeCreatedIsBadInputNamedWithTheReason) {
  // -o under a file: no permission is needed to fail (the suite runs as root in CI), and the
  // reason is the system's (ENOTDIR). It was a raw filesystem_error with exit status 1.
  write_whole_file(scratch / "a_file", "x\n");
  const fs::path below = scratch / "a_file" / "out";
  for (const std::string command : {"run", "study"}) {
    const std::string input =
        command == "run" ? site : test_data("studies/validation_ci.toml").string();
    const ProcessResult result = run_runout({command, input, "-o", below.string()}, scratch.path());
    EXPECT_EQ(result.exit_status, exit_bad_input) << command;
    EXPECT_NE(result.err.find("error: cannot create the output folder " + below.string()), std::string::npos)
        << result.err;
    EXPECT_NE(result.err.find("Not a directory (choose another -o)"), std::string::npos) << result.err;
  }
  EXPECT_EQ(read_whole_file(scratch / "a_file"), "x\n");
}

TEST_F(OutputFolder, ANameTheSystemRefusesIsBadInputForEveryCommand) {
  // A folder name of 300 bytes (the limit is 255: ENAMETOOLONG). fs::exists threw, status 1.
  const std::string long_name(300, 'a');
  const std::vector<std::vector<std::string>> commands = {
      {"run", site, "-q", "-o", long_name},
      {"run", site, "-q", "--resume", long_name},
      {"study", test_data("studies/validation_ci.toml").string(), "-o", long_name, "--list"},
  };
  for (const auto& arguments : commands) {
    const ProcessResult result = run_runout(arguments, scratch.path());
    EXPECT_EQ(result.exit_status, exit_bad_input) << arguments[0] << " " << arguments[arguments.size() - 2];
    EXPECT_NE(result.err.find("error: cannot use the output path " + long_name + ": File name too long"), std::string::npos)
        << result.err;
  }
}

TEST_F(OutputFolder, AFileInPlaceOfTheFramesFolderIsRefusedBeforeOverwriteRemovesAnything) {
  ASSERT_EQ(run("0.01", false).exit_status, 0);
  fs::remove_all(output / "frames");
  write_whole_file(output / "frames", "not a folder\n");
  const auto before = snapshot(output);
  const ProcessResult result = run("0.01", true);
  EXPECT_EQ(result.exit_status, exit_bad_input) << result.err;
  EXPECT_NE(result.err.find("output " + (output / "frames").string() + " exists and is not a folder"), std::string::npos)
      << result.err;
  EXPECT_EQ(snapshot(output), before) << "the earlier run's outputs must survive a run that cannot start";
}

TEST_F(OutputFolder, WithoutOutputOptionTheRunGoesToOutSlashSiteName) {
  // --help: "Output folder (default: out/<site name>)", relative to the working folder; the site's
  // name is its folder's, tiny_step.
  const ProcessResult result =
      run_runout({"run", site, "-q", "--set", "solver.end_time_s=0.01"}, scratch.path());
  EXPECT_EQ(result.exit_status, 0) << result.err;
  EXPECT_TRUE(fs::is_regular_file(scratch / "out" / "tiny_step" / "metrics.json"));
}

}  // namespace
}  // namespace runout::app
