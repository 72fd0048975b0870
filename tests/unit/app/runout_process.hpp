#pragma once
// Running the built `runout` executable (RUNOUT_EXE) as a user would, and looking at what it left
// behind: its exit status, its stdout and stderr, and the files of a folder.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace runout::app::testing {

struct ProcessResult {
  int exit_status = -1;   // the process's exit code; 128 + signal when it was killed by one
  std::string out;        // everything it wrote to stdout
  std::string err;        // everything it wrote to stderr
};

// Runs RUNOUT_EXE with `arguments` (not including argv[0]) in `working_folder`, stdin from
// /dev/null, stdout and stderr captured through temporary files outside `working_folder` (so that
// they never show in a snapshot of it). A process still running after `timeout_s` is killed
// (status 128 + SIGKILL), so a hang fails the test instead of stalling the suite.
ProcessResult run_runout(const std::vector<std::string>& arguments, const std::filesystem::path& working_folder,
                         double timeout_s = 120.0);
// The same for any program (e.g. mpirun starting runout).
ProcessResult run_program(const std::filesystem::path& program, const std::vector<std::string>& arguments,
                          const std::filesystem::path& working_folder, double timeout_s = 120.0);

// Starts RUNOUT_EXE with `arguments` in `working_folder`, stdin, stdout and stderr on /dev/null, and
// returns at once with its pid (for a test that acts while it runs); wait_for() waits for it and
// gives its exit status, or 128 + the signal that killed it.
int start_runout(const std::vector<std::string>& arguments, const std::filesystem::path& working_folder);
int wait_for(int pid);

// A fresh folder for one test, removed with everything in it when the test ends.
class ScratchFolder {
 public:
  explicit ScratchFolder(const std::string& label);
  ~ScratchFolder();
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// Every entry under `folder`, by path relative to it: a file maps to its bytes, a folder to "<dir>".
// Two snapshots compare equal when nothing was added, removed or changed.
std::map<std::string, std::string> snapshot(const std::filesystem::path& folder);

std::string read_whole_file(const std::filesystem::path& file);
void write_whole_file(const std::filesystem::path& file, const std::string& text);

// The test data folder (tests/data) and a site in it.
std::filesystem::path test_data(const std::string& relative);

}  // namespace runout::app::testing
