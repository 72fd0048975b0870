// Bad input through the command line: every malformed site of tests/data/bad/ and a few bad
// --set overrides must make `runout check` and `runout run` stop with exit status 2 (main.cpp),
// one message on stderr naming the file, the line and the key, nothing on stdout, and - for
// `run` - no trace in the output folder. The expected file, line, key and message fragment of each
// bad site are in tests/unit/config/bad_sites_table.hpp (read off the files by hand).
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "unit/app/runout_process.hpp"
#include "unit/config/bad_sites_table.hpp"

namespace runout::app {
namespace {

namespace fs = std::filesystem;
using testing::ProcessResult;
using testing::run_runout;
using testing::ScratchFolder;
using testing::snapshot;
using testing::test_data;

constexpr int exit_bad_input = 2;  // main.cpp: "2 bad input"

using runout::testing::BadSite;
const std::vector<BadSite>& bad_sites = runout::testing::bad_site_table;

// Shown in test names and failure messages (instead of the struct's bytes).
void PrintTo(const BadSite& bad, std::ostream* stream) { *stream << bad.site; }

// The message of docs/sites.md, "Errors": "error: FILE:LINE: key 'KEY': PROBLEM ..." with ":LINE"
// left out for the file as a whole and "key 'KEY': " left out when no key is at fault.
void expect_names_file_line_key(const ProcessResult& result, const BadSite& bad) {
  const std::string where = "bad/" + bad.file + (bad.line > 0 ? ":" + std::to_string(bad.line) : "") + ": ";
  EXPECT_NE(result.err.find(where), std::string::npos) << "expected '" << where << "' in: " << result.err;
  if (!bad.key.empty()) {
    EXPECT_NE(result.err.find(where + "key '" + bad.key + "': "), std::string::npos) << result.err;
  }
  EXPECT_NE(result.err.find(bad.fragment), std::string::npos) << result.err;
  EXPECT_EQ(result.err.rfind("error: ", 0), 0u) << result.err;
  // One message, one line: the error and nothing else (no progress, no partial summary).
  EXPECT_EQ(result.err.find('\n'), result.err.size() - 1) << result.err;
  EXPECT_EQ(result.out, "") << "nothing may be printed on stdout when the input is bad";
}

class BadSiteThroughCommandLine : public ::testing::TestWithParam<BadSite> {
 protected:
  ScratchFolder scratch{"bad_site"};
  std::string site() const { return test_data("bad/" + GetParam().site).string(); }
};

TEST_P(BadSiteThroughCommandLine, CheckExitsWithStatus2AndNamesFileAndKey) {
  const ProcessResult result = run_runout({"check", site()}, scratch.path());
  EXPECT_EQ(result.exit_status, exit_bad_input);
  expect_names_file_line_key(result, GetParam());
}

TEST_P(BadSiteThroughCommandLine, RunCreatesNoOutputFolder) {
  const fs::path output = scratch / "out";
  const auto before = snapshot(scratch.path());  // the whole working folder: no default out/ either
  const ProcessResult result = run_runout({"run", site(), "-o", output.string()}, scratch.path());
  EXPECT_EQ(result.exit_status, exit_bad_input);
  expect_names_file_line_key(result, GetParam());
  EXPECT_FALSE(fs::exists(output));
  EXPECT_EQ(snapshot(scratch.path()), before);
}

TEST_P(BadSiteThroughCommandLine, RunLeavesAnExistingOutputFolderUntouched) {
  const fs::path output = scratch / "out";
  fs::create_directories(output / "frames");
  testing::write_whole_file(output / "marker.txt", "a user's file\n");
  testing::write_whole_file(output / "metrics.json", "{\"from\": \"an earlier run\"}\n");
  const auto before = snapshot(scratch.path());
  ASSERT_EQ(before.size(), 4u);  // out, out/frames, out/marker.txt, out/metrics.json
  const ProcessResult result = run_runout({"run", site(), "-o", output.string(), "--overwrite"}, scratch.path());
  EXPECT_EQ(result.exit_status, exit_bad_input);
  expect_names_file_line_key(result, GetParam());
  // Even with --overwrite, bad input must not cost the user the earlier outputs.
  EXPECT_EQ(snapshot(scratch.path()), before);
}

std::string test_name(const ::testing::TestParamInfo<BadSite>& info) {
  std::string name = info.param.site;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(EveryBadSite, BadSiteThroughCommandLine, ::testing::ValuesIn(bad_sites), test_name);

TEST(BadSitesTable, CoversEveryBadSite) {
  // A bad site added to tests/data/bad without an expectation here would go untested.
  std::set<std::string> listed;
  for (const BadSite& bad : bad_sites) listed.insert(bad.site);
  std::set<std::string> on_disk;
  for (const auto& item : fs::directory_iterator(test_data("bad"))) on_disk.insert(item.path().filename().string());
  EXPECT_EQ(listed, on_disk);
}

// Overrides that the tiny good site would otherwise accept; each must be refused by name.
struct BadOverride {
  std::string setting;   // as given to --set
  std::string fragment;  // in the message, after "<--set>: "
};

const std::vector<BadOverride> bad_overrides = {
    {"grid.cel_size_m=0.05", "key 'grid.cel_size_m': unknown key; did you mean 'grid.cell_size_m'?"},
    {"grid.cell_size_m=-0.01", "key 'grid.cell_size_m': must be > 0 (got -0.01)"},
    {"material.friction_angle_deg=95", "key 'material.friction_angle_deg': must be <= 89 (got 95)"},
    {"grid.cell_size_m=abc", "key 'grid.cell_size_m': expected a number"},
    {"grid.points_per_cell=2.5", "key 'grid.points_per_cell': must be an integer (got 2.5)"},
    {"solver.fbar=1", "key 'solver.fbar': expected true or false"},
    {"grid.shape_function=cubic", "key 'grid.shape_function': must be one of \"bspline2\", \"linear\""},
    // 0.5 s between samples is more than the site file's frame interval of 0.02 s.
    {"output.sample_interval_s=0.5", "key 'output.sample_interval_s': must be <= output.frame_interval_s"},
    {"no_equals_sign", "expected key=value"},
    {"grid=0.05", "key 'grid': is a table, not a key: --set takes one of its keys, KEY=VALUE (grid.cell_size_m, "},
    {"material.softening=0.2", "key 'material.softening': is a table, not a key: --set takes one of its keys, KEY=VALUE (material.softening."},
    // site.name names the output folder out/NAME: not a path, not empty (the run would land in out/).
    {"site.name=/tmp/elsewhere", "key 'site.name': \"/tmp/elsewhere\" is not allowed: it names the output folder (out/NAME)"},
    {"site.name=../up", "key 'site.name': \"../up\" is not allowed"},
    {"site.name=", "key 'site.name': \"\" is not allowed"},
    // The column is 0.2 m wide in cells of 0.05 m: the domain must reach 0.3 m (0.3 itself passes).
    {"step.domain_length_m=0.25", "key 'step.domain_length_m': must leave at least two cells beyond the column, "
                                  "L_ini + 2 h = 0.2 + 2 x 0.05 = 0.3 m (got 0.25)"},
};

void PrintTo(const BadOverride& bad, std::ostream* stream) { *stream << "--set " << bad.setting; }

class BadOverrideThroughCommandLine : public ::testing::TestWithParam<BadOverride> {
 protected:
  ScratchFolder scratch{"bad_set"};
  const std::string site = test_data("sites/tiny_step").string();
};

void expect_names_override(const ProcessResult& result, const BadOverride& bad) {
  EXPECT_EQ(result.exit_status, exit_bad_input);
  EXPECT_NE(result.err.find("error: <--set>: " + bad.fragment), std::string::npos) << result.err;
  EXPECT_EQ(result.out, "");
}

TEST_P(BadOverrideThroughCommandLine, CheckRefusesItByName) {
  expect_names_override(run_runout({"check", site, "--set", GetParam().setting}, scratch.path()), GetParam());
}

TEST_P(BadOverrideThroughCommandLine, RunRefusesItAndWritesNothing) {
  const fs::path output = scratch / "out";
  // A good override before the bad one: every --set is checked, not only the first.
  const ProcessResult result =
      run_runout({"run", site, "-o", output.string(), "-q", "--set", "solver.end_time_s=0.01", "--set",
                  GetParam().setting},
                 scratch.path());
  expect_names_override(result, GetParam());
  EXPECT_FALSE(fs::exists(output));
}

std::string override_name(const ::testing::TestParamInfo<BadOverride>& info) {
  std::string name = info.param.setting;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(Overrides, BadOverrideThroughCommandLine, ::testing::ValuesIn(bad_overrides), override_name);

TEST(RepeatedOverride, EveryCommandRefusesAKeyTypedTwiceAndWritesNothing) {
  ScratchFolder scratch("repeated_set");
  const std::string site = test_data("sites/tiny_step").string();
  const std::vector<std::string> twice = {"--set", "step.height_m=0.4", "--set", "step.height_m=0.3"};
  const std::string expected =
      "error: <--set>: key 'step.height_m': given twice (--set step.height_m=0.4, then --set step.height_m=0.3)";
  const auto with = [&](std::vector<std::string> arguments) {
    arguments.insert(arguments.end(), twice.begin(), twice.end());
    return run_runout(arguments, scratch.path());
  };
  for (const ProcessResult& result :
       {with({"check", site}), with({"run", site, "-o", (scratch / "out").string(), "-q"}),
        with({"study", test_data("studies/validation_ci.toml").string(), "-o", (scratch / "study").string()})}) {
    EXPECT_EQ(result.exit_status, exit_bad_input) << result.err;
    EXPECT_NE(result.err.find(expected), std::string::npos) << result.err;
  }
  EXPECT_FALSE(fs::exists(scratch / "out"));
  EXPECT_FALSE(fs::exists(scratch / "study"));
}

}  // namespace
}  // namespace runout::app
