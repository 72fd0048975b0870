#pragma once
// How the command line turns exceptions into messages and exit statuses.
#include <filesystem>
#include <functional>
#include <stdexcept>

namespace runout::app {

// Bad use of the command line itself (an output folder that is a file, ...): exit status 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Creates `folder` and its parents. One that cannot be created (no permission, a read-only file
// system, a parent that is a file) is bad input, an InputError naming the folder and the reason.
void create_output_folder(const std::filesystem::path& folder);

// What is at an output path the user gave (-o, --resume): file_type::not_found when nothing is; a
// path the system cannot look at (a name longer than 255 bytes, no permission on a parent) is bad
// input, an InputError naming the path and the reason, not an exception of the standard library.
std::filesystem::file_status output_path_status(const std::filesystem::path& path);

// Runs a command, printing "error: ..." for any exception, with exit status 2 for bad input
// (config, geometry, command line), 3 for a failed simulation and 1 for anything else.
int guarded(const std::function<int()>& command);

}  // namespace runout::app
