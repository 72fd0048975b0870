// The schema: its defaults obey its own ranges, its text helpers say what they should, and
// docs/sites.md holds the reference rendered from it, so the docs cannot drift from the code.
//
// Regenerate the reference in docs/sites.md after changing the schema:
//   RUNOUT_REGENERATE_DOCS=1 /work/build-config/tests/runout_unit_config_tests --gtest_filter='SchemaDocs.*'
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "config/site_config.hpp"
#include "config/site_schema.hpp"

namespace runout::config::schema {
namespace {

namespace fs = std::filesystem;

const fs::path docs_file = fs::path(RUNOUT_SOURCE_DIR) / "docs" / "sites.md";
const std::string generated_begin = "<!-- Generated from src/config/site_schema.cpp";
const std::string generated_end = "<!-- End of generated reference. -->\n";

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

template <class Config>
void expect_default_within_its_range(const KeySpec<Config>& key) {
  SCOPED_TRACE(key.path);
  if (key.presence != Presence::defaulted || !key.get) return;
  const Value value = key.get(Config{});
  if (key.type == ValueType::string) {
    if (key.choices.empty()) return;
    const std::string text = std::get<std::string>(value);
    EXPECT_NE(std::find(key.choices.begin(), key.choices.end(), text), key.choices.end()) << text;
    return;
  }
  if (key.type == ValueType::boolean) return;
  const double number = key.type == ValueType::real ? std::get<double>(value) / key.unit.to_si
                                                    : static_cast<double>(std::get<std::int64_t>(value));
  if (key.range.lower) {
    EXPECT_TRUE(key.range.lower->inclusive ? number >= key.range.lower->value : number > key.range.lower->value) << number;
  }
  if (key.range.upper) {
    EXPECT_TRUE(key.range.upper->inclusive ? number <= key.range.upper->value : number < key.range.upper->value) << number;
  }
}

TEST(Schema, DefaultsLieWithinTheirOwnRangesAndChoices) {
  for (const auto& key : site_keys()) expect_default_within_its_range(key);
  for (const auto& key : material_keys()) expect_default_within_its_range(key);
}

TEST(Schema, KeysAreUniqueAndReferToKnownKeys) {
  std::set<std::string> paths;
  for (const auto& key : site_keys()) {
    EXPECT_TRUE(paths.insert(key.path).second) << key.path;
    EXPECT_FALSE(key.help.empty()) << key.path;
    if (!key.range.upper_key.empty()) EXPECT_NE(find_site_key(key.range.upper_key), nullptr) << key.path;
    if (!key.alternative.empty()) EXPECT_EQ(find_site_key(key.alternative)->alternative, key.path);
  }
  for (const auto& key : material_keys()) {
    EXPECT_TRUE(paths.insert(key.path).second) << key.path;
    EXPECT_FALSE(key.help.empty()) << key.path;
    EXPECT_EQ(key.path.rfind("material.", 0), 0u) << key.path;  // overrides rely on the prefix
    if (!key.range.upper_key.empty()) EXPECT_NE(find_material_key(key.range.upper_key), nullptr) << key.path;
    if (!key.alternative.empty()) EXPECT_EQ(find_material_key(key.alternative)->alternative, key.path);
  }
}

TEST(Schema, TextHelpers) {
  EXPECT_EQ(format_number(0.0125), "0.0125");
  EXPECT_EQ(format_number(1e-5), "1e-5");
  EXPECT_EQ(format_number(20000), "20000");
  EXPECT_EQ(format_number(1e6), "1e6");
  EXPECT_EQ(format_number(1.5e8), "1.5e8");
  EXPECT_EQ(format_number(2.5e-5), "2.5e-5");
  EXPECT_EQ(format_number(-0.01), "-0.01");
  EXPECT_EQ(describe_range({Bound{0, false}, Bound{100, true}, {}}), "(0, 100]");
  EXPECT_EQ(describe_range({Bound{0, true}, Bound{0.5, false}, {}}), "[0, 0.5)");
  EXPECT_EQ(describe_range({Bound{0, true}, std::nullopt, {}}), ">= 0");
  // Classic distances: kitten -> sitting is 3 edits; a transposition counts once.
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3);
  EXPECT_EQ(edit_distance("grdi", "grid"), 1);
  EXPECT_EQ(edit_distance("", "abc"), 3);
  const std::vector<std::string> tables = {"site", "step", "base", "walls", "grid", "solver"};
  EXPECT_EQ(closest_matches("grd", tables), (std::vector<std::string>{"grid"}));
  EXPECT_TRUE(closest_matches("xylophone", tables).empty());
}

TEST(SchemaDocs, DocsHoldTheGeneratedReference) {
  const std::string reference = schema_reference_markdown();
  std::string docs = read_text(docs_file);
  if (std::getenv("RUNOUT_REGENERATE_DOCS")) {
    const auto begin = docs.find(generated_begin);
    const auto end = docs.find(generated_end);
    ASSERT_NE(begin, std::string::npos) << "docs/sites.md has no generated block to replace";
    ASSERT_NE(end, std::string::npos);
    docs.replace(begin, end + generated_end.size() - begin, reference);
    std::ofstream(docs_file) << docs;
  }
  EXPECT_NE(docs.find(reference), std::string::npos)
      << "docs/sites.md is out of date with the schema; regenerate it (see the top of this test file)";
}

TEST(SchemaDocs, DocsListEveryKeyUnderItsTable) {
  const std::string docs = read_text(docs_file);
  auto expect_listed = [&](const std::string& table, const std::string& leaf) {
    const auto heading = docs.find("### [" + table + "]\n");
    ASSERT_NE(heading, std::string::npos) << table;
    const auto next = docs.find("### [", heading + 1);
    const auto row = docs.find("| `" + leaf + "` |", heading);
    EXPECT_TRUE(row != std::string::npos && row < next) << table << "." << leaf;
  };
  for (const auto& key : site_keys()) expect_listed(key.table(), key.leaf());
  for (const auto& key : material_keys()) expect_listed(key.table(), key.leaf());
}

}  // namespace
}  // namespace runout::config::schema
