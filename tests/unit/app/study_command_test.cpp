// `runout study` through the built executable, on tests/data/sites/tiny_step (128 points, well
// under a second a case):
// - every case's numbers equal those of the same `runout run ... --set ...` in its own process
//   (the independent path: no study code), bit for bit, and cases.csv lists them;
// - the same command again keeps every finished case and changes no file, and says so of a case
//   another runout ran;
// - a study interrupted in a case (SIGINT) exits 130, and the same command resumes that case from
//   its checkpoint and ends with the uninterrupted study's numbers;
// - --case runs only the cases named;
// - a bad study file, a case whose overrides the site rejects, an unknown --group or --case, or a
//   --case outside the --group given: status 2, a message naming the file and line or the case,
//   and nothing written.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "io/checkpoint.hpp"
#include "unit/app/runout_process.hpp"

namespace runout::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::read_whole_file;
using testing::run_runout;
using testing::ScratchFolder;
using testing::snapshot;
using testing::test_data;
using testing::write_whole_file;

std::string study_text() {
  return "[study]\n"
         "name = \"tiny\"\n"
         "site = \"" + test_data("sites/tiny_step").string() + "\"\n"
         "\n"
         "[[group]]\n"
         "name = \"friction\"\n"
         "set = [\"output.vtk=false\"]\n"
         "labels = [\"phi25\", \"phi40\"]\n"
         "[group.zip]\n"
         "\"material.friction_angle_deg\" = [25.0, 40.0]\n"
         "\n"
         "[[group]]\n"
         "name = \"size\"\n"
         "set = [\"output.vtk=false\", \"output.checkpoint_interval_s=0.01\"]\n"
         "[group.cross]\n"
         "\"grid.cell_size_m\" = [0.1, 0.05]\n";
}

// The cases and the --set options each stands for, as the study file above defines them.
const std::vector<std::pair<std::string, std::vector<std::string>>> expected_cases = {
    {"friction_phi25", {"output.vtk=false", "material.friction_angle_deg=25"}},
    {"friction_phi40", {"output.vtk=false", "material.friction_angle_deg=40"}},
    {"size_1", {"output.vtk=false", "output.checkpoint_interval_s=0.01", "grid.cell_size_m=0.1"}},
    {"size_2", {"output.vtk=false", "output.checkpoint_interval_s=0.01", "grid.cell_size_m=0.05"}},
};

json numbers_of(const fs::path& run) {
  json metrics = json::parse(read_whole_file(run / "metrics.json"));
  for (const char* cost : {"wall_time_s", "cpu_time_s", "sessions", "wall_time_this_session_s", "cpu_time_this_session_s"}) metrics.erase(cost);
  metrics.erase("provenance");
  metrics.erase("performance");
  return metrics;
}

std::vector<std::string> csv_lines(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(Study, EveryCaseEqualsItsOwnRunAndASecondCallKeepsThem) {
  ScratchFolder scratch("study");
  write_whole_file(scratch / "tiny.toml", study_text());
  const auto result = run_runout({"study", (scratch / "tiny.toml").string(), "-o", (scratch / "out").string()}, scratch.path());
  ASSERT_EQ(result.exit_status, 0) << result.err;
  for (const auto& [id, overrides] : expected_cases) {
    std::vector<std::string> arguments = {"run", test_data("sites/tiny_step").string(), "-q", "-o", (scratch / id).string()};
    for (const auto& override : overrides) arguments.insert(arguments.end(), {"--set", override});
    const auto alone = run_runout(arguments, scratch.path());
    ASSERT_EQ(alone.exit_status, 0) << alone.err;
    EXPECT_EQ(numbers_of(scratch / "out" / "cases" / id), numbers_of(scratch / id)) << id;
  }
  // cases.csv: a header and one finished row a case, in the study's order.
  const auto lines = csv_lines(scratch / "out" / "cases.csv");
  ASSERT_EQ(lines.size(), expected_cases.size() + 1);
  for (std::size_t k = 0; k < expected_cases.size(); ++k) {
    EXPECT_EQ(lines[k + 1].rfind(expected_cases[k].first + ",", 0), 0u) << lines[k + 1];
    EXPECT_NE(lines[k + 1].find(",finished,"), std::string::npos) << lines[k + 1];
  }
  // study.lock names the process that holds it, which is another at each call.
  const auto results = [&] {
    auto files = snapshot(scratch / "out");
    EXPECT_EQ(files.erase("study.lock"), 1u);
    return files;
  };
  const auto before = results();
  const auto again = run_runout({"study", (scratch / "tiny.toml").string(), "-o", (scratch / "out").string()}, scratch.path());
  EXPECT_EQ(again.exit_status, 0) << again.err;
  EXPECT_NE(again.out.find("size_2: done earlier, kept"), std::string::npos) << again.out;
  EXPECT_TRUE(results() == before) << "a second call changed files";
  // A case another runout ran under the same configuration is kept too (the study keys cases on
  // the configuration), and the log names that runout and how to run the case again.
  const fs::path metrics = scratch / "out" / "cases" / "size_2" / "metrics.json";
  json edited = json::parse(read_whole_file(metrics));
  edited["provenance"]["git_revision"] = "0123456789ab";
  write_whole_file(metrics, edited.dump(2));
  const auto third = run_runout({"study", (scratch / "tiny.toml").string(), "-o", (scratch / "out").string()}, scratch.path());
  EXPECT_EQ(third.exit_status, 0) << third.err;
  EXPECT_NE(third.out.find("size_2: done earlier, kept (run by runout " + std::string(edited["provenance"]["runout_version"]) +
                           " (0123456789ab), not by this "),
            std::string::npos)
      << third.out;
  EXPECT_NE(third.out.find("size_1: done earlier, kept\n"), std::string::npos) << third.out;
}

// A case whose flow runs into the end of its domain (the end wall 0.1 m beyond the gate; see
// run_outputs_test.cpp, ShortDomain) beside one that does not: the study's log, cases.csv and
// cases.md tell them apart.
TEST(Study, SaysWhichCasesTheDomainsEndHeld) {
  ScratchFolder scratch("study_domain_end");
  write_whole_file(scratch / "tiny.toml",
                   "[study]\nname = \"tiny\"\nsite = \"" + test_data("sites/tiny_step").string() + "\"\n\n"
                   "[[group]]\nname = \"domain\"\nset = [\"output.vtk=false\", \"solver.end_time_s=0.3\"]\n"
                   "labels = [\"short\", \"long\"]\n[group.zip]\n\"step.domain_length_m\" = [0.3, 1.0]\n");
  const auto result = run_runout({"study", (scratch / "tiny.toml").string(), "-o", (scratch / "out").string()}, scratch.path());
  ASSERT_EQ(result.exit_status, 0) << result.err;
  const std::string held = "the flow reached the end of its domain";
  const auto line_of = [&](const std::string& text, const std::string& start) {
    const auto at = text.find(start);
    return at == std::string::npos ? std::string() : text.substr(at, text.find('\n', at) - at);
  };
  EXPECT_NE(line_of(result.out, "domain_short:").find(held), std::string::npos) << result.out;
  EXPECT_EQ(line_of(result.out, "domain_long:").find(held), std::string::npos) << result.out;
  const auto lines = csv_lines(scratch / "out" / "cases.csv");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_NE(lines[0].find(",reached_domain_end,"), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].find(",true,"), std::string::npos) << lines[1];
  EXPECT_NE(lines[2].find(",false,"), std::string::npos) << lines[2];
  const std::string markdown = read_whole_file(scratch / "out" / "cases.md");
  EXPECT_NE(line_of(markdown, "| domain_short |").find("(the domain's end)"), std::string::npos) << markdown;
  EXPECT_EQ(line_of(markdown, "| domain_long |").find("(the domain's end)"), std::string::npos) << markdown;
}

TEST(Study, AnInterruptedStudyResumesToTheSameNumbers) {
  ScratchFolder scratch("study_resume");
  write_whole_file(scratch / "tiny.toml", study_text());
  const auto whole = run_runout({"study", (scratch / "tiny.toml").string(), "-o", (scratch / "whole").string(),
                                 "--group", "size"}, scratch.path());
  ASSERT_EQ(whole.exit_status, 0) << whole.err;
  // SIGINT after step 150 of the first case run (size_1, the cheaper: the coarse grid), after its
  // checkpoint at t = 0.01 s.
  ::setenv("RUNOUT_DEBUG_SIGINT_AT_STEP", "150", 1);
  const auto interrupted = run_runout({"study", (scratch / "tiny.toml").string(), "-o", (scratch / "cut").string(),
                                       "--group", "size"}, scratch.path());
  ::unsetenv("RUNOUT_DEBUG_SIGINT_AT_STEP");
  ASSERT_EQ(interrupted.exit_status, 130) << interrupted.out << interrupted.err;
  EXPECT_FALSE(fs::exists(scratch / "cut" / "cases" / "size_2")) << "the study went on after the interrupt";
  const io::RunCost before_resume = io::read_checkpoint(scratch / "cut" / "cases" / "size_1" / "checkpoint.h5").cost;
  const auto resumed = run_runout({"study", (scratch / "tiny.toml").string(), "-o", (scratch / "cut").string(),
                                   "--group", "size"}, scratch.path());
  ASSERT_EQ(resumed.exit_status, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("size_1: resumed"), std::string::npos) << resumed.out;
  for (const char* id : {"size_1", "size_2"}) {
    EXPECT_EQ(numbers_of(scratch / "whole" / "cases" / id), numbers_of(scratch / "cut" / "cases" / id)) << id;
  }
  // The resumed case's cost is of both sessions (cases.csv's cpu_time_s, error against cost in
  // docs/validation.md): the first's to the checkpoint it was resumed from, then this one's (the
  // same sum of two doubles: equal to the bit).
  const json cost = json::parse(read_whole_file(scratch / "cut" / "cases" / "size_1" / "study_case.json"));
  EXPECT_EQ(cost["sessions"].get<int>(), 2) << cost;
  EXPECT_GT(before_resume.cpu_s, 0.0);
  EXPECT_EQ(cost["wall_time_s"].get<double>(), before_resume.wall_s + cost["wall_time_this_session_s"].get<double>()) << cost;
  EXPECT_EQ(cost["cpu_time_s"].get<double>(), before_resume.cpu_s + cost["cpu_time_this_session_s"].get<double>()) << cost;
  EXPECT_EQ(json::parse(read_whole_file(scratch / "cut" / "cases" / "size_2" / "study_case.json"))["sessions"].get<int>(), 1);
  // cases.csv lists the run's own account of it (metrics.json), over both sessions, to the table's
  // ten significant digits.
  const json metrics = json::parse(read_whole_file(scratch / "cut" / "cases" / "size_1" / "metrics.json"));
  const auto lines = csv_lines(scratch / "cut" / "cases.csv");
  const auto cells = [](const std::string& line) {
    std::vector<std::string> fields;
    std::stringstream stream(line);
    for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
    return fields;
  };
  const auto header = cells(lines.at(0));
  const auto row = std::find_if(lines.begin(), lines.end(), [](const std::string& l) { return l.rfind("size_1,", 0) == 0; });
  ASSERT_NE(row, lines.end());
  const auto fields = cells(*row);
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  ASSERT_LT(column("sessions"), fields.size());
  EXPECT_EQ(fields[column("sessions")], "2");
  const double listed = std::stod(fields[column("cpu_time_s")]);
  EXPECT_NEAR(listed, metrics["cpu_time_s"].get<double>(), 1e-9 * metrics["cpu_time_s"].get<double>()) << *row;
}

// A second study on a folder that one is writing into is refused (status 2, nothing written, the
// holder named) while the first runs, and the first goes on to its end. The first is held just
// after it took OUT/study.lock (RUNOUT_DEBUG_STUDY_HOLD: until the file named exists), so that
// the second meets it running, whatever the machine's speed.
TEST(Study, ASecondStudyOnTheSameFolderIsRefusedWhileTheFirstRuns) {
  ScratchFolder scratch("study_lock");
  write_whole_file(scratch / "tiny.toml", study_text());
  const fs::path out = scratch / "out";
  const fs::path go = scratch / "go";
  const std::vector<std::string> arguments = {"study", (scratch / "tiny.toml").string(), "-o", out.string(),
                                              "--group", "friction"};
  ::setenv("RUNOUT_DEBUG_STUDY_HOLD", go.c_str(), 1);
  const int first = testing::start_runout(arguments, scratch.path());
  ::unsetenv("RUNOUT_DEBUG_STUDY_HOLD");
  // Whatever fails below, the first study is let go and waited for (not left held).
  struct Release {
    fs::path go;
    int pid;
    int status = -1;
    int wait() {
      if (status < 0) {
        write_whole_file(go, "");
        status = testing::wait_for(pid);
      }
      return status;
    }
    ~Release() { wait(); }
  } release{go, first};
  const std::string holder = std::to_string(first) + "@";
  bool held = false;
  for (int k = 0; k < 3000 && !held; ++k) {  // at most a minute
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    held = fs::exists(out / "study.lock") && read_whole_file(out / "study.lock").rfind(holder, 0) == 0;
  }
  ASSERT_TRUE(held) << "the first study did not take the lock";
  const auto before = snapshot(out);
  const auto refused = run_runout(arguments, scratch.path());
  EXPECT_EQ(refused.exit_status, 2) << refused.out << refused.err;
  EXPECT_NE(refused.err.find("another runout study (process " + holder), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find(") is writing into " + out.string()), std::string::npos) << refused.err;
  EXPECT_TRUE(snapshot(out) == before) << "the refused study wrote into the folder";
  // Under mpirun rank 0 finds the lock taken and every rank stops with status 2, the reason said
  // once (no rank aborts the others: they decided together).
  if (fs::exists(RUNOUT_MPIEXEC)) {
    std::vector<std::string> mpi = {"-n", "2", "--oversubscribe", RUNOUT_EXE};
    mpi.insert(mpi.end(), arguments.begin(), arguments.end());
    const auto two = testing::run_program(RUNOUT_MPIEXEC, mpi, scratch.path(), 300.0);
    EXPECT_EQ(two.exit_status, 2) << two.out << two.err;
    const std::string reason = "another runout study (process " + holder;
    const auto said = two.err.find(reason);
    EXPECT_NE(said, std::string::npos) << two.err;
    EXPECT_EQ(two.err.find(reason, said + 1), std::string::npos) << "said more than once: " << two.err;
    EXPECT_EQ(two.err.find("MPI_ABORT"), std::string::npos) << two.err;
    EXPECT_TRUE(snapshot(out) == before) << "the refused study under mpirun wrote into the folder";
  }
  EXPECT_EQ(release.wait(), 0);
  EXPECT_TRUE(fs::exists(out / "cases" / "friction_phi40" / "metrics.json"));
  // Once the first has ended the lock is free: the same command runs (and keeps both cases).
  const auto after = run_runout(arguments, scratch.path());
  EXPECT_EQ(after.exit_status, 0) << after.err;
  EXPECT_NE(after.out.find("friction_phi40: done earlier, kept"), std::string::npos) << after.out;
}

// Under mpirun the two ranks share the cases (each runs some: study_case.json says which) and
// every case ends with the numbers of the one-process study, bit for bit: a case's result does
// not depend on where it ran.
TEST(Study, TwoMpiRanksShareTheCasesAndGiveTheNumbersOfOne) {
  if (!fs::exists(RUNOUT_MPIEXEC)) GTEST_SKIP() << "no mpirun (" << RUNOUT_MPIEXEC << ")";
  ScratchFolder scratch("study_mpi");
  write_whole_file(scratch / "tiny.toml", study_text());
  const auto one = run_runout({"study", (scratch / "tiny.toml").string(), "-o", (scratch / "one").string()}, scratch.path());
  ASSERT_EQ(one.exit_status, 0) << one.err;
  const auto two = testing::run_program(RUNOUT_MPIEXEC,
                                        {"-n", "2", "--oversubscribe", RUNOUT_EXE, "study", (scratch / "tiny.toml").string(),
                                         "-o", (scratch / "two").string()},
                                        scratch.path(), 300.0);
  ASSERT_EQ(two.exit_status, 0) << two.out << two.err;
  std::set<int> ranks;
  for (const auto& [id, overrides] : expected_cases) {
    EXPECT_EQ(numbers_of(scratch / "one" / "cases" / id), numbers_of(scratch / "two" / "cases" / id)) << id;
    ranks.insert(json::parse(read_whole_file(scratch / "two" / "cases" / id / "study_case.json")).at("rank").get<int>());
  }
  EXPECT_EQ(ranks, (std::set<int>{0, 1}));
}

// --case runs only the cases named (here one of each group), each with the numbers it has when the
// whole study runs; cases.csv still lists every case, the others "not run".
TEST(Study, CaseOptionRunsOnlyTheCasesNamed) {
  ScratchFolder scratch("study_case");
  write_whole_file(scratch / "tiny.toml", study_text());
  const auto whole = run_runout({"study", (scratch / "tiny.toml").string(), "-o", (scratch / "whole").string()},
                                scratch.path());
  ASSERT_EQ(whole.exit_status, 0) << whole.err;
  const auto some = run_runout({"study", (scratch / "tiny.toml").string(), "-o", (scratch / "some").string(), "--case",
                                "size_2", "--case", "friction_phi40"},
                               scratch.path());
  ASSERT_EQ(some.exit_status, 0) << some.err;
  for (const char* id : {"friction_phi25", "size_1"}) EXPECT_FALSE(fs::exists(scratch / "some" / "cases" / id)) << id;
  for (const char* id : {"friction_phi40", "size_2"}) {
    EXPECT_EQ(numbers_of(scratch / "whole" / "cases" / id), numbers_of(scratch / "some" / "cases" / id)) << id;
  }
  const auto lines = csv_lines(scratch / "some" / "cases.csv");
  ASSERT_EQ(lines.size(), 5u);
  for (const auto& line : lines) {
    if (line.rfind("friction_phi25,", 0) == 0 || line.rfind("size_1,", 0) == 0) {
      EXPECT_NE(line.find(",not run,"), std::string::npos) << line;
    }
    if (line.rfind("friction_phi40,", 0) == 0 || line.rfind("size_2,", 0) == 0) {
      EXPECT_NE(line.find(",finished,"), std::string::npos) << line;
    }
  }
}

// The study's --set replaces each case's own value of a key (docs/sites.md), in either spelling:
// here the zipped aspect ratio by step.width_m. Every case then is the site with that width alone,
// each equal to `runout run` with the --set options the case keeps (the independent path).
TEST(Study, CommandLineSetReplacesTheCasesValueOfAKeyInEitherSpelling) {
  ScratchFolder scratch("study_set_over");
  const std::string study = "[study]\nname = \"over\"\nsite = \"" + test_data("sites/tiny_step").string() + "\"\n"
                            "[[group]]\nname = \"g\"\nset = [\"output.vtk=false\"]\n"
                            "[group.zip]\n\"step.aspect_ratio\" = [2.0, 4.0]\n\"grid.cell_size_m\" = [0.1, 0.05]\n";
  write_whole_file(scratch / "over.toml", study);
  const auto result = run_runout({"study", (scratch / "over.toml").string(), "-o", (scratch / "out").string(), "--set",
                                  "step.width_m=0.2", "--set", "grid.cell_size_m=0.1"},
                                 scratch.path());
  ASSERT_EQ(result.exit_status, 0) << result.out << result.err;
  const auto alone = run_runout({"run", test_data("sites/tiny_step").string(), "-q", "-o", (scratch / "alone").string(),
                                 "--set", "output.vtk=false", "--set", "step.width_m=0.2", "--set", "grid.cell_size_m=0.1"},
                                scratch.path());
  ASSERT_EQ(alone.exit_status, 0) << alone.err;
  for (const char* id : {"g_1", "g_2"}) {
    EXPECT_EQ(numbers_of(scratch / "out" / "cases" / id), numbers_of(scratch / "alone")) << id;
  }
  // cases.csv lists the settings each case ran with: the command line's, not the replaced ones.
  for (const auto& line : csv_lines(scratch / "out" / "cases.csv")) {
    if (line.rfind("g_", 0) != 0) continue;
    EXPECT_EQ(line.find("aspect_ratio"), std::string::npos) << line;
    EXPECT_EQ(line.find("cell_size_m=0.05"), std::string::npos) << line;
  }
}

// A case that failed stays failed in the tables and in the exit status when the study is run again
// (docs/sites.md: 3 when some failed), whether it failed in the time loop (a step forced too large:
// the energy guard) or before release (a material too soft for the relaxation's step: no
// metrics.json); both are kept, not rerun, while this revision would fail them again.
TEST(Study, AFailedCaseStaysFailedWhenTheStudyRunsAgain) {
  ScratchFolder scratch("study_failed");
  write_whole_file(scratch / "failing.toml",
                   "[study]\nname = \"failing\"\nsite = \"" + test_data("sites/tiny_step").string() + "\"\n"
                   "[[group]]\nname = \"g\"\nset = [\"output.vtk=false\"]\nlabels = [\"ok\", \"unstable\", \"soft\"]\n"
                   "[group.zip]\n\"solver.debug_time_step_s\" = [0, 0.01, 0]\n"
                   "\"material.youngs_modulus_MPa\" = [10, 10, 0.0001]\n");
  const std::vector<std::string> command = {"study", (scratch / "failing.toml").string(), "-o", (scratch / "out").string()};
  const auto first = run_runout(command, scratch.path());
  ASSERT_EQ(first.exit_status, 3) << first.out << first.err;
  EXPECT_FALSE(fs::exists(scratch / "out" / "cases" / "g_soft" / "metrics.json")) << "the relaxation did not fail";
  const auto again = run_runout(command, scratch.path());
  EXPECT_EQ(again.exit_status, 3) << again.out << again.err;
  for (const char* id : {"g_unstable", "g_soft"}) {
    EXPECT_NE(again.out.find(std::string(id) + ": failed earlier, kept"), std::string::npos) << again.out;
  }
  EXPECT_NE(again.out.find("some cases failed"), std::string::npos) << again.out;
  const auto lines = csv_lines(scratch / "out" / "cases.csv");
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_NE(lines[1].find("g_ok,g,ok,finished,"), std::string::npos) << lines[1];
  EXPECT_NE(lines[2].find("g_unstable,g,unstable,failed,\"simulation failed: energy"), std::string::npos) << lines[2];
  EXPECT_NE(lines[3].find("g_soft,g,soft,failed,\"simulation failed in the initial relaxation"), std::string::npos)
      << lines[3];
  // Only the case selected decides the status: the one that finished, alone, is 0.
  const auto ok = run_runout({"study", (scratch / "failing.toml").string(), "-o", (scratch / "out").string(), "--case", "g_ok"},
                             scratch.path());
  EXPECT_EQ(ok.exit_status, 0) << ok.out << ok.err;
}

// A --set with --case applies to the cases it runs; those not selected stay in the tables as they
// ran (docs/sites.md), not "stale" and not listed with a setting they never had.
TEST(Study, ACaseNotSelectedStaysInTheTablesAsItRan) {
  ScratchFolder scratch("study_not_selected");
  write_whole_file(scratch / "tiny.toml", study_text());
  const std::vector<std::string> command = {"study", (scratch / "tiny.toml").string(), "-o", (scratch / "out").string()};
  ASSERT_EQ(run_runout(command, scratch.path()).exit_status, 0);
  const auto before = csv_lines(scratch / "out" / "cases.csv");
  std::vector<std::string> one_case = command;
  one_case.insert(one_case.end(), {"--case", "size_2", "--set", "solver.end_time_s=0.1"});
  const auto result = run_runout(one_case, scratch.path());
  ASSERT_EQ(result.exit_status, 0) << result.out << result.err;
  const auto after = csv_lines(scratch / "out" / "cases.csv");
  ASSERT_EQ(after.size(), before.size());
  for (std::size_t k = 1; k < after.size(); ++k) {
    if (after[k].rfind("size_2,", 0) == 0) {
      EXPECT_NE(after[k].find(",finished,"), std::string::npos) << after[k];
      EXPECT_NE(after[k].find("solver.end_time_s=0.1"), std::string::npos) << after[k];
      EXPECT_NE(after[k], before[k]);
    } else {
      EXPECT_EQ(after[k], before[k]) << "a case not selected changed";
    }
  }
  // A case the study file has changed since it ran is "stale" in the tables, selected or not.
  std::string edited = study_text();
  edited.replace(edited.find("[25.0, 40.0]"), 12, "[26.0, 40.0]");
  write_whole_file(scratch / "tiny.toml", edited);
  std::vector<std::string> other_case = command;
  other_case.insert(other_case.end(), {"--case", "size_1"});
  ASSERT_EQ(run_runout(other_case, scratch.path()).exit_status, 0);
  for (const auto& line : csv_lines(scratch / "out" / "cases.csv")) {
    if (line.rfind("friction_phi25,", 0) == 0) EXPECT_NE(line.find(",stale,"), std::string::npos) << line;
    if (line.rfind("friction_phi40,", 0) == 0) EXPECT_NE(line.find(",finished,"), std::string::npos) << line;
  }
}

// Unlabelled cases are numbered from 1 without padding, so that a value added to the end of a list
// leaves the earlier cases their ids (and the study keeps them): with ten values, g_1 ... g_10.
TEST(Study, PositionsAreNumberedSoThatAddingAValueKeepsTheIds) {
  ScratchFolder scratch("study_numbers");
  std::string sizes;
  for (int k = 0; k < 10; ++k) sizes += (k ? ", " : "") + std::to_string(0.05 + 0.001 * k);
  write_whole_file(scratch / "ten.toml", "[study]\nname = \"ten\"\nsite = \"" + test_data("sites/tiny_step").string() +
                                             "\"\n[[group]]\nname = \"g\"\n[group.zip]\n\"grid.cell_size_m\" = [" + sizes + "]\n");
  const auto listed = run_runout({"study", (scratch / "ten.toml").string(), "--list", "-o", (scratch / "out").string()},
                                 scratch.path());
  ASSERT_EQ(listed.exit_status, 0) << listed.err;
  EXPECT_NE(listed.out.find("  g_1  "), std::string::npos) << listed.out;
  EXPECT_NE(listed.out.find("  g_10  "), std::string::npos) << listed.out;
  EXPECT_EQ(listed.out.find("g_01"), std::string::npos) << listed.out;
}

struct BadStudy {
  std::string name;
  std::string text;           // the study file
  std::vector<std::string> extra;  // command-line options
  std::string expected;       // a piece of the message
};

TEST(Study, BadStudiesAreRefusedWithStatusTwoAndNothingWritten) {
  const std::string site = "site = \"" + test_data("sites/tiny_step").string() + "\"\n";
  const std::string group = "[[group]]\nname = \"g\"\n[group.zip]\n\"grid.cell_size_m\" = [0.05]\n";
  const std::vector<BadStudy> bad = {
      {"unknown key", "[study]\nname = \"s\"\n" + site + "colour = \"red\"\n" + group, {}, "bad.toml:4: key 'study.colour'"},
      {"no group", "[study]\nname = \"s\"\n" + site, {}, "at least one [[group]]"},
      {"unequal zip", "[study]\nname = \"s\"\n" + site + "[[group]]\nname = \"g\"\n[group.zip]\n\"step.height_m\" = [0.4, 0.5]\n"
       "\"grid.cell_size_m\" = [0.05]\n", {}, "need equal lengths"},
      {"bad override", "[study]\nname = \"s\"\n" + site + "[[group]]\nname = \"g\"\n[group.zip]\n\"grid.cel_size_m\" = [0.05]\n",
       {}, "case g_1: <--set>: key 'grid.cel_size_m': unknown key; did you mean 'grid.cell_size_m'?"},
      {"bad value", "[study]\nname = \"s\"\n" + site + "[[group]]\nname = \"g\"\n[group.zip]\n\"grid.cell_size_m\" = [-0.05]\n",
       {}, "case g_1"},
      {"folder name", "[study]\nname = \"../up\"\n" + site + group, {}, "bad.toml:2: key 'study.name'"},
      {"syntax", "[study\nname = \"s\"\n", {}, "bad.toml:1"},
      {"unknown group", "[study]\nname = \"s\"\n" + site + group, {"--group", "h"}, "has no group 'h'; its groups: g"},
      {"unknown case", "[study]\nname = \"s\"\n" + site + group, {"--case", "g_2"},
       "has no case 'g_2'; did you mean 'g_1'? (`runout study "},
      {"case outside --group", "[study]\nname = \"s\"\n" + site + group + "[[group]]\nname = \"h\"\n[group.zip]\n"
       "\"grid.cell_size_m\" = [0.1]\n", {"--group", "h", "--case", "g_1"},
       "case 'g_1' is in group 'g', which --group leaves out"},
      // The later would win silently: the cross's 0.05 over the set's 0.025.
      {"key in set and cross", "[study]\nname = \"s\"\n" + site + "[[group]]\nname = \"g\"\nset = [\" grid.cell_size_m = 0.025\"]\n" +
       "[group.cross]\n\"grid.cell_size_m\" = [0.05]\n", {},
       "bad.toml:7: key 'group(g).cross': sets 'grid.cell_size_m', which group(g).set sets: give each key of a group in one place"},
      {"key twice in set", "[study]\nname = \"s\"\n" + site + "[[group]]\nname = \"g\"\nset = [\"step.height_m=0.4\", \"step.height_m=0.3\"]\n" +
       group.substr(group.find("[group.zip]")), {}, "sets 'step.height_m', which it already sets"},
      // 16 lists of 16 values: 2^64 cases, which a size_t product wraps to 0 (a study of no cases).
      {"cross of 2^64 cases", "[study]\nname = \"s\"\n" + site + "[[group]]\nname = \"g\"\n[group.cross]\n" + [] {
         std::string lists;
         for (int k = 0; k < 16; ++k) {
           lists += "\"solver.key" + std::to_string(k) + "\" = [" ;
           for (int v = 0; v < 16; ++v) lists += std::to_string(v) + (v < 15 ? ", " : "]\n");
         }
         return lists;
       }(), {}, "expands to more than 10000 cases in the study"},
      // Both spellings of the column's width in one group: every case would fail at its run.
      {"key in set and zip in its other spelling", "[study]\nname = \"s\"\n" + site + "[[group]]\nname = \"g\"\n"
       "set = [\"step.width_m=0.2\"]\n" + group.substr(group.find("[group.zip]")) + "\"step.aspect_ratio\" = [2.0]\n", {},
       "sets 'step.aspect_ratio', which group(g).set sets (as 'step.width_m', its other spelling)"},
      // friction_A and friction_a: one folder on macOS's and Windows' file systems.
      {"labels differing only in case", "[study]\nname = \"s\"\n" + site + "[[group]]\nname = \"friction\"\n"
       "labels = [\"A\", \"a\"]\n[group.zip]\n\"material.friction_angle_deg\" = [25.0, 40.0]\n", {},
       "makes a case named \"friction_a\", which differs from the case \"friction_A\" only in letter case"},
      {"key in zip and cross", "[study]\nname = \"s\"\n" + site + group + "[group.cross]\n\"grid.cell_size_m\" = [0.05]\n", {},
       "key 'group(g).cross': sets 'grid.cell_size_m', which group(g).zip sets"},
  };
  for (const auto& study : bad) {
    ScratchFolder scratch("bad_study");
    write_whole_file(scratch / "bad.toml", study.text);
    const auto before = snapshot(scratch.path());
    std::vector<std::string> arguments = {"study", (scratch / "bad.toml").string(), "-o", (scratch / "out").string()};
    arguments.insert(arguments.end(), study.extra.begin(), study.extra.end());
    const auto result = run_runout(arguments, scratch.path());
    EXPECT_EQ(result.exit_status, 2) << study.name;
    EXPECT_NE(result.err.find(study.expected), std::string::npos) << study.name << ": " << result.err;
    EXPECT_TRUE(snapshot(scratch.path()) == before) << study.name << ": something was written";
  }
}

}  // namespace
}  // namespace runout::app
