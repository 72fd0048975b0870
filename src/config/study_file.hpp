#pragma once
// A study file: many runs of one site, each a list of "--set" overrides (docs/sites.md, "Study
// files"). `runout study` runs the cases; the validation study and later sweeps are such files.
//
//   [study]
//   name = "validation"
//   site = "."                            # the site the cases change, relative to this file
//
//   [[group]]
//   name = "table1_coulomb"
//   set = ["base.model=coulomb"]          # applied to every case of the group
//   labels = ["row2", "row5"]             # optional, one a case
//   [group.zip]                           # one case a position, the lists of equal length
//   "step.aspect_ratio" = [0.6, 1.0]
//   "step.height_m" = [0.32, 0.32]
//   [group.cross]                         # and each of those for every combination of these
//   "grid.cell_size_m" = [0.0125, 0.00625]
#include <filesystem>
#include <string>
#include <vector>

namespace runout::config {

struct StudyCase {
  std::string id;      // "<group>_<label>", unique in the study: the case's output folder
  std::string group;
  std::string label;   // from labels, else the 1-based position in the group, zero-padded
  std::vector<std::string> overrides;  // KEY=VALUE: the study's, the group's, then the varied ones
};

struct StudyConfig {
  std::filesystem::path file;
  std::string name;
  std::string description;
  std::filesystem::path site;  // resolved against the study file's folder
  std::vector<StudyCase> cases;
};

// Reads and expands a study file; throws ConfigError naming the file, line and key. The cases'
// overrides are not checked against the site here: load_site does that for each case.
StudyConfig load_study(const std::filesystem::path& file);

}  // namespace runout::config
