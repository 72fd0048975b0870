// Every malformed site in tests/data/bad/ must fail with a ConfigError naming the right file, line
// and key, with a message that says what is wrong. The expected lines were read off the files by
// hand (they are short and each opens with a comment saying what is wrong with it).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "config/site_config.hpp"

namespace runout::config {
namespace {

namespace fs = std::filesystem;

const fs::path bad_sites = fs::path(RUNOUT_TEST_DATA_DIR) / "bad";

struct BadSite {
  std::string site;      // folder or .toml under tests/data/bad
  std::string file;      // the file the error must name, relative to tests/data/bad
  int line;              // 0 = the file as a whole
  std::string key;       // "" = no single key (syntax errors, SITE itself)
  std::string fragment;  // part of what()
};

const std::vector<BadSite> cases = {
    {"unknown_key_typo", "unknown_key_typo/site.toml", 6, "grid.cel_size_m", "unknown key; did you mean 'grid.cell_size_m'?"},
    {"key_in_wrong_table", "key_in_wrong_table/site.toml", 7, "step.cell_size_m", "did you mean 'grid.cell_size_m'?"},
    {"negative_density", "negative_density/materials/loose_sand.toml", 4, "material.density_kg_m3", "must be > 0 (got -1600); allowed (0, 30000]; unit kg/m3."},
    {"friction_95.toml", "friction_95.toml", 6, "base.friction_angle_deg", "must be <= 89 (got 95); allowed [0, 89]; unit deg."},
    {"missing_material", "missing_material/site.toml", 7, "step.material", "material 'granular_phi3' not found; looked for"},
    {"comma_decimal", "comma_decimal/site.toml", 6, "", "A comma decimal?"},
    {"zero_cell_size.toml", "zero_cell_size.toml", 5, "grid.cell_size_m", "must be > 0 (got 0)"},
    {"unit_in_string", "unit_in_string/site.toml", 6, "step.height_m", "expected a number (in m), got the string \"0.6 m\"; write the number alone, without quotes or unit: height_m = 0.6"},
    {"width_and_aspect", "width_and_aspect/site.toml", 8, "step.width_m", "give aspect_ratio or width_m, not both (step.aspect_ratio is on line 7)"},
    {"unknown_table", "unknown_table/site.toml", 5, "grd", "unknown table [grd]; did you mean [grid]?"},
    {"unknown_base_model", "unknown_base_model/site.toml", 6, "base.model", "must be one of \"coulomb\", \"weak_layer\" (got \"colomb\"); did you mean \"coulomb\"?"},
    {"fractional_points", "fractional_points/site.toml", 6, "grid.points_per_cell", "must be an integer (got 2.5)"},
    {"duplicated_key", "duplicated_key/site.toml", 8, "", "defined twice"},
    {"empty", "empty/site.toml", 0, "site.kind", "missing (required): write kind = \"step_collapse\" under [site]"},
    {"cell_larger_than_column", "cell_larger_than_column/site.toml", 10, "grid.cell_size_m", "must be <= the column width L_ini = height_m / aspect_ratio = 0.1875 m (got 0.25)"},
    {"density_and_unit_weight", "density_and_unit_weight/materials/double_weight.toml", 8, "material.unit_weight_kN_m3", "give density_kg_m3 or unit_weight_kN_m3, not both (material.density_kg_m3 is on line 4)"},
    {"residual_friction_above_initial", "residual_friction_above_initial/materials/hardening.toml", 11, "material.softening.residual_friction_angle_deg", "must be <= material.friction_angle_deg = 30 (line 8) (got 40)"},
    {"dilatancy_above_friction", "dilatancy_above_friction/materials/over_dilatant.toml", 8, "material.dilatancy_angle_deg", "must be <= material.friction_angle_deg = 30 (line 7) (got 35)"},
    {"friction_missing", "friction_missing/materials/frictionless.toml", 2, "material.friction_angle_deg", "missing (required for model \"mohr_coulomb\")"},
    {"material_without_source", "material_without_source/materials/anonymous.toml", 2, "material.source", "missing (required)"},
    {"softening_without_strain", "softening_without_strain/materials/softening_incomplete.toml", 10, "material.softening.plastic_strain", "missing (required when [material.softening] is present)"},
    {"zero_end_time.toml", "zero_end_time.toml", 6, "solver.end_time_s", "must be > 0 (got 0)"},
    {"quoted_boolean", "quoted_boolean/site.toml", 6, "solver.fbar", "expected true or false, got the string \"true\"; remove the quotes: fbar = true"},
    {"sample_beyond_frame", "sample_beyond_frame/site.toml", 6, "output.sample_interval_s", "must be <= output.frame_interval_s = 0.05 (its default) (got 0.1)"},
    {"percent_string", "percent_string/site.toml", 6, "solver.cfl", "write a percent as a fraction (30% -> cfl = 0.3)"},
    {"material_table_in_site", "material_table_in_site/site.toml", 5, "material", "unknown table [material]"},
    {"unquoted_string", "unquoted_string/site.toml", 6, "", "Text values need double quotes"},
    {"no_site_toml", "no_site_toml", 0, "", "this folder holds no site.toml"},
};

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

}  // namespace
}  // namespace runout::config
