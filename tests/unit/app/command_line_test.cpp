// The command line itself (main.cpp): --version, --help, a missing or unknown subcommand, and
// `runout check` on a good site, which must say what will run and what is left out and why.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "unit/app/runout_process.hpp"

namespace runout::app {
namespace {

using testing::ProcessResult;
using testing::run_program;
using testing::run_runout;
using testing::ScratchFolder;
using testing::snapshot;
using testing::test_data;

TEST(CommandLine, VersionPrintsTheProjectVersion) {
  ScratchFolder scratch("version");
  const ProcessResult result = run_runout({"--version"}, scratch.path());
  EXPECT_EQ(result.exit_status, 0);
  // project(runout VERSION 0.1.0) in CMakeLists.txt; the revision follows in parentheses.
  EXPECT_EQ(result.out.rfind("0.", 0), 0u) << result.out;
  EXPECT_NE(result.out.find(" ("), std::string::npos) << result.out;
}

// The revision in parentheses is the commit the binary was built from, read by git itself from the
// source tree (written at build time, src/app/revision.cmake, so a commit after configuring shows).
TEST(CommandLine, VersionNamesTheCommitTheBinaryWasBuiltFrom) {
  const std::filesystem::path git = "/usr/bin/git";
  ScratchFolder scratch("version_revision");
  if (!std::filesystem::exists(git)) GTEST_SKIP() << "no git to read the source tree's commit";
  const ProcessResult head = run_program(git, {"-C", RUNOUT_SOURCE_DIR, "rev-parse", "--short=12", "HEAD"},
                                         scratch.path());
  if (head.exit_status != 0) GTEST_SKIP() << "the source tree is not a git tree: " << head.err;
  const ProcessResult result = run_runout({"--version"}, scratch.path());
  EXPECT_EQ(result.exit_status, 0);
  const std::string commit = head.out.substr(0, head.out.find('\n'));
  ASSERT_EQ(commit.size(), 12u) << head.out;
  EXPECT_NE(result.out.find(" (" + commit), std::string::npos) << result.out << " is not built from " << commit;
}

TEST(CommandLine, HelpListsTheSubcommands) {
  ScratchFolder scratch("help");
  const ProcessResult result = run_runout({"--help"}, scratch.path());
  EXPECT_EQ(result.exit_status, 0);
  EXPECT_NE(result.out.find("run"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("Simulate a site"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("check"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("Validate a site"), std::string::npos) << result.out;
}

TEST(CommandLine, RunHelpListsItsOptions) {
  ScratchFolder scratch("run_help");
  const ProcessResult result = run_runout({"run", "--help"}, scratch.path());
  EXPECT_EQ(result.exit_status, 0);
  for (const char* option : {"SITE", "--output", "--set", "--overwrite", "--quiet"}) {
    EXPECT_NE(result.out.find(option), std::string::npos) << option << " in " << result.out;
  }
}

TEST(CommandLine, NoSubcommandIsBadUse) {
  ScratchFolder scratch("no_subcommand");
  const ProcessResult result = run_runout({}, scratch.path());
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_NE(result.err.find("subcommand"), std::string::npos) << result.err;
  EXPECT_EQ(result.out, "");
}

TEST(CommandLine, UnknownSubcommandIsBadUse) {
  ScratchFolder scratch("unknown_subcommand");
  const ProcessResult result = run_runout({"frobnicate"}, scratch.path());
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_FALSE(result.err.empty());
  EXPECT_EQ(result.out, "");
}

TEST(CommandLine, RunWithoutSiteIsBadUse) {
  ScratchFolder scratch("run_without_site");
  const auto before = snapshot(scratch.path());
  const ProcessResult result = run_runout({"run"}, scratch.path());
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_NE(result.err.find("SITE"), std::string::npos) << result.err;
  EXPECT_EQ(snapshot(scratch.path()), before);
}

TEST(CommandLine, AnEmptyNameIsBadUseNotTheDefaultFolder) {
  // -o "$OUT" with OUT unset: without the check, run wrote to out/<site name> in the working folder.
  ScratchFolder scratch("empty_name");
  const std::string site = test_data("sites/tiny_step").string();
  const auto before = snapshot(scratch.path());
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"run", site, "-o", ""}, "--output"},
      {{"run", site, "--resume", ""}, "--resume"},
      {{"run", ""}, "SITE"},
      {{"check", ""}, "SITE"},
      {{"study", ""}, "STUDY"},
      {{"study", test_data("studies/validation_ci.toml").string(), "-o", ""}, "--output"},
  };
  for (const auto& [arguments, option] : cases) {
    const ProcessResult result = run_runout(arguments, scratch.path());
    EXPECT_EQ(result.exit_status, 2) << option;
    EXPECT_NE(result.err.find(option + ": an empty name (an unset shell variable?)"), std::string::npos) << result.err;
  }
  EXPECT_EQ(snapshot(scratch.path()), before);
}

TEST(CommandLine, CheckSaysWhatWillRunWithoutWritingAnything) {
  ScratchFolder scratch("check");
  const ProcessResult result = run_runout({"check", test_data("sites/tiny_step").string()}, scratch.path());
  EXPECT_EQ(result.exit_status, 0) << result.err;
  EXPECT_EQ(result.err, "");
  const std::string& out = result.out;
  EXPECT_NE(out.find("site tiny_step (step_collapse)"), std::string::npos) << out;
  EXPECT_NE(out.find("physics that will run"), std::string::npos) << out;
  EXPECT_NE(out.find("left out"), std::string::npos) << out;
  // A dry scene: pore pressure is left out, with its reason.
  EXPECT_NE(out.find("- pore pressure: no water table"), std::string::npos) << out;
  // (0.2 / 0.05) (0.4 / 0.05) 2^2 = 128 points.
  EXPECT_NE(out.find("points: 128 (2 x 2 a cell)"), std::string::npos) << out;
  EXPECT_NE(out.find("granular_phi30"), std::string::npos) << out;
  EXPECT_TRUE(snapshot(scratch.path()).empty()) << "check writes nothing";
}

TEST(CommandLine, CheckAppliesOverrides) {
  ScratchFolder scratch("check_set");
  // 3 x 3 points a cell: 4 * 8 * 9 = 288 points.
  const ProcessResult result = run_runout(
      {"check", test_data("sites/tiny_step").string(), "--set", "grid.points_per_cell=3"}, scratch.path());
  EXPECT_EQ(result.exit_status, 0) << result.err;
  EXPECT_NE(result.out.find("points: 288 (3 x 3 a cell)"), std::string::npos) << result.out;
}

TEST(CommandLine, SiteAfterTheOverridesIsStillTheSite) {
  // --set took every argument up to the next option, so a SITE written after it was taken for an
  // override and the command said "SITE is required". Each --set takes one value now.
  ScratchFolder scratch("site_after_set");
  const ProcessResult result = run_runout({"check", "--set", "grid.points_per_cell=3", test_data("sites/tiny_step").string(),
                                           "--set", "output.vtk=false"},
                                          scratch.path());
  EXPECT_EQ(result.exit_status, 0) << result.err;
  EXPECT_NE(result.out.find("points: 288 (3 x 3 a cell)"), std::string::npos) << result.out;
  // Two settings after one --set: the second is named as unexpected, not read as a setting.
  const ProcessResult two = run_runout({"check", test_data("sites/tiny_step").string(), "--set", "grid.points_per_cell=3",
                                        "output.vtk=false"},
                                       scratch.path());
  EXPECT_EQ(two.exit_status, 2);
  EXPECT_NE(two.err.find("output.vtk=false"), std::string::npos) << two.err;
  // The same for the study's --group before STUDY.
  const ProcessResult study = run_runout(
      {"study", "--group", "coarse", test_data("studies/validation_ci.toml").string(), "--list", "-o", (scratch / "s").string()},
      scratch.path());
  EXPECT_EQ(study.exit_status, 0) << study.err;
}

TEST(CommandLine, CheckOfTheSmallestSiteUsesTheDefaults) {
  ScratchFolder scratch("check_minimal");
  const ProcessResult result = run_runout({"check", test_data("good/step_minimal").string()}, scratch.path());
  EXPECT_EQ(result.exit_status, 0) << result.err;
  // Defaults (docs/sites.md): H_ini = 0.6 m, a = 3.2, so L_ini = 0.1875 m = 15 cells of 0.0125 m,
  // and H_ini / h = 48 cells: 15 * 48 * 2^2 = 2880 points.
  EXPECT_NE(result.out.find("points: 2880 (2 x 2 a cell)"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("column is 15 cells wide"), std::string::npos) << result.out;
}

}  // namespace
}  // namespace runout::app
