#include "unit/app/runout_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <system_error>
#include <thread>

namespace runout::app::testing {
namespace fs = std::filesystem;

namespace {

// Unique per process and call, so that tests run in parallel by ctest never share a file.
fs::path unique_temporary(const std::string& label) {
  static int counter = 0;
  return fs::temp_directory_path() /
         ("runout_app_" + label + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
}

// Forks and execs `program` with `arguments` in `working_folder`, stdin from /dev/null, stdout and
// stderr into the files named; returns the child's pid.
pid_t spawn(const fs::path& program, const std::vector<std::string>& arguments, const fs::path& working_folder,
            const fs::path& out_file, const fs::path& err_file) {
  std::vector<std::string> argv_text{program.string()};
  argv_text.insert(argv_text.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (auto& text : argv_text) argv.push_back(text.data());
  argv.push_back(nullptr);
  const pid_t child = ::fork();
  if (child < 0) throw std::system_error(errno, std::generic_category(), "fork");
  if (child == 0) {
    // Only async-signal-safe calls between fork and exec; any failure is reported as status 127.
    const int in = ::open("/dev/null", O_RDONLY);
    const int out = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || out < 0 || err < 0 || ::dup2(in, STDIN_FILENO) < 0 || ::dup2(out, STDOUT_FILENO) < 0 ||
        ::dup2(err, STDERR_FILENO) < 0 || ::chdir(working_folder.c_str()) != 0) {
      ::_exit(127);
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return child;
}

}  // namespace

int start_runout(const std::vector<std::string>& arguments, const fs::path& working_folder) {
  return spawn(RUNOUT_EXE, arguments, working_folder, "/dev/null", "/dev/null");
}

int wait_for(int pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

ProcessResult run_runout(const std::vector<std::string>& arguments, const fs::path& working_folder, double timeout_s) {
  return run_program(RUNOUT_EXE, arguments, working_folder, timeout_s);
}

ProcessResult run_program(const fs::path& program, const std::vector<std::string>& arguments,
                          const fs::path& working_folder, double timeout_s) {
  const fs::path out_file = unique_temporary("stdout");
  const fs::path err_file = unique_temporary("stderr");
  const pid_t child = spawn(program, arguments, working_folder, out_file, err_file);

  int wait_status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (true) {
    const pid_t done = ::waitpid(child, &wait_status, WNOHANG);
    if (done == child) break;
    if (done < 0 && errno != EINTR) throw std::system_error(errno, std::generic_category(), "waitpid");
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(child, SIGKILL);
      ::waitpid(child, &wait_status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }

  ProcessResult result;
  if (WIFEXITED(wait_status)) {
    result.exit_status = WEXITSTATUS(wait_status);
  } else if (WIFSIGNALED(wait_status)) {
    result.exit_status = 128 + WTERMSIG(wait_status);
  }
  result.out = read_whole_file(out_file);
  result.err = read_whole_file(err_file);
  std::error_code ignored;
  fs::remove(out_file, ignored);
  fs::remove(err_file, ignored);
  return result;
}

ScratchFolder::ScratchFolder(const std::string& label) : path_(unique_temporary(label)) {
  fs::remove_all(path_);
  fs::create_directories(path_);
}

ScratchFolder::~ScratchFolder() {
  std::error_code ignored;
  fs::remove_all(path_, ignored);
}

std::map<std::string, std::string> snapshot(const fs::path& folder) {
  std::map<std::string, std::string> entries;
  if (!fs::exists(folder)) return entries;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    const std::string name = fs::relative(entry.path(), folder).generic_string();
    entries[name] = entry.is_directory() ? std::string("<dir>") : read_whole_file(entry.path());
  }
  return entries;
}

std::string read_whole_file(const fs::path& file) {
  std::ifstream stream(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>()};
}

void write_whole_file(const fs::path& file, const std::string& text) {
  std::ofstream stream(file, std::ios::binary);
  stream << text;
  if (!stream) throw std::runtime_error("could not write " + file.string());
}

fs::path test_data(const std::string& relative) { return fs::path(RUNOUT_TEST_DATA_DIR) / relative; }

}  // namespace runout::app::testing
