// The coarse subset of the validation study that CI runs (tests/data/studies/validation_ci.toml):
// rows 12 (a = 3.2) and 23 (a = 10) of C2009 Table 1, Coulomb base, h = 25 mm, through
// `runout study` as a user runs the study. Checked against C2009's published values
// (tests/data/reference/step_collapse_phi30_rigid.csv) within a bound made of two parts:
// - the study's own tolerance on the runout, 25 % (issue 6: no row beyond 25 % of C2009), on the
//   converged runout, for which the finest size run stands in, and
// - the signed discretisation error of this coarse size, measured by the study's convergence groups
//   (docs/validation.md, "Convergence"): r = delta_L(25 mm) / delta_L(finest).
// If the converged runout lies within 25 % of C2009's, the coarse one lies within
// [0.75 r, 1.25 r] x C2009's. A run at 25 mm outside it means the physics or numerics changed (or
// r did: measure it again with the convergence groups), not the resolution. Mass is exact by
// construction (points carry it), so its change is asserted to round-off.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "unit/app/runout_process.hpp"

namespace runout::app {
namespace {

namespace fs = std::filesystem;
using testing::read_whole_file;
using testing::run_runout;
using testing::ScratchFolder;
using testing::test_data;

struct ReferenceRow {
  double aspect_ratio = 0.0;
  double delta_L = 0.0;  // m
};

// C2009 Table 1 as copied into the repository, by row number.
std::map<std::string, ReferenceRow> c2009_rows() {
  std::ifstream in(test_data("reference/step_collapse_phi30_rigid.csv"));
  std::map<std::string, ReferenceRow> rows;
  std::string line;
  std::getline(in, line);  // header: row,aspect_ratio,H_ini_m,L_ini_m,phi_internal_deg,phi_basal_or_layer_deg,
                           // erodible_layer_thickness_m,H_fin_m,L_fin_m,delta_L_m,...
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream parts(line);
    for (std::string field; std::getline(parts, field, ',');) fields.push_back(field);
    rows[fields[0]] = {std::stod(fields[1]), std::stod(fields[9])};
  }
  return rows;
}

struct Expectation {
  std::string row;
  double coarse_over_finest;  // r = delta_L(h = 25 mm) / delta_L(finest), docs/validation.md
};

TEST(ValidationSubset, CoarseRunoutLiesWithinC2009ScaledByTheMeasuredCoarseGridRatio) {
  ScratchFolder scratch("validation_ci");
  const auto result =
      run_runout({"study", test_data("studies/validation_ci.toml").string(), "-o", (scratch / "out").string()},
                 scratch.path(), 600.0);
  ASSERT_EQ(result.exit_status, 0) << result.out << result.err;
  const auto reference = c2009_rows();
  const double study_tolerance = 0.25;
  // The coarse size's ratio to the finest, measured by the study's convergence groups
  // (docs/validation.md, "Splitting stretched points": rerun 2026-12-21 with stretched points
  // splitting, the default since): a = 3.2, h = 26.8 mm (L_ini / 7): delta_L = 0.7001 m against
  // 0.9535 m at the finest size, 3.125 mm: r = 0.734; a = 10, h = 25 mm: 0.9508 m against 1.1846 m:
  // r = 0.803. Neither sequence is in the asymptotic range (the finest pairs 9.4 and 9.2 % apart),
  // so the finest run stands in for the limit; a finer run that spread further would lower r.
  // Row 12 lies 2.2 % below its upper bound (0.716 m): its finest runout is +22.2 % from C2009's,
  // within the 25 % by 3 points (docs/validation.md, "The coarse subset in CI").
  const Expectation row12{"12", 0.7001 / 0.9535};
  const Expectation row23{"23", 0.9508 / 1.1846};
  for (const Expectation& expected : {row12, row23}) {
    const auto metrics = nlohmann::json::parse(read_whole_file(scratch / "out" / "cases" / ("coarse_row" + expected.row) / "metrics.json"));
    const ReferenceRow& c2009 = reference.at(expected.row);
    EXPECT_DOUBLE_EQ(metrics.at("aspect_ratio").get<double>(), c2009.aspect_ratio);
    const double delta_L = metrics.at("delta_L_m").get<double>();
    RecordProperty("row" + expected.row + "_delta_L_m", std::to_string(delta_L));
    const double lower = (1.0 - study_tolerance) * expected.coarse_over_finest * c2009.delta_L;
    const double upper = (1.0 + study_tolerance) * expected.coarse_over_finest * c2009.delta_L;
    EXPECT_GE(delta_L, lower) << "row " << expected.row << ": C2009's " << c2009.delta_L << " m";
    EXPECT_LE(delta_L, upper) << "row " << expected.row << ": C2009's " << c2009.delta_L << " m";
    EXPECT_EQ(metrics.at("stop_reason").get<std::string>(), "all material stopped") << "row " << expected.row;
    EXPECT_LT(std::abs(metrics.at("mass_relative_change").get<double>()), 1e-12);
  }
}

}  // namespace
}  // namespace runout::app
