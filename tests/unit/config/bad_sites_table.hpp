#pragma once
// The malformed sites of tests/data/bad/ and what each must be refused with: the file and line the
// message names, the key, and a fragment of the message. Read off the files by hand (each opens
// with a comment saying what is wrong). Checked against config::ConfigError directly
// (tests/unit/config/bad_sites_test.cpp) and through the command line (tests/unit/app/bad_input_test.cpp).
#include <string>
#include <vector>

namespace runout::testing {

struct BadSite {
  std::string site;      // folder or .toml under tests/data/bad
  std::string file;      // the file the error must name, relative to tests/data/bad
  int line;              // 0 = the file as a whole
  std::string key;       // "" = no single key (syntax errors, SITE itself)
  std::string fragment;  // part of what()
};

inline const std::vector<BadSite> bad_site_table = {
    {"unknown_key_typo", "unknown_key_typo/site.toml", 6, "grid.cel_size_m", "unknown key; did you mean 'grid.cell_size_m'?"},
    {"key_in_wrong_table", "key_in_wrong_table/site.toml", 7, "step.cell_size_m", "did you mean 'grid.cell_size_m'?"},
    {"negative_density", "negative_density/materials/loose_sand.toml", 4, "material.density_kg_m3", "must be > 0 (got -1600); allowed (0, 30000]; unit kg/m3."},
    {"friction_95.toml", "friction_95.toml", 6, "base.friction_angle_deg", "must be <= 89 (got 95); allowed [0, 89]; unit deg."},
    {"missing_material", "missing_material/site.toml", 7, "step.material", "material 'granular_phi3' not found; looked for"},
    {"comma_decimal", "comma_decimal/site.toml", 6, "", "A comma decimal?"},
    {"zero_cell_size.toml", "zero_cell_size.toml", 5, "grid.cell_size_m", "must be > 0 (got 0)"},
    {"unit_after_number", "unit_after_number/site.toml", 6, "", "A unit after the number? Units are in the key names: height_m = 0.6"},
    {"unit_after_number_other", "unit_after_number_other/site.toml", 7, "", "A unit after the number? Units are in the key names: write the number in m, converted from mm, alone: cell_size_m = ..."},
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
    {"inertial_without_grain_diameter", "inertial_without_grain_diameter/materials/beads_no_diameter.toml", 10, "material.inertial.grain_diameter_mm", "missing (required when [material.inertial] is present)"},
    {"nonlocal_beside_inertial", "nonlocal_beside_inertial/materials/beads_twice.toml", 13, "material.nonlocal", "give [material.nonlocal] or [material.inertial], not both"},
    {"softening_without_strain", "softening_without_strain/materials/softening_incomplete.toml", 10, "material.softening.plastic_strain", "missing (required when [material.softening] is present)"},
    {"zero_end_time.toml", "zero_end_time.toml", 6, "solver.end_time_s", "must be > 0 (got 0)"},
    {"quoted_boolean", "quoted_boolean/site.toml", 6, "solver.fbar", "expected true or false, got the string \"true\"; remove the quotes: fbar = true"},
    {"sample_beyond_frame", "sample_beyond_frame/site.toml", 6, "output.sample_interval_s", "must be <= output.frame_interval_s = 0.05 (its default) (got 0.1)"},
    {"percent_string", "percent_string/site.toml", 6, "solver.cfl", "write a percent as a fraction (30% -> cfl = 0.3)"},
    {"material_table_in_site", "material_table_in_site/site.toml", 5, "material", "unknown table [material]"},
    {"unquoted_string", "unquoted_string/site.toml", 6, "", "Text values need double quotes"},
    {"no_site_toml", "no_site_toml", 0, "", "this folder holds no site.toml"},
    // Found while fuzzing (tests/fuzz/fuzz_sites.py; each file says how): before, each was a crash,
    // a hang, exit status 1, or (denormal_cell_size) a nonsense grid accepted.
    {"deeply_nested_array", "deeply_nested_array/site.toml", 7, "", "arrays, inline tables or dotted keys nested more than 32 levels deep"},
    {"dotted_key_parts", "dotted_key_parts/site.toml", 7, "", "arrays, inline tables or dotted keys nested more than 32 levels deep"},
    {"long_quoted_number", "long_quoted_number/site.toml", 8, "step.height_m", "expected a number (in m), got the string \"" + std::string(80, '1') + "... (100000 bytes)\"; unit m."},
    {"long_line_syntax_error", "long_line_syntax_error/site.toml", 8, "", "TOML syntax error: invalid line format; line 8 `height_m = 1 x x"},
    {"percent_without_digits", "percent_without_digits/site.toml", 7, "", "TOML syntax error: bad float: invalid format; line 7 `cfl = .%`"},
    {"denormal_cell_size", "denormal_cell_size/site.toml", 7, "grid.cell_size_m", "gives a grid of more than 1e308 cells"},
    {"grid_too_large", "grid_too_large/site.toml", 7, "grid.cell_size_m", "gives a grid of about 4.24e8 cells (about 8e6 along the base), more than the 4e6 runout takes (cell size 0.0125 m, the default)"},
    {"too_many_points", "too_many_points/site.toml", 11, "grid.cell_size_m", "gives about 1.44e6 material points in the column (about 200 cells across, 6 x 6 points a cell), more than the 1e6 runout takes"},
    {"weak_layer_without_strength", "weak_layer_without_strength/site.toml", 9, "base.layer_cohesion_kPa", "and base.friction_angle_deg are both 0: the weak layer would have no strength"},
    {"split_below_seeding_spacing", "split_below_seeding_spacing/site.toml", 8, "grid.split_spacing_cells", "must be 0 (points never split) or at least 1 / points_per_cell = 0.5, the spacing at seeding (got 0.25)"},
    {"weak_layer_too_thin", "weak_layer_too_thin/site.toml", 9, "base.layer_thickness_m", "must exceed the height of the lowest points above the base, half a row of points = 0.003125 m (got 0.001)"},
    {"weak_layer_between_rows", "weak_layer_between_rows/site.toml", 17, "base.layer_thickness_m", "half a row of points = 0.00598039215686 m (got 0.00597)"},
    {"cell_rounded_taller_than_column", "cell_rounded_taller_than_column/site.toml", 13, "grid.cell_size_m", "L_ini / round(L_ini / cell_size_m) = 0.28 m, must be <= the column height height_m = 0.2 m"},
    {"denormal_aspect_ratio", "denormal_aspect_ratio/site.toml", 8, "step.aspect_ratio", "gives L_ini = height_m / aspect_ratio of more than 1e308 m, beyond the allowed width (0, 1000] m"},
};

}  // namespace runout::testing
