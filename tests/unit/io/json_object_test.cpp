// The JSON builder (io/json_object.hpp), its text parsed back with nlohmann_json.
#include "io/json_object.hpp"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "io/output_error.hpp"
#include "unit/io/temporary_folder.hpp"

namespace runout::io {
namespace {

using testing::read_whole_file;
using testing::TemporaryFolder;

TEST(JsonObject, EveryKindOfValueRoundTrips) {
  JsonObject units;
  units.set("length", "m").set("time", "s");
  JsonObject probe;
  probe.set("x_m", 0.5);
  const std::int64_t big = (std::int64_t{1} << 53) + 1;  // not representable as a double
  JsonObject root;
  root.set("site", std::string("step_collapse"))
      .set("delta_L_m", 0.8625)
      .set("n_points", 2880)
      .set("n_steps", std::size_t{123456})
      .set("big", big)
      .set("huge_unsigned", std::numeric_limits<std::uint64_t>::max())
      .set("converged", true)
      .set("label", "literal")  // a string literal, not a bool
      .set("front_m", std::vector<double>{0.1875, 0.5, 1.05})
      .set("materials", std::vector<std::string>{"granular_phi30", "alluvium"})
      .set("probes", std::vector<JsonObject>{probe, probe})
      .set("units", units)
      .set_null("comment");
  const auto parsed = nlohmann::json::parse(root.dump());
  EXPECT_EQ(parsed["site"], "step_collapse");
  EXPECT_EQ(parsed["delta_L_m"].get<double>(), 0.8625);
  EXPECT_TRUE(parsed["n_points"].is_number_integer());
  EXPECT_EQ(parsed["n_points"].get<int>(), 2880);
  EXPECT_EQ(parsed["n_steps"].get<std::size_t>(), 123456u);
  EXPECT_EQ(parsed["big"].get<std::int64_t>(), big);
  EXPECT_EQ(parsed["huge_unsigned"].get<std::uint64_t>(), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(parsed["converged"], true);
  EXPECT_EQ(parsed["label"], "literal");
  EXPECT_EQ(parsed["front_m"], (nlohmann::json{0.1875, 0.5, 1.05}));
  EXPECT_EQ(parsed["materials"][1], "alluvium");
  EXPECT_EQ(parsed["probes"].size(), 2u);
  EXPECT_EQ(parsed["probes"][1]["x_m"].get<double>(), 0.5);
  EXPECT_EQ(parsed["units"]["time"], "s");
  EXPECT_TRUE(parsed["comment"].is_null());
}

TEST(JsonObject, DoublesRoundTripExactly) {
  JsonObject root;
  const double third = 1.0 / 3.0;
  root.set("third", third).set("tiny", 4.9e-324);
  const auto parsed = nlohmann::json::parse(root.dump());
  EXPECT_EQ(parsed["third"].get<double>(), third);
  EXPECT_EQ(parsed["tiny"].get<double>(), 4.9e-324);
}

TEST(JsonObject, NonFiniteNumbersAreNull) {
  const double inf = std::numeric_limits<double>::infinity();
  JsonObject root;
  root.set("nan", std::nan("")).set("inf", inf).set("series", std::vector<double>{1.0, -inf, 2.0});
  const auto parsed = nlohmann::json::parse(root.dump());
  EXPECT_TRUE(parsed["nan"].is_null());
  EXPECT_TRUE(parsed["inf"].is_null());
  EXPECT_EQ(parsed["series"], (nlohmann::json{1.0, nullptr, 2.0}));
}

TEST(JsonObject, KeysKeepTheirFirstOrderAndSettingAgainReplaces) {
  JsonObject root;
  root.set("z", 1).set("a", 2).set("m", 3).set("z", 4);
  EXPECT_EQ(root.dump(-1), R"({"z":4,"a":2,"m":3})");
  EXPECT_EQ(root.size(), 3u);
  EXPECT_TRUE(root.contains("a"));
  EXPECT_FALSE(root.contains("b"));
}

TEST(JsonObject, CopiesAreIndependentAndMovedFromObjectsAreEmpty) {
  JsonObject original;
  original.set("a", 1);
  JsonObject copy = original;
  copy.set("b", 2);
  EXPECT_EQ(original.dump(-1), R"({"a":1})");
  JsonObject moved = std::move(copy);
  EXPECT_EQ(moved.dump(-1), R"({"a":1,"b":2})");
  EXPECT_EQ(copy.dump(-1), "{}");  // NOLINT(bugprone-use-after-move): documented state
  copy.set("c", 3);
  EXPECT_EQ(copy.dump(-1), R"({"c":3})");
}

TEST(JsonFile, WritesValidJsonEndingInANewline) {
  TemporaryFolder folder;
  JsonObject root;
  root.set("runout_m", 0.8625);
  write_json_atomically(folder / "metrics.json", root);
  const std::string text = read_whole_file(folder / "metrics.json");
  EXPECT_EQ(text.back(), '\n');
  EXPECT_EQ(nlohmann::json::parse(text)["runout_m"].get<double>(), 0.8625);
}

TEST(JsonFile, InvalidTextIsRefusedAndTheOldFileKept) {
  TemporaryFolder folder;
  write_json_atomically(folder / "metrics.json", std::string_view(R"({"old": true})"));
  EXPECT_THROW(write_json_atomically(folder / "metrics.json", std::string_view(R"({"new": )")), OutputError);
  EXPECT_EQ(nlohmann::json::parse(read_whole_file(folder / "metrics.json"))["old"], true);
  EXPECT_EQ(folder.entries(), std::vector<std::string>{"metrics.json"});
}

}  // namespace
}  // namespace runout::io
