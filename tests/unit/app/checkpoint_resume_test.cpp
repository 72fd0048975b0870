// Checkpoint and restart through the built `runout` (docs/checkpoint.md):
// - restart equivalence: a run interrupted by SIGINT (twice) and resumed each time ends with the
//   numbers of the uninterrupted run: metrics.json except wall_time_s, performance and provenance, and
//   timeseries.csv, profiles.csv and run.pvd byte for byte, and its final state (the finished
//   run's checkpoint) bit for bit. The reference is the uninterrupted run, an execution path
//   that never reads a checkpoint; the step is a function of the state alone, so equality is
//   exact (same build, same thread count, both runs in this test's environment).
// - a run killed (SIGKILL) at 12 random moments leaves every output readable, and the chain of
//   resumed runs still ends with the uninterrupted run's numbers;
// - resuming from a missing, damaged, foreign, finished or failed run's checkpoint is refused with
//   status 2 and a message, and changes nothing in the folder.
//
// The site: tests/data/sites/tiny_step (128 points, at least 306 steps to its end at 0.05 s; see
// run_outputs_test.cpp), with a checkpoint every 0.01 s besides its frames every 0.02 s. The SIGINTs come from RUNOUT_DEBUG_SIGINT_AT_STEP (the
// process raises SIGINT on itself after that step, through the same handler as a Ctrl-C), so the
// interrupted steps are the same on every run of the test.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLPolyDataReader.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "io/checkpoint.hpp"
#include "io/pvd_series.hpp"
#include "unit/app/runout_process.hpp"
#include "unit/io/checkpoint_version.hpp"

namespace runout::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::ProcessResult;
using testing::read_whole_file;
using testing::run_runout;
using testing::ScratchFolder;
using testing::snapshot;
using testing::start_runout;
using testing::wait_for;
using testing::test_data;

constexpr long expected_points = 128;  // tiny_step: (0.2 / 0.05) (0.4 / 0.05) 2^2

const std::vector<std::string> settings = {"--set", "output.checkpoint_interval_s=0.01"};

std::vector<std::string> run_arguments(const std::vector<std::string>& extra) {
  std::vector<std::string> arguments = {"run", test_data("sites/tiny_step").string(), "-q"};
  arguments.insert(arguments.end(), settings.begin(), settings.end());
  arguments.insert(arguments.end(), extra.begin(), extra.end());
  return arguments;
}

// RUNOUT_DEBUG_SIGINT_AT_STEP for the processes started while it lives (they inherit it).
class InterruptAtStep {
 public:
  explicit InterruptAtStep(long step) { ::setenv("RUNOUT_DEBUG_SIGINT_AT_STEP", std::to_string(step).c_str(), 1); }
  ~InterruptAtStep() { ::unsetenv("RUNOUT_DEBUG_SIGINT_AT_STEP"); }
  InterruptAtStep(const InterruptAtStep&) = delete;
  InterruptAtStep& operator=(const InterruptAtStep&) = delete;
};

json metrics_without_session(const fs::path& output) {
  json metrics = json::parse(read_whole_file(output / "metrics.json"));
  for (const char* cost : {"wall_time_s", "cpu_time_s", "sessions", "wall_time_this_session_s", "cpu_time_this_session_s"}) metrics.erase(cost);
  metrics.erase("provenance");
  metrics.erase("performance");  // timings and memory of this process
  return metrics;
}

::testing::AssertionResult same_bits(double a, double b) {
  if (std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << a << " and " << b << " differ";
}

// The two runs ended in the same place: same numbers, same files listed, same final state.
void expect_same_run(const fs::path& reference, const fs::path& resumed) {
  EXPECT_EQ(metrics_without_session(reference), metrics_without_session(resumed));
  for (const char* file : {"timeseries.csv", "profiles.csv", "run.pvd"}) {
    EXPECT_EQ(read_whole_file(reference / file), read_whole_file(resumed / file)) << file;
  }
  const io::Checkpoint a = io::read_checkpoint(reference / "checkpoint.h5");
  const io::Checkpoint b = io::read_checkpoint(resumed / "checkpoint.h5");
  EXPECT_EQ(a.status, io::RunStatus::finished);
  EXPECT_EQ(b.status, io::RunStatus::finished);
  EXPECT_EQ(a.simulation.n_steps, b.simulation.n_steps);
  EXPECT_TRUE(same_bits(a.simulation.time, b.simulation.time));
  ASSERT_EQ(a.simulation.points.size(), b.simulation.points.size());
  int differing = 0;
  for (std::size_t p = 0; p < a.simulation.points.size(); ++p) {
    const auto& u = a.simulation.points;
    const auto& v = b.simulation.points;
    for (int i = 0; i < 2; ++i) {
      differing += !same_bits(u.x[p][i], v.x[p][i]) + !same_bits(u.v[p][i], v.v[p][i]);
    }
    differing += !same_bits(u.sigma[p].xx, v.sigma[p].xx) + !same_bits(u.sigma[p].xz, v.sigma[p].xz) +
                 !same_bits(u.eps_p[p], v.eps_p[p]) + !same_bits(u.opening[p], v.opening[p]) + !same_bits(u.J[p], v.J[p]);
  }
  EXPECT_EQ(differing, 0) << "point values that differ between the runs";
}

class CheckpointResume : public ::testing::Test {
 protected:
  // The uninterrupted reference run, once for the suite.
  static void SetUpTestSuite() {
    scratch_ = std::make_unique<ScratchFolder>("resume_reference");
    reference_result_ = run_runout(run_arguments({"-o", reference().string()}), scratch_->path());
  }
  static void TearDownTestSuite() { scratch_.reset(); }
  void SetUp() override { ASSERT_EQ(reference_result_.exit_status, 0) << reference_result_.err; }
  static fs::path reference() { return scratch_->path() / "reference"; }

  // A run in `output` interrupted by SIGINT after `step`.
  static ProcessResult interrupted_run(const fs::path& output, long step) {
    const InterruptAtStep interrupt(step);
    return run_runout(run_arguments({"-o", output.string()}), output.parent_path());
  }

  static inline std::unique_ptr<ScratchFolder> scratch_;
  static inline ProcessResult reference_result_;
};

TEST_F(CheckpointResume, TheReferenceRunIsLongEnoughToInterruptTwice) {
  const io::Checkpoint end = io::read_checkpoint(reference() / "checkpoint.h5");
  // 0.05 s at steps of at most 1.635e-4 s (run_outputs_test.cpp) is at least 306 steps.
  EXPECT_GE(end.simulation.n_steps, 306);
  EXPECT_EQ(end.simulation.points.size(), static_cast<std::size_t>(expected_points));
  EXPECT_EQ(end.stop_reason, "end time reached");
}

TEST_F(CheckpointResume, InterruptedTwiceAndResumedEndsAsTheUninterruptedRun) {
  ScratchFolder scratch("resume_twice");
  const fs::path output = scratch / "out";
  const ProcessResult first = interrupted_run(output, 101);
  ASSERT_EQ(first.exit_status, 130) << first.err;  // main.cpp: 130 interrupted
  const io::Checkpoint at_first = io::read_checkpoint(output / "checkpoint.h5");
  EXPECT_EQ(at_first.status, io::RunStatus::interrupted);
  EXPECT_EQ(at_first.simulation.n_steps, 101);
  // The interrupted run still leaves its metrics at the moment it stopped, saying so.
  EXPECT_EQ(json::parse(read_whole_file(output / "metrics.json"))["stop_reason"], "interrupted");

  ProcessResult second;
  {
    const InterruptAtStep interrupt(222);  // past the resumed step 101, so it fires once, at 222
    second = run_runout(run_arguments({"--resume", output.string()}), scratch.path());
  }
  ASSERT_EQ(second.exit_status, 130) << second.err;
  const io::Checkpoint at_second = io::read_checkpoint(output / "checkpoint.h5");
  EXPECT_EQ(at_second.simulation.n_steps, 222);

  const ProcessResult last = run_runout(run_arguments({"--resume", output.string()}), scratch.path());
  ASSERT_EQ(last.exit_status, 0) << last.err;
  expect_same_run(reference(), output);
  // The run's cost adds up over its three sessions: each checkpoint carries the cost so far, the
  // second's beyond the first's by the second session's time, and metrics.json's whole is the
  // second checkpoint's and the last session's: the same sum of two doubles, so equal to the bit
  // (the JSON keeps a double's shortest round-trip digits).
  EXPECT_EQ(at_first.cost.sessions, 1);
  EXPECT_EQ(at_second.cost.sessions, 2);
  EXPECT_GT(at_first.cost.wall_s, 0.0);
  EXPECT_GT(at_second.cost.wall_s, at_first.cost.wall_s);
  EXPECT_GE(at_second.cost.cpu_s, at_first.cost.cpu_s);
  const json metrics = json::parse(read_whole_file(output / "metrics.json"));
  EXPECT_EQ(metrics["sessions"].get<int>(), 3);
  const double session_wall = metrics["wall_time_this_session_s"].get<double>();
  const double session_cpu = metrics["cpu_time_this_session_s"].get<double>();
  EXPECT_GT(session_wall, 0.0);
  EXPECT_EQ(metrics["wall_time_s"].get<double>(), at_second.cost.wall_s + session_wall);
  EXPECT_EQ(metrics["cpu_time_s"].get<double>(), at_second.cost.cpu_s + session_cpu);
  // run.log tells the whole story: both interruptions and both resumptions.
  const std::string log = read_whole_file(output / "run.log");
  EXPECT_NE(log.find("resumed from checkpoint.h5 at t = "), std::string::npos) << log;
  EXPECT_NE(log.find("step 101 (interrupted"), std::string::npos) << log;
  EXPECT_NE(log.find("step 222 (interrupted"), std::string::npos) << log;
  const json provenance = json::parse(read_whole_file(output / "metrics.json"))["provenance"];
  EXPECT_NE(provenance["resumed_from"].get<std::string>().find("step 222"), std::string::npos) << provenance;
}

// With output.vtk = false a run writes no frames and no run.pvd (docs/sites.md); resumed, it
// writes none either, rather than a collection of no datasets that ParaView opens to nothing. Its
// CSV files end as those of the same run uninterrupted.
TEST(CheckpointResumeWithoutFrames, AResumedRunWithoutVtkWritesNoRunPvd) {
  ScratchFolder scratch("resume_without_vtk");
  std::vector<std::string> no_vtk = {"--set", "output.vtk=false"};
  std::vector<std::string> whole_arguments = no_vtk;
  whole_arguments.insert(whole_arguments.end(), {"-o", (scratch / "whole").string()});
  ASSERT_EQ(run_runout(run_arguments(whole_arguments), scratch.path()).exit_status, 0);
  EXPECT_FALSE(fs::exists(scratch / "whole" / "run.pvd"));
  std::vector<std::string> cut_arguments = no_vtk;
  cut_arguments.insert(cut_arguments.end(), {"-o", (scratch / "cut").string()});
  {
    const InterruptAtStep interrupt(101);
    ASSERT_EQ(run_runout(run_arguments(cut_arguments), scratch.path()).exit_status, 130);
  }
  std::vector<std::string> resume_arguments = no_vtk;
  resume_arguments.insert(resume_arguments.end(), {"--resume", (scratch / "cut").string()});
  const ProcessResult resumed = run_runout(run_arguments(resume_arguments), scratch.path());
  ASSERT_EQ(resumed.exit_status, 0) << resumed.err;
  EXPECT_FALSE(fs::exists(scratch / "cut" / "run.pvd"));
  for (const char* file : {"timeseries.csv", "profiles.csv"}) {
    EXPECT_EQ(read_whole_file(scratch / "whole" / file), read_whole_file(scratch / "cut" / file)) << file;
  }
}

TEST_F(CheckpointResume, ResumingWithoutACheckpointIsRefusedAndChangesNothing) {
  ScratchFolder scratch("resume_missing");
  const fs::path output = scratch / "out";
  ASSERT_EQ(interrupted_run(output, 40).exit_status, 130);
  fs::remove(output / "checkpoint.h5");
  const auto before = snapshot(output);
  const ProcessResult result = run_runout(run_arguments({"--resume", output.string()}), scratch.path());
  EXPECT_EQ(result.exit_status, 2) << result.err;
  EXPECT_NE(result.err.find("cannot resume: there is no " + (output / "checkpoint.h5").string()), std::string::npos)
      << result.err;
  EXPECT_EQ(snapshot(output), before);
  // Nor is a folder that does not exist created.
  const ProcessResult nowhere = run_runout(run_arguments({"--resume", (scratch / "nowhere").string()}), scratch.path());
  EXPECT_EQ(nowhere.exit_status, 2);
  EXPECT_FALSE(fs::exists(scratch / "nowhere"));
}

TEST_F(CheckpointResume, ResumingFromADamagedCheckpointIsRefusedAndChangesNothing) {
  ScratchFolder scratch("resume_damaged");
  const fs::path output = scratch / "out";
  ASSERT_EQ(interrupted_run(output, 40).exit_status, 130);
  const std::string good = read_whole_file(output / "checkpoint.h5");
  for (const std::string& damaged : {good.substr(0, good.size() / 2), std::string("not a checkpoint at all\n")}) {
    testing::write_whole_file(output / "checkpoint.h5", damaged);
    const auto before = snapshot(output);
    const ProcessResult result = run_runout(run_arguments({"--resume", output.string()}), scratch.path());
    EXPECT_EQ(result.exit_status, 2) << result.err;
    EXPECT_NE(result.err.find("error: cannot resume from a damaged checkpoint: " + (output / "checkpoint.h5").string()),
              std::string::npos)
        << result.err;
    EXPECT_EQ(snapshot(output), before) << "a refused resume must not touch the folder";
  }
}

TEST_F(CheckpointResume, ACheckpointOfAnotherFormatVersionIsRefusedAsSuchNotAsDamaged) {
  // What a tired user meets after updating runout between a run's interruption and its resume:
  // the message must say the file is whole and what to do, not call it damaged.
  ScratchFolder scratch("resume_other_version");
  const fs::path output = scratch / "out";
  ASSERT_EQ(interrupted_run(output, 40).exit_status, 130);
  io::testing::set_format_version(output / "checkpoint.h5", io::checkpoint_format_version - 1);
  const auto before = snapshot(output);
  const ProcessResult result = run_runout(run_arguments({"--resume", output.string()}), scratch.path());
  EXPECT_EQ(result.exit_status, 2) << result.err;
  EXPECT_NE(result.err.find("error: cannot resume: " + (output / "checkpoint.h5").string() +
                            ": written in checkpoint format " + std::to_string(io::checkpoint_format_version - 1)),
            std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find("Resume it with the runout that wrote it, or start the run again with -o " +
                            output.string() + " --overwrite"),
            std::string::npos)
      << result.err;
  EXPECT_EQ(result.err.find("damaged"), std::string::npos) << result.err;
  EXPECT_EQ(snapshot(output), before) << "a refused resume must not touch the folder";
}

TEST_F(CheckpointResume, ResumingWithOtherSettingsIsRefusedNamingBothHashes) {
  ScratchFolder scratch("resume_other_settings");
  const fs::path output = scratch / "out";
  ASSERT_EQ(interrupted_run(output, 40).exit_status, 130);
  const std::string saved_hash = io::read_checkpoint(output / "checkpoint.h5").provenance.config_hash;
  const auto before = snapshot(output);
  const ProcessResult result = run_runout(
      run_arguments({"--resume", output.string(), "--set", "solver.end_time_s=0.06"}), scratch.path());
  EXPECT_EQ(result.exit_status, 2) << result.err;
  EXPECT_NE(result.err.find("is not the checkpoint's " + saved_hash), std::string::npos) << result.err;
  const std::regex both_hashes(".*config hash ([0-9a-f]{16}) .* checkpoint's ([0-9a-f]{16}) .*\n");
  std::smatch match;
  ASSERT_TRUE(std::regex_match(result.err, match, both_hashes)) << result.err;
  EXPECT_NE(match[1].str(), match[2].str());
  EXPECT_EQ(result.err.find("written by runout"), std::string::npos) << "the same runout wrote it\n" << result.err;
  EXPECT_EQ(snapshot(output), before);
}

// A checkpoint of the same format from another runout whose site keys hash the site differently
// (a default changed since, say): the refusal says which runout wrote it, so that the user does not hunt
// for a change in a site file that did not change.
TEST_F(CheckpointResume, AHashFromAnotherRunoutIsRefusedNamingThatRunout) {
  ScratchFolder scratch("resume_other_runout");
  const fs::path output = scratch / "out";
  ASSERT_EQ(interrupted_run(output, 40).exit_status, 130);
  io::testing::set_root_text(output / "checkpoint.h5", "git_revision", "0123456789ab");
  io::testing::set_root_text(output / "checkpoint.h5", "config_hash", "00000000deadbeef");
  const auto before = snapshot(output);
  const ProcessResult result = run_runout(run_arguments({"--resume", output.string()}), scratch.path());
  EXPECT_EQ(result.exit_status, 2) << result.err;
  EXPECT_NE(result.err.find("is not the checkpoint's 00000000deadbeef"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("the checkpoint was written by runout "), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("(git 0123456789ab)"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("resume with that runout"), std::string::npos) << result.err;
  EXPECT_EQ(snapshot(output), before);
}

TEST_F(CheckpointResume, AFinishedRunIsNotResumed) {
  const auto before = snapshot(reference());
  const ProcessResult result = run_runout(run_arguments({"--resume", reference().string()}), scratch_->path());
  EXPECT_EQ(result.exit_status, 2) << result.err;
  EXPECT_NE(result.err.find("nothing to resume: the run in " + reference().string() + " has finished (end time reached)"),
            std::string::npos)
      << result.err;
  EXPECT_EQ(snapshot(reference()), before);
}

TEST_F(CheckpointResume, ResumeTakesTheFolderItselfNotOutputOrOverwrite) {
  ScratchFolder scratch("resume_options");
  for (const char* option : {"-o", "--overwrite"}) {
    std::vector<std::string> extra = {"--resume", (scratch / "out").string(), option};
    if (std::string(option) == "-o") extra.push_back((scratch / "other").string());
    const ProcessResult result = run_runout(run_arguments(extra), scratch.path());
    EXPECT_EQ(result.exit_status, 2) << option;
    EXPECT_NE(result.err.find("excludes"), std::string::npos) << result.err;  // CLI11's message
  }
  EXPECT_FALSE(fs::exists(scratch / "out"));
  EXPECT_FALSE(fs::exists(scratch / "other"));
}

TEST_F(CheckpointResume, AFailedRunKeepsItsLastGoodStateAndIsNotResumed) {
  // The trigger of failed_run_test.cpp: a step beyond the stability limit of linear elements.
  ScratchFolder scratch("resume_failed");
  const fs::path output = scratch / "out";
  const std::vector<std::string> unstable = {"run", test_data("sites/tiny_step").string(), "-o", output.string(), "-q",
                                             "--set", "solver.debug_time_step_s=2e-3", "--set", "grid.shape_function=linear", "--set",
                                             "solver.velocity_transfer=pic", "--set", "solver.end_time_s=0.1"};
  const ProcessResult failed = run_runout(unstable, scratch.path());
  ASSERT_EQ(failed.exit_status, 3) << failed.err;
  const io::Checkpoint last_good = io::read_checkpoint(output / "checkpoint.h5");
  EXPECT_EQ(last_good.status, io::RunStatus::failed);
  EXPECT_EQ(last_good.stop_reason.rfind("simulation failed: ", 0), 0u) << last_good.stop_reason;
  EXPECT_EQ(last_good.simulation.points.size(), static_cast<std::size_t>(expected_points));
  for (const auto& x : last_good.simulation.points.x) {
    EXPECT_TRUE(std::isfinite(x.x()) && std::isfinite(x.y())) << "the last good state holds no NaN";
  }
  std::vector<std::string> resume = unstable;
  resume[2] = "--resume";  // in place of -o
  const ProcessResult again = run_runout(resume, scratch.path());
  EXPECT_EQ(again.exit_status, 2) << again.err;
  EXPECT_NE(again.err.find("it would stop again at the same step"), std::string::npos) << again.err;
}

// ---- killed at random moments ------------------------------------------------------------------

// run.log of the run in `output`, or "" while it does not exist yet.
std::string read_log_if_any(const fs::path& output) {
  std::error_code missing;
  return fs::exists(output / "run.log", missing) ? read_whole_file(output / "run.log") : std::string();
}

bool parses_as_csv(const fs::path& file, std::string* why) {
  std::istringstream lines(read_whole_file(file));
  std::string line;
  if (!std::getline(lines, line) || line.empty()) return *why = "no header", false;
  const auto columns = std::count(line.begin(), line.end(), ',') + 1;
  int n_rows = 0;
  while (std::getline(lines, line)) {
    std::istringstream cells(line);
    std::string cell;
    long n_cells = 0;
    while (std::getline(cells, cell, ',')) {
      char* end = nullptr;
      std::strtod(cell.c_str(), &end);
      if (cell.empty() || *end != '\0') return *why = "cell '" + cell + "' in line " + line, false;
      ++n_cells;
    }
    if (n_cells != columns) return *why = "line with " + std::to_string(n_cells) + " cells: " + line, false;
    ++n_rows;
  }
  if (n_rows == 0) return *why = "no rows", false;
  return true;
}

// Every file in the folder is a documented output that reads back whole, or a hidden temporary
// of an atomic write (which only a killed process leaves, and no output names).
void expect_every_file_readable(const fs::path& output, const std::string& moment) {
  SCOPED_TRACE(moment);
  const std::regex temporary(R"(\..+\.tmp\.[0-9]+\.[0-9]+)");
  const std::regex frame(R"((points|grid)_[0-9]{4}\.(vtp|vti))");
  for (const auto& entry : fs::recursive_directory_iterator(output)) {
    const fs::path& file = entry.path();
    const std::string name = file.filename().string();
    const std::string where = fs::relative(file, output).string();
    if (entry.is_directory()) {
      EXPECT_EQ(where, "frames");
      continue;
    }
    if (std::regex_match(name, temporary)) continue;
    std::string why;
    if (name == "metrics.json") {
      EXPECT_NO_THROW(EXPECT_TRUE(json::parse(read_whole_file(file)).contains("n_steps"))) << where;
    } else if (name == "timeseries.csv" || name == "profiles.csv") {
      EXPECT_TRUE(parses_as_csv(file, &why)) << where << ": " << why;
    } else if (name == "checkpoint.h5") {
      try {
        EXPECT_EQ(io::read_checkpoint(file).simulation.points.size(), static_cast<std::size_t>(expected_points));
      } catch (const std::exception& error) {
        ADD_FAILURE() << error.what();
      }
    } else if (name == "run.pvd") {
      try {
        const io::PvdSeries series = io::PvdSeries::read(file);
        for (const auto& listed : series.frames()) {
          EXPECT_TRUE(fs::is_regular_file(output / listed.file)) << "run.pvd lists a missing " << listed.file;
        }
      } catch (const std::exception& error) {
        ADD_FAILURE() << error.what();
      }
    } else if (name == "run.log") {
      const std::string log = read_whole_file(file);
      EXPECT_TRUE(!log.empty() && log.back() == '\n') << where;
    } else if (name == "summary.png") {
      const std::string png = read_whole_file(file);
      EXPECT_EQ(png.substr(0, 8), "\x89PNG\r\n\x1a\n") << where;
      EXPECT_TRUE(png.size() > 12 && png.substr(png.size() - 8, 4) == "IEND") << where;  // the last chunk, whole
    } else if (where.starts_with("frames/") && std::regex_match(name, frame) && name.ends_with(".vtp")) {
      vtkNew<vtkXMLPolyDataReader> reader;
      reader->SetFileName(file.c_str());
      reader->Update();
      EXPECT_EQ(reader->GetOutput()->GetNumberOfPoints(), expected_points) << where;
      EXPECT_NE(reader->GetOutput()->GetPointData()->GetArray("velocity"), nullptr) << where;
    } else if (where.starts_with("frames/") && std::regex_match(name, frame)) {
      vtkNew<vtkXMLImageDataReader> reader;
      reader->SetFileName(file.c_str());
      reader->Update();
      vtkImageData* grid = reader->GetOutput();
      vtkDataArray* mass = grid->GetPointData()->GetArray("mass_with_wall_images");
      EXPECT_GT(grid->GetNumberOfPoints(), 0) << where;
      EXPECT_TRUE(mass != nullptr && mass->GetNumberOfTuples() == grid->GetNumberOfPoints()) << where;
    } else if (name == "terrain.vtp") {
      vtkNew<vtkXMLPolyDataReader> reader;
      reader->SetFileName(file.c_str());
      reader->Update();
      EXPECT_GE(reader->GetOutput()->GetNumberOfPoints(), 2) << where;
    } else {
      ADD_FAILURE() << "an undocumented file: " << where;
    }
  }
}

TEST_F(CheckpointResume, KilledAtTwelveRandomMomentsLeavesEveryFileReadable) {
  ScratchFolder scratch("resume_killed");
  const fs::path output = scratch / "out";
  // How long a whole run takes here, to spread the kills over it (only to choose the moments).
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(wait_for(start_runout(run_arguments({"-o", (scratch / "timing").string()}), scratch.path())), 0);
  const double run_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::mt19937 random(20240501);  // fixed: the same moments on every run of the test
  std::uniform_real_distribution<double> moment(0.0, run_seconds);
  bool resumable = false;  // whether the folder holds a checkpoint to resume from
  int killed_running = 0, resumed = 0, temporaries_left = 0;
  for (int kill = 0; kill < 12; ++kill) {
    const double delay = moment(random);
    const pid_t child = start_runout(
        run_arguments(resumable ? std::vector<std::string>{"--resume", output.string()}
                                : std::vector<std::string>{"-o", output.string(), "--overwrite"}),
        scratch.path());
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    ::kill(child, SIGKILL);
    const int status = wait_for(child);
    ASSERT_TRUE(status == 128 + SIGKILL || status == 0) << "status " << status << " at kill " << kill;
    killed_running += status != 0;
    resumed += resumable;
    if (!fs::exists(output)) continue;  // killed before it made the folder
    for (const auto& entry : fs::recursive_directory_iterator(output)) {
      temporaries_left += entry.path().filename().string().front() == '.';
    }
    expect_every_file_readable(output, "kill " + std::to_string(kill) + " after " + std::to_string(delay) + " s");
    resumable = false;
    if (fs::exists(output / "checkpoint.h5")) {
      const auto status_saved = io::read_checkpoint(output / "checkpoint.h5").status;
      resumable = status_saved == io::RunStatus::running || status_saved == io::RunStatus::interrupted;
    }
  }
  std::cout << "[          ] " << killed_running << " of 12 runs killed before their end, " << resumed
            << " started with --resume; " << temporaries_left << " temporaries of torn writes seen\n";
  EXPECT_GT(killed_running, 0) << "every run ended before its kill: the test saw no killed run";
  // Whatever the kills left, the run ends as the uninterrupted one.
  const ProcessResult last = run_runout(
      run_arguments(resumable ? std::vector<std::string>{"--resume", output.string()}
                              : std::vector<std::string>{"-o", output.string(), "--overwrite"}),
      scratch.path());
  ASSERT_EQ(last.exit_status, 0) << last.err;
  expect_every_file_readable(output, "after the last run");
  for (const auto& entry : fs::recursive_directory_iterator(output)) {
    EXPECT_NE(entry.path().filename().string().front(), '.') << "a resumed run clears the temporaries: " << entry.path();
  }
  expect_same_run(reference(), output);
}

// A Ctrl-C in the initial relaxation (here one that would not end: a tolerance no state meets, 1e8
// steps allowed) ends the run in order, with status 130 and run.log saying so and how to start
// again; before the handlers were installed ahead of the relaxation, the signal killed the process
// with nothing said. Nothing was released, so there is no checkpoint, and --resume says so.
TEST(CheckpointResumeRelaxation, ACtrlCInTheInitialRelaxationEndsTheRunInOrder) {
  ScratchFolder scratch("resume_relaxation");
  const fs::path output = scratch / "out";
  const pid_t child = start_runout(run_arguments({"-o", output.string(), "--set", "initial.relaxation_tolerance=1e-15",
                                                  "--set", "initial.relaxation_max_steps=100000000"}),
                                   scratch.path());
  // run.log's count of points and cells is written after the handlers are in place, just before
  // the relaxation starts.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (read_log_if_any(output).find(" cells of ") == std::string::npos && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // well into the relaxation
  ::kill(child, SIGINT);
  // A relaxation that does not stop would run for hours: 60 s, then it is killed and the test fails.
  int status = 0;
  const auto given_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (::waitpid(child, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > given_up) {
      ::kill(child, SIGKILL);
      wait_for(child);
      FAIL() << "the run went on for 60 s after its SIGINT";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const std::string log = read_log_if_any(output);
  EXPECT_NE(log.find("interrupted in the initial relaxation, after "), std::string::npos) << log;
  EXPECT_NE(log.find("no checkpoint: start the run again with -o " + output.string() + " --overwrite"), std::string::npos)
      << log;
  EXPECT_FALSE(fs::exists(output / "checkpoint.h5"));
  const ProcessResult resume = run_runout(run_arguments({"--resume", output.string()}), scratch.path());
  EXPECT_EQ(resume.exit_status, 2) << resume.err;
  EXPECT_NE(resume.err.find("the run stopped before its first checkpoint"), std::string::npos) << resume.err;
}

// The base's options that give a wall a holding strength (domain::Wall::holding_*): C2009's weak
// layer on a no-slip base, in both readings, and the Coulomb base capped at the material's strength.
// Each is interrupted once and resumed, and must end as its own uninterrupted run. Until checkpoint
// format 4 the holding strength was not saved, and a resumed run went on with a base that holds the
// material whatever it takes (weak layer) or without the cap: these runs parted from the first
// sample after the interruption.
class ResumeWithBaseOption : public ::testing::TestWithParam<std::vector<std::string>> {};

TEST_P(ResumeWithBaseOption, EndsAsItsUninterruptedRun) {
  ScratchFolder scratch("resume_base_option");
  std::vector<std::string> with_option;
  for (const auto& setting : GetParam()) {
    with_option.push_back("--set");
    with_option.push_back(setting);
  }
  const auto arguments = [&](std::vector<std::string> first) {
    first.insert(first.end(), with_option.begin(), with_option.end());
    return run_arguments(first);
  };
  const fs::path reference = scratch / "reference";
  const ProcessResult whole = run_runout(arguments({"-o", reference.string()}), scratch.path());
  ASSERT_EQ(whole.exit_status, 0) << whole.err;
  const fs::path output = scratch / "out";
  {
    const InterruptAtStep interrupt(150);  // about half of the run's 306 or more steps
    const ProcessResult first = run_runout(arguments({"-o", output.string()}), scratch.path());
    ASSERT_EQ(first.exit_status, 130) << first.err;
  }
  const ProcessResult last = run_runout(arguments({"--resume", output.string()}), scratch.path());
  ASSERT_EQ(last.exit_status, 0) << last.err;
  expect_same_run(reference, output);
}

INSTANTIATE_TEST_SUITE_P(
    HoldingStrength, ResumeWithBaseOption,
    ::testing::Values(std::vector<std::string>{"base.model=weak_layer"},
                      std::vector<std::string>{"base.model=weak_layer", "base.layer_kind=material"},
                      std::vector<std::string>{"base.friction_limit=material_strength"}));

}  // namespace
}  // namespace runout::app
