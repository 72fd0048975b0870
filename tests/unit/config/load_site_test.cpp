// load_site on good sites: defaults, unit conversions, material resolution, overrides and the
// configuration hash. Expected values come from the task's key table (defaults) and from the
// material files' numbers converted by hand; none is produced by the code under test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <unistd.h>

#include "config/site_config.hpp"
#include "config/site_schema.hpp"

namespace runout::config {
namespace {

namespace fs = std::filesystem;

const fs::path test_data = fs::path(RUNOUT_TEST_DATA_DIR);
const fs::path minimal_site = test_data / "good" / "step_minimal";
const fs::path repo_sites = fs::path(RUNOUT_SOURCE_DIR) / "sites";
constexpr double degree = std::numbers::pi / 180.0;
// Conversions multiply by exact decimal factors, so values agree to a few ulps: 1e-12 relative.
constexpr double tight = 1e-12;

// A scratch folder for sites written by a test, removed afterwards.
class ScratchFolder {
 public:
  explicit ScratchFolder(const std::string& name)
      : path_(fs::temp_directory_path() / ("runout_config_test_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchFolder() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }
  fs::path write(const std::string& relative, const std::string& text) const {
    const fs::path file = path_ / relative;
    fs::create_directories(file.parent_path());
    std::ofstream(file) << text;
    return file;
  }

 private:
  fs::path path_;
};

ConfigError load_error(const fs::path& site, const std::vector<std::string>& overrides = {}) {
  try {
    load_site(site, overrides);
  } catch (const ConfigError& error) {
    return error;
  }
  ADD_FAILURE() << "no ConfigError for " << site;
  return ConfigError("", 0, "", "");
}

TEST(LoadSite, MinimalSiteTakesTheDocumentedDefaults) {
  const SiteConfig site = load_site(minimal_site);
  EXPECT_EQ(site.name, "step_minimal");  // the folder name
  EXPECT_EQ(site.kind, "step_collapse");
  EXPECT_EQ(site.description, "");
  EXPECT_EQ(site.step.height, 0.6);
  EXPECT_EQ(site.step.aspect_ratio, 3.2);
  EXPECT_NEAR(site.step.width(), 0.1875, tight);  // 0.6 / 3.2
  EXPECT_EQ(site.step.domain_length, 0.0);
  EXPECT_EQ(site.step.material, "granular_phi30");
  EXPECT_EQ(site.base.model, BaseModel::coulomb);
  EXPECT_NEAR(site.base.friction_angle, 30.0 * degree, tight);
  EXPECT_NEAR(site.base.layer_cohesion, 1.0, tight);  // 0.001 kPa
  EXPECT_EQ(site.base.layer_cells, 1);
  EXPECT_EQ(site.base.layer_thickness, 0.0);
  EXPECT_EQ(site.walls.back_friction_angle, 0.0);
  EXPECT_EQ(site.walls.gate_removal_time, 0.0);
  EXPECT_EQ(site.grid.cell_size, 0.0125);
  EXPECT_EQ(site.grid.shape, ShapeFunction::bspline2);
  EXPECT_EQ(site.grid.points_per_cell, 2);
  EXPECT_EQ(site.grid.seeding, Seeding::gmsh);
  EXPECT_EQ(site.solver.scheme, TransferScheme::usl);
  EXPECT_EQ(site.solver.transfer, VelocityTransfer::apic);
  EXPECT_EQ(site.solver.cfl, 0.3);
  EXPECT_EQ(site.solver.end_time, 2.0);
  EXPECT_TRUE(site.solver.fbar);
  EXPECT_EQ(site.solver.gravity, 9.81);
  EXPECT_EQ(site.solver.threads, 0);
  EXPECT_EQ(site.initial.method, InitialStress::k0);
  EXPECT_EQ(site.initial.relaxation_tolerance, 1e-3);
  EXPECT_EQ(site.initial.relaxation_max_steps, 20000);
  EXPECT_EQ(site.initial.damping, 0.7);
  EXPECT_EQ(site.output.frame_interval, 0.05);
  EXPECT_EQ(site.output.sample_interval, 0.0025);
  EXPECT_TRUE(site.output.vtk);
  EXPECT_TRUE(site.output.summary_png);
  EXPECT_EQ(site.metrics.front_threshold, 0.01);
  EXPECT_EQ(site.metrics.arrest_advance, 0.001);
  EXPECT_EQ(site.metrics.arrest_window, 0.05);
  EXPECT_EQ(site.metrics.stop_speed, 0.01);
  EXPECT_EQ(site.metrics.stop_window, 0.25);
  EXPECT_EQ(site.metrics.flowing_speed, 0.01);
  ASSERT_EQ(site.materials.size(), 1u);
  // materials/granular_phi30.toml, found in runout's materials/ folder.
  const MaterialConfig& sand = site.materials[0];
  EXPECT_EQ(sand.name, "granular_phi30");
  EXPECT_EQ(fs::canonical(sand.file), fs::canonical(fs::path(RUNOUT_MATERIALS_DIR) / "granular_phi30.toml"));
  EXPECT_EQ(sand.model, ConstitutiveKind::mohr_coulomb);
  EXPECT_EQ(sand.density, 1600.0);
  EXPECT_NEAR(sand.youngs_modulus, 10e6, 10e6 * tight);
  EXPECT_EQ(sand.poisson_ratio, 0.3);
  EXPECT_NEAR(sand.cohesion, 1.0, tight);  // 0.001 kPa = 1 Pa (C2009)
  EXPECT_NEAR(sand.friction_angle, 30.0 * degree, tight);
  EXPECT_EQ(sand.dilatancy_angle, 0.0);
  EXPECT_EQ(sand.tension_cutoff, 0.0);
  EXPECT_FALSE(sand.softening);
  // Without softening the residual values are the initial ones.
  EXPECT_EQ(sand.residual_friction_angle, sand.friction_angle);
  EXPECT_EQ(sand.residual_cohesion, sand.cohesion);
}

TEST(LoadSite, SiteTomlPassedDirectlyIsNamedAfterItsFolder) {
  EXPECT_EQ(load_site(minimal_site / "site.toml").name, "step_minimal");
  EXPECT_EQ(load_site(repo_sites / "step_collapse").name, "step_collapse");
}

TEST(LoadSite, UnitWeightConvertsToDensityWithStandardGravity) {
  // Arvel slide mass, C2009 Table 2: gamma = 19.6 kN/m3, so rho = 19600 / 9.81 = 1997.96 kg/m3.
  const SiteConfig site = load_site(minimal_site, {"step.material=arvel_slide_mass"});
  const MaterialConfig& slide = site.materials[0];
  EXPECT_NEAR(slide.density, 19600.0 / 9.81, 1e-9);
  EXPECT_NEAR(slide.density, 1998.0, 0.05);
  EXPECT_NEAR(slide.youngs_modulus, 100e6, 100e6 * tight);  // 100 MPa
  EXPECT_EQ(slide.poisson_ratio, 0.23);
  EXPECT_NEAR(slide.cohesion, 50e3, 50e3 * tight);        // 50 kPa
  EXPECT_NEAR(slide.tension_cutoff, 1.0, tight);          // 0.001 kPa, below the apex 64 kPa
  EXPECT_NEAR(slide.friction_angle, 38.0 * degree, tight);
  ASSERT_TRUE(slide.softening);
  EXPECT_NEAR(slide.residual_friction_angle, 33.0 * degree, tight);
  EXPECT_NEAR(slide.residual_cohesion, 50e3, 50e3 * tight);
  EXPECT_EQ(slide.residual_dilatancy_angle, 0.0);
  EXPECT_EQ(slide.softening_plastic_strain, 0.1);
  // Alluvium: 15.1 kN/m3 -> 1539.2 kg/m3; E 6 MPa.
  const MaterialConfig alluvium = load_site(minimal_site, {"step.material=arvel_alluvium"}).materials[0];
  EXPECT_NEAR(alluvium.density, 15100.0 / 9.81, 1e-9);
  EXPECT_NEAR(alluvium.youngs_modulus, 6e6, 6e6 * tight);
  EXPECT_FALSE(alluvium.softening);
}

TEST(LoadSite, TensionCutoffBeyondTheApexIsCapped) {
  // Arvel slide mass: apex of the Mohr-Coulomb cone at c / tan(phi) = 50 kPa / tan(38 deg) = 63.997 kPa.
  const MaterialConfig slide =
      load_site(minimal_site, {"step.material=arvel_slide_mass", "material.tension_cutoff_kPa=1000"}).materials[0];
  EXPECT_NEAR(slide.tension_cutoff, 50e3 / std::tan(38.0 * degree), 1e-6);
  EXPECT_NEAR(slide.tension_cutoff, 63997.1, 0.1);
  // Below the apex it is kept as given.
  const MaterialConfig kept =
      load_site(minimal_site, {"step.material=arvel_slide_mass", "material.tension_cutoff_kPa=10"}).materials[0];
  EXPECT_NEAR(kept.tension_cutoff, 10e3, 10e3 * tight);
}

TEST(LoadSite, WidthSetsTheAspectRatioAndSiteMaterialsShadowTheRepository) {
  const SiteConfig site = load_site(test_data / "good" / "step_local_material");
  EXPECT_EQ(site.name, "local material");
  EXPECT_NEAR(site.step.aspect_ratio, 3.0, tight);  // 0.6 / 0.2
  EXPECT_NEAR(site.step.width(), 0.2, tight);
  // The site's own materials/granular_phi30.toml has phi = 33 deg; runout's has 30 deg.
  EXPECT_NEAR(site.materials[0].friction_angle, 33.0 * degree, tight);
  EXPECT_EQ(site.materials[0].file, test_data / "good" / "step_local_material" / "materials" / "granular_phi30.toml");
}

TEST(LoadSite, MaterialsPathEnvironmentVariableIsSearchedBeforeTheRepository) {
  const ScratchFolder scratch("materials_path");
  scratch.write("site/site.toml", "[site]\nkind = \"step_collapse\"\n[step]\nmaterial = \"env_sand\"\n");
  scratch.write("extra/env_sand.toml",
                "[material]\nsource = \"test\"\ndensity_kg_m3 = 1500\nyoungs_modulus_MPa = 5\n"
                "poisson_ratio = 0.2\nfriction_angle_deg = 28\n");
  // Not found without the variable: the message names every folder searched.
  ::unsetenv("RUNOUT_MATERIALS_PATH");
  const ConfigError error = load_error(scratch.path() / "site");
  EXPECT_NE(std::string(error.what()).find((scratch.path() / "site" / "materials" / "env_sand.toml").string()),
            std::string::npos);
  const std::string search_path = "/nonexistent/runout:" + (scratch.path() / "extra").string();
  ::setenv("RUNOUT_MATERIALS_PATH", search_path.c_str(), 1);
  const SiteConfig site = load_site(scratch.path() / "site");
  ::unsetenv("RUNOUT_MATERIALS_PATH");
  EXPECT_EQ(site.materials[0].density, 1500.0);
  EXPECT_NEAR(site.materials[0].friction_angle, 28.0 * degree, tight);
}

TEST(LoadSite, LinearElasticMaterialNeedsNoFriction) {
  const MaterialConfig block = load_site(minimal_site, {"step.material=elastic_block"}).materials[0];
  EXPECT_EQ(block.model, ConstitutiveKind::linear_elastic);
  EXPECT_EQ(block.density, 2000.0);
  EXPECT_NEAR(block.youngs_modulus, 10e6, 10e6 * tight);
  EXPECT_EQ(block.poisson_ratio, 0.25);
}

TEST(LoadSite, EveryRepositoryMaterialAndTheDefaultSiteLoad) {
  for (const auto& item : fs::directory_iterator(RUNOUT_MATERIALS_DIR)) {
    SCOPED_TRACE(item.path());
    const std::string name = item.path().stem().string();
    const MaterialConfig material = load_site(minimal_site, {"step.material=" + name}).materials[0];
    EXPECT_EQ(material.name, name);
    EXPECT_FALSE(material.source.empty());
  }
  EXPECT_NO_THROW(load_site(repo_sites / "step_collapse"));
}

// ---- overrides ----

TEST(Overrides, NumbersIntegersBooleansAndStringsWithOrWithoutQuotes) {
  const SiteConfig site = load_site(minimal_site, {"grid.cell_size_m=0.00625", "grid.points_per_cell=3",
                                                   "solver.fbar=false", "grid.shape_function=linear",
                                                   "solver.scheme=\"musl\"", "grid.seeding='lattice'",
                                                   "base.layer_cohesion_kPa=0.5", " site.name = 2023 "});
  EXPECT_EQ(site.grid.cell_size, 0.00625);
  EXPECT_EQ(site.grid.points_per_cell, 3);
  EXPECT_FALSE(site.solver.fbar);
  EXPECT_EQ(site.grid.shape, ShapeFunction::linear);
  EXPECT_EQ(site.solver.scheme, TransferScheme::musl);
  EXPECT_EQ(site.grid.seeding, Seeding::lattice);
  EXPECT_NEAR(site.base.layer_cohesion, 500.0, tight);  // 0.5 kPa
  EXPECT_EQ(site.name, "2023");  // a string key takes the text as written
}

TEST(Overrides, MaterialKeysTakeThePrefixMaterial) {
  const SiteConfig site = load_site(minimal_site, {"material.friction_angle_deg=25", "material.cohesion_kPa=2"});
  EXPECT_NEAR(site.materials[0].friction_angle, 25.0 * degree, tight);
  EXPECT_NEAR(site.materials[0].cohesion, 2000.0, tight);
  // An override of a softening key turns softening on; its plastic strain is then required.
  const ConfigError error = load_error(minimal_site, {"material.softening.residual_friction_angle_deg=20"});
  EXPECT_EQ(error.key(), "material.softening.plastic_strain");
  const SiteConfig softening = load_site(minimal_site, {"material.softening.residual_friction_angle_deg=20",
                                                        "material.softening.plastic_strain=0.2"});
  EXPECT_TRUE(softening.materials[0].softening);
  EXPECT_NEAR(softening.materials[0].residual_friction_angle, 20.0 * degree, tight);
  EXPECT_NEAR(softening.materials[0].residual_cohesion, 1.0, tight);  // defaults to the initial c
}

TEST(Overrides, OneSpellingReplacesTheFilesOther) {
  // sites/step_collapse gives aspect_ratio = 3.2; --set step.width_m replaces it: a = 0.6 / 0.3.
  const SiteConfig site = load_site(repo_sites / "step_collapse", {"step.width_m=0.3"});
  EXPECT_NEAR(site.step.aspect_ratio, 2.0, tight);
  // granular_phi30 gives density_kg_m3; --set material.unit_weight_kN_m3=19.62 replaces it: 2000 kg/m3.
  const SiteConfig heavy = load_site(minimal_site, {"material.unit_weight_kN_m3=19.62"});
  EXPECT_NEAR(heavy.materials[0].density, 2000.0, 1e-9);
}

TEST(Overrides, UnknownKeyIsAnErrorNamingTheKeyAndCloseMatches) {
  const ConfigError error = load_error(minimal_site, {"grid.cel_size_m=0.01"});
  EXPECT_EQ(error.file(), fs::path("<--set>"));
  EXPECT_EQ(error.line(), 0);
  EXPECT_EQ(error.key(), "grid.cel_size_m");
  EXPECT_EQ(std::string(error.what()).rfind("<--set>: key 'grid.cel_size_m': unknown key; did you mean 'grid.cell_size_m'?", 0), 0u)
      << error.what();
  // The material prefix forgotten: the leaf still finds the key.
  const ConfigError bare = load_error(minimal_site, {"friction_angle_deg=25"});
  EXPECT_NE(std::string(bare.what()).find("'material.friction_angle_deg'"), std::string::npos) << bare.what();
}

TEST(Overrides, BadValuesAreReportedAgainstTheCommandLine) {
  const ConfigError negative = load_error(minimal_site, {"grid.cell_size_m=-0.01"});
  EXPECT_EQ(std::string(negative.what()).rfind("<--set>: key 'grid.cell_size_m': must be > 0 (got -0.01); allowed (0, 100]; unit m.", 0), 0u)
      << negative.what();
  const ConfigError with_unit = load_error(minimal_site, {"step.height_m=0.6 m"});
  EXPECT_NE(std::string(with_unit.what()).find("got the string \"0.6 m\""), std::string::npos) << with_unit.what();
  const ConfigError no_equals = load_error(minimal_site, {"grid.cell_size_m"});
  EXPECT_NE(std::string(no_equals.what()).find("expected key=value"), std::string::npos);
  const ConfigError bad_choice = load_error(minimal_site, {"grid.shape_function=Linear"});
  EXPECT_NE(std::string(bad_choice.what()).find("did you mean \"linear\"?"), std::string::npos) << bad_choice.what();
}

// The user's own --set list: what load_site would silently settle by taking the later value.
ConfigError repeated_error(const std::vector<std::string>& overrides) {
  try {
    reject_repeated_overrides(overrides);
  } catch (const ConfigError& error) {
    return error;
  }
  ADD_FAILURE() << "accepted a repeated key";
  return ConfigError("", 0, "", "");
}

TEST(Overrides, AKeyTypedTwiceOrInBothSpellingsIsAnErrorNamingBoth) {
  const ConfigError twice = repeated_error({"step.height_m=0.6", "grid.cell_size_m=0.01", "step.height_m = 0.7"});
  EXPECT_EQ(twice.file(), fs::path("<--set>"));
  EXPECT_EQ(twice.key(), "step.height_m");
  EXPECT_STREQ(twice.what(),
               "<--set>: key 'step.height_m': given twice (--set step.height_m=0.6, then --set step.height_m = 0.7): "
               "give each key once");
  const ConfigError spellings = repeated_error({"step.width_m=0.3", "step.aspect_ratio=3"});
  EXPECT_EQ(spellings.key(), "step.aspect_ratio");
  EXPECT_NE(std::string(spellings.what()).find("its other spelling step.width_m"), std::string::npos) << spellings.what();
  const ConfigError material = repeated_error({"material.unit_weight_kN_m3=19", "material.density_kg_m3=1900"});
  EXPECT_NE(std::string(material.what()).find("its other spelling material.unit_weight_kN_m3"), std::string::npos)
      << material.what();
  // Distinct keys pass; an unknown key is left to load_site, which names it with the closest keys.
  EXPECT_NO_THROW(reject_repeated_overrides({"step.height_m=0.6", "step.width_m=0.3", "material.density_kg_m3=1900"}));
  EXPECT_NO_THROW(reject_repeated_overrides({"grid.cel_size_m=0.01", "grid.cel_size_m=0.02"}));
  // load_site itself still lets the later value win: a study lays the command line's over a case's.
  EXPECT_NEAR(load_site(minimal_site, {"step.height_m=0.6", "step.height_m=0.4"}).step.height, 0.4, tight);
}

// ---- configuration hash ----

const char* const spelled_out_site = R"(# A site written out in full.
[site]
kind = "step_collapse"
name = "hash test"

[step]
height_m = 0.6
aspect_ratio = 3.2

[grid]
cell_size_m = 0.0125
)";

// The same values: other comments, whitespace, key and table order, integer for a real, and the
// other spelling of the column width (0.6 / 0.1875 is 3.2 to 15 digits, not to the last bit).
const char* const same_site_rewritten = R"(
[grid]
   cell_size_m=0.0125   # h

[step]
width_m = 0.1875
height_m = 0.6
[site]
name = "hash test"
kind = "step_collapse"
)";

TEST(ConfigHash, IgnoresLayoutAndChangesWithAnyValue) {
  const ScratchFolder scratch("hash");
  const fs::path first = scratch.write("first.toml", spelled_out_site);
  const fs::path second = scratch.write("second.toml", same_site_rewritten);
  const SiteConfig site = load_site(first);
  ASSERT_EQ(site.config_hash.size(), 16u);
  EXPECT_EQ(site.config_hash.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_EQ(load_site(second).config_hash, site.config_hash);
  EXPECT_EQ(load_site(first).config_hash, site.config_hash);  // stable from run to run
  EXPECT_NE(load_site(first, {"grid.cell_size_m=0.0125000001"}).config_hash, site.config_hash);
  EXPECT_NE(load_site(first, {"solver.fbar=false"}).config_hash, site.config_hash);
  EXPECT_NE(load_site(first, {"material.poisson_ratio=0.31"}).config_hash, site.config_hash);
  EXPECT_NE(load_site(first, {"step.material=granular_phi25"}).config_hash, site.config_hash);
  // Writing a default explicitly changes nothing.
  EXPECT_EQ(load_site(first, {"solver.cfl=0.3"}).config_hash, site.config_hash);
}

TEST(ConfigHash, IsFnv1a64OfTheCanonicalDump) {
  // Published FNV-1a 64 test vectors (Fowler/Noll/Vo): "" and "a".
  EXPECT_EQ(schema::fnv1a_64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(schema::fnv1a_64("a"), 0xaf63dc4c8601ec8cull);
  const SiteConfig site = load_site(minimal_site);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(schema::fnv1a_64(canonical_dump(site))));
  EXPECT_EQ(site.config_hash, hex);
  // The dump is sorted "key = value" lines, reals in SI to 12 digits: 30 deg = pi / 6 = 0.523598775598 rad.
  const std::string dump = canonical_dump(site);
  EXPECT_NE(dump.find("base.friction_angle_deg = 0.523598775598\n"), std::string::npos) << dump;
  EXPECT_NE(dump.find("materials[0].name = \"granular_phi30\"\n"), std::string::npos);
  EXPECT_EQ(dump.find(fs::path(RUNOUT_MATERIALS_DIR).string()), std::string::npos);  // no paths
}

TEST(ConfigHash, KeyAddedLaterIsLeftOutAtItsEarlierBehaviour) {
  // base.layer_thickness_m came after the first studies were hashed; at 0 (layer_cells decide, as
  // before the key existed) the dump must be the one those versions wrote, without the line, so
  // that their finished cases keep their hash. Set to anything else, it is hashed like any key.
  const SiteConfig site = load_site(minimal_site);
  EXPECT_EQ(canonical_dump(site).find("base.layer_thickness_m"), std::string::npos);
  EXPECT_EQ(load_site(minimal_site, {"base.layer_thickness_m=0"}).config_hash, site.config_hash);
  const SiteConfig thick = load_site(minimal_site, {"base.model=weak_layer", "base.layer_thickness_m=0.01"});
  EXPECT_NE(canonical_dump(thick).find("base.layer_thickness_m = 0.01\n"), std::string::npos);
  EXPECT_NE(thick.config_hash, load_site(minimal_site, {"base.model=weak_layer"}).config_hash);
  // base.layer_kind likewise: "band" is the layer before the key.
  EXPECT_EQ(canonical_dump(site).find("base.layer_kind"), std::string::npos);
  EXPECT_EQ(load_site(minimal_site, {"base.layer_kind=band"}).config_hash, site.config_hash);
  const SiteConfig carried = load_site(minimal_site, {"base.model=weak_layer", "base.layer_kind=material"});
  EXPECT_NE(canonical_dump(carried).find("base.layer_kind = \"material\"\n"), std::string::npos);
  EXPECT_NE(carried.config_hash, load_site(minimal_site, {"base.model=weak_layer"}).config_hash);
  // material.softening.reference_cell_size_m likewise: 0 is the softening before the key (not scaled).
  const std::vector<std::string> softening = {"step.material=arvel_slide_mass"};
  const SiteConfig slide = load_site(minimal_site, softening);
  EXPECT_EQ(canonical_dump(slide).find("reference_cell_size_m"), std::string::npos);
  std::vector<std::string> scaled = softening;
  scaled.push_back("material.softening.reference_cell_size_m=0.5");
  const std::string line = "materials[0].material.softening.reference_cell_size_m = 0.5\n";
  EXPECT_NE(canonical_dump(load_site(minimal_site, scaled)).find(line), std::string::npos);
  EXPECT_NE(load_site(minimal_site, scaled).config_hash, slide.config_hash);
  // base.no_slip_limit acts under the weak layer alone: on the Coulomb base it is left out at any
  // value, so the default site keeps its hash; under the weak layer "none" (the base before the
  // key) is left out and the default, "layer_strength", is hashed, so those runs are run again.
  EXPECT_EQ(canonical_dump(site).find("base.no_slip_limit"), std::string::npos);
  EXPECT_EQ(load_site(minimal_site, {"base.no_slip_limit=none"}).config_hash, site.config_hash);
  const SiteConfig weak = load_site(minimal_site, {"base.model=weak_layer"});
  EXPECT_NE(canonical_dump(weak).find("base.no_slip_limit = \"layer_strength\"\n"), std::string::npos);
  const SiteConfig held = load_site(minimal_site, {"base.model=weak_layer", "base.no_slip_limit=none"});
  EXPECT_EQ(canonical_dump(held).find("base.no_slip_limit"), std::string::npos);
  EXPECT_NE(held.config_hash, weak.config_hash);
  // base.friction_limit acts on the Coulomb base alone, and "none" is the base before the key: the
  // default site keeps its hash, the limit is hashed, and under the weak layer it is left out.
  EXPECT_EQ(canonical_dump(site).find("base.friction_limit"), std::string::npos);
  const SiteConfig limited = load_site(minimal_site, {"base.friction_limit=material_strength"});
  EXPECT_NE(canonical_dump(limited).find("base.friction_limit = \"material_strength\"\n"), std::string::npos);
  EXPECT_NE(limited.config_hash, site.config_hash);
  EXPECT_EQ(load_site(minimal_site, {"base.model=weak_layer", "base.friction_limit=material_strength"}).config_hash,
            weak.config_hash);
  // [material.inertial] likewise: without the table (a rate-independent friction, the material
  // before the keys) none of its keys is hashed; with it, the diameter is, and the rise and I0
  // where they differ from their defaults (the values they had when the keys came).
  EXPECT_EQ(canonical_dump(site).find("material.inertial"), std::string::npos);
  const SiteConfig beads = load_site(minimal_site, {"material.inertial.grain_diameter_mm=1"});
  const std::string dump = canonical_dump(beads);
  EXPECT_NE(dump.find("materials[0].material.inertial.grain_diameter_mm = 0.001\n"), std::string::npos) << dump;
  EXPECT_NE(canonical_dump(load_site(minimal_site, {"material.inertial.grain_diameter_mm=1",
                                                    "material.inertial.reference_inertial_number=0.3"}))
                .find("materials[0].material.inertial.reference_inertial_number = 0.3\n"),
            std::string::npos);
  EXPECT_NE(beads.config_hash, site.config_hash);
  EXPECT_NE(load_site(minimal_site, {"material.inertial.grain_diameter_mm=1", "material.inertial.friction_rise=0.3"})
                .config_hash,
            beads.config_hash);
  // [material.nonlocal] the same way.
  EXPECT_EQ(canonical_dump(site).find("material.nonlocal"), std::string::npos);
  const SiteConfig fluid = load_site(minimal_site, {"material.nonlocal.grain_diameter_mm=10"});
  EXPECT_NE(canonical_dump(fluid).find("materials[0].material.nonlocal.grain_diameter_mm = 0.01\n"), std::string::npos)
      << canonical_dump(fluid);
  EXPECT_EQ(canonical_dump(fluid).find("material.nonlocal.amplitude"), std::string::npos);
  EXPECT_NE(fluid.config_hash, site.config_hash);
  EXPECT_NE(fluid.config_hash, beads.config_hash);
  EXPECT_NE(load_site(minimal_site, {"material.nonlocal.grain_diameter_mm=10", "material.nonlocal.amplitude=0.9"})
                .config_hash,
            fluid.config_hash);
}

// ---- ConfigError ----

TEST(ConfigErrorText, ReadsFileLineKeyMessage) {
  EXPECT_STREQ(ConfigError("sites/x/site.toml", 12, "grid.cell_size_m", "must be > 0 (got -0.01)").what(),
               "sites/x/site.toml:12: key 'grid.cell_size_m': must be > 0 (got -0.01)");
  EXPECT_STREQ(ConfigError("<--set>", 0, "grid.cel_size_m", "unknown key").what(),
               "<--set>: key 'grid.cel_size_m': unknown key");
  EXPECT_STREQ(ConfigError("x.toml", 3, "", "TOML syntax error").what(), "x.toml:3: TOML syntax error");
  const ConfigError error("a.toml", 2, "k", "m");
  EXPECT_EQ(error.message(), "m");
}

}  // namespace
}  // namespace runout::config
