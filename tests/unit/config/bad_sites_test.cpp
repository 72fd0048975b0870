// Every malformed site in tests/data/bad/ must fail with a ConfigError naming the right file, line
// and key, with a message that says what is wrong. The expected lines were read off the files by
// hand (they are short and each opens with a comment saying what is wrong with it).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "config/site_config.hpp"
#include "unit/config/bad_sites_table.hpp"

namespace runout::config {
namespace {

namespace fs = std::filesystem;

const fs::path bad_sites = fs::path(RUNOUT_TEST_DATA_DIR) / "bad";

using runout::testing::BadSite;
const std::vector<BadSite>& cases = runout::testing::bad_site_table;

TEST(BadSites, EachFailsWithFileLineKeyAndMessage) {
  for (const BadSite& bad : cases) {
    SCOPED_TRACE(bad.site);
    try {
      load_site(bad_sites / bad.site);
      ADD_FAILURE() << "loaded without error";
    } catch (const ConfigError& error) {
      const fs::path expected_file = (bad_sites / bad.file).lexically_normal();
      EXPECT_EQ(error.file().lexically_normal(), expected_file);
      EXPECT_EQ(error.line(), bad.line);
      EXPECT_EQ(error.key(), bad.key);
      const std::string what = error.what();
      EXPECT_NE(what.find(bad.fragment), std::string::npos) << what;
      // what() leads with file:line: so that terminals and editors link to the place.
      const std::string prefix = error.file().string() + (bad.line > 0 ? ":" + std::to_string(bad.line) : "") + ": ";
      EXPECT_EQ(what.rfind(prefix, 0), 0u) << what;
    }
  }
}

TEST(BadSites, TableCoversEveryBadSite) {
  // A bad site added without an expectation would otherwise go untested.
  std::set<std::string> listed;
  for (const BadSite& bad : cases) listed.insert(bad.site);
  for (const auto& item : fs::directory_iterator(bad_sites)) {
    EXPECT_TRUE(listed.count(item.path().filename().string())) << item.path();
  }
  EXPECT_GE(cases.size(), 12u);
}

TEST(BadSites, MissingMaterialSaysWhereItLooked) {
  try {
    load_site(bad_sites / "missing_material");
    FAIL() << "loaded without error";
  } catch (const ConfigError& error) {
    const std::string what = error.what();
    const fs::path site_materials = bad_sites / "missing_material" / "materials" / "granular_phi3.toml";
    const fs::path repo_materials = fs::path(RUNOUT_MATERIALS_DIR) / "granular_phi3.toml";
    EXPECT_NE(what.find(site_materials.string()), std::string::npos) << what;
    EXPECT_NE(what.find(repo_materials.string()), std::string::npos) << what;
    EXPECT_NE(what.find("close matches: 'granular_phi30'"), std::string::npos) << what;
  }
}

TEST(BadSites, SiteThatIsNeitherFolderNorTomlFile) {
  try {
    load_site(bad_sites / "no_site_toml" / "README.txt");
    FAIL() << "loaded without error";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("is neither a folder holding site.toml nor a .toml file"), std::string::npos);
    EXPECT_EQ(error.line(), 0);
  }
  try {
    load_site(bad_sites / "no_such_site");
    FAIL() << "loaded without error";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("no such file or folder"), std::string::npos);
  }
}

// Inputs too large to keep in tests/data/bad, written to a scratch folder; found by fuzzing
// (tests/fuzz/fuzz_sites.py) unless said otherwise.
class ScratchSite {
 public:
  explicit ScratchSite(const std::string& name)
      : folder_(fs::temp_directory_path() / ("runout_bad_sites_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(folder_);
    fs::create_directories(folder_);
  }
  ~ScratchSite() { fs::remove_all(folder_); }
  fs::path write(const std::string& text) const {
    std::ofstream(folder_ / "site.toml", std::ios::binary) << text;
    return folder_;
  }

 private:
  fs::path folder_;
};

ConfigError load_error(const fs::path& site, const std::vector<std::string>& overrides = {}) {
  try {
    load_site(site, overrides);
  } catch (const ConfigError& error) {
    return error;
  }
  ADD_FAILURE() << "loaded without error";
  return ConfigError("", 0, "", "");
}

TEST(BadSites, NestedOverrideIsTextNotACrash) {
  // --set step.height_m=[[[...: the override is parsed as TOML, whose parser recursed once a level
  // (a crash at 100,000 levels); deep nesting now stays text and fails the type check.
  const ConfigError error = load_error(RUNOUT_TEST_DATA_DIR "/good/step_minimal", {"step.height_m=" + std::string(100000, '[')});
  EXPECT_EQ(error.file(), fs::path("<--set>"));
  EXPECT_EQ(error.key(), "step.height_m");
  // The 100,000 brackets are quoted as their first 80, then the length.
  EXPECT_NE(std::string(error.what()).find("got the string \"" + std::string(80, '[') + "... (100000 bytes)\""),
            std::string::npos)
      << error.what();
}

TEST(BadSites, MegabyteKeyIsReportedAsUnknown) {
  // A key of 1,000,000 characters: the "did you mean" search compared it with every key at a cost
  // of the product of the lengths (about a minute); it cannot be close to any and is now skipped.
  const ScratchSite scratch("long_key");
  const std::string key(1000000, 'k');
  const ConfigError error = load_error(scratch.write("[site]\nkind = \"step_collapse\"\n[step]\n" + key + " = 1\n"));
  EXPECT_EQ(error.line(), 4);
  EXPECT_EQ(error.key(), "step." + key);
  const std::string what = error.what();
  // The message quotes the key's first 200 bytes, then its length.
  EXPECT_NE(what.find("key 'step." + std::string(195, 'k') + "... (1000005 bytes)': unknown key; keys of [step]: 'height_m'"),
            std::string::npos)
      << what.substr(0, 400);
}

TEST(BadSites, ControlCharactersAreWrittenOut) {
  // Not a crash, but noticed while fuzzing: a string with an escape sequence and a newline was
  // echoed as it was, so that the message spanned lines and could recolour the terminal. TOML's
  // \u001b and \n are the bytes 0x1b and 0x0a in the value; the message writes them as \x1b and \n.
  const ScratchSite scratch("control_characters");
  const ConfigError error =
      load_error(scratch.write("[site]\nkind = \"step_collapse\"\n[base]\nmodel = \"a\\u001b[31mb\\nc\"\n"));
  const std::string what = error.what();
  EXPECT_EQ(error.key(), "base.model");
  EXPECT_NE(what.find("(got \"a\\x1b[31mb\\nc\")"), std::string::npos) << what;
  EXPECT_EQ(what.find_first_of("\n\x1b"), std::string::npos) << what;
}

TEST(BadSites, FileLargerThanSixteenMebibytes) {
  // Not found by fuzzing: a "regular file" of unbounded size (/proc/kcore) named as a material
  // would be read whole. 16 MiB + 1 byte of comment lines is refused before parsing.
  const ScratchSite scratch("large_file");
  std::string text = "[site]\nkind = \"step_collapse\"\n";
  const std::string comment = "# " + std::string(61, 'c') + "\n";  // 64 bytes
  while (text.size() <= (std::size_t{16} << 20)) text += comment;
  const ConfigError error = load_error(scratch.write(text));
  EXPECT_EQ(error.line(), 0);
  EXPECT_EQ(error.key(), "");
  EXPECT_NE(std::string(error.what()).find("is larger than 16 MiB"), std::string::npos) << error.what();
}

}  // namespace
}  // namespace runout::config
