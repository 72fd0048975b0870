#pragma once
// The subcommands of `runout`; each returns the process exit status (main.cpp lists them).
#include <string>
#include <vector>

namespace runout::app {

constexpr int exit_ok = 0;
constexpr int exit_bad_input = 2;
constexpr int exit_simulation_failed = 3;
constexpr int exit_interrupted = 130;

struct RunOptions {
  std::string site;
  std::string output;
  std::string resume;  // OUT of an interrupted run, to continue from OUT/checkpoint.h5
  std::vector<std::string> overrides;
  bool overwrite = false;
  bool quiet = false;
  bool print_summary = true;  // the summary on stdout and the hint after an interrupt
  std::string command_line;
};

struct CheckOptions {
  std::string site;
  std::vector<std::string> overrides;
};

struct StudyOptions {
  std::string study;                    // the study file
  std::string output;                   // OUT (default out/<study name>)
  std::vector<std::string> groups;      // only these groups (default: all)
  std::vector<std::string> cases;       // only these cases, by id (default: every case of those groups)
  std::vector<std::string> overrides;   // applied to every case, after the case's own
  bool list = false;                    // print the plan (cases, ranks, costs, state), run nothing
  std::string command_line;
};

int run_site(const RunOptions& options);
int run_study(const StudyOptions& options);
int check_site(const CheckOptions& options);

std::string version_text();
// Whether outputs or a checkpoint with this provenance came from another runout than this one
// (another version or git revision).
bool written_by_another_runout(const std::string& version, const std::string& revision);
std::string join_arguments(int argc, char** argv);

}  // namespace runout::app
