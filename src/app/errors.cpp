#include "app/errors.hpp"

#include <iostream>

#include "app/commands.hpp"
#include "app/revision.hpp"
#include "config/site_config.hpp"
#include "core/simulation.hpp"
#include "geometry/polygon.hpp"
#include "io/output_error.hpp"

namespace runout::app {

int guarded(const std::function<int()>& command) {
  try {
    return command();
  } catch (const config::ConfigError& error) {
    std::cerr << "error: " << error.what() << "\n";
    return exit_bad_input;
  } catch (const geometry::GeometryError& error) {
    std::cerr << "error: " << error.what() << "\n";
    return exit_bad_input;
  } catch (const InputError& error) {
    std::cerr << "error: " << error.what() << "\n";
    return exit_bad_input;
  } catch (const core::SimulationError& error) {
    std::cerr << "error: the simulation could not go on: " << error.what() << "\n";
    return exit_simulation_failed;
  } catch (const io::OutputError& error) {
    std::cerr << "error: could not write an output: " << error.what() << "\n";
    return 1;
  } catch (const std::exception& error) {
    std::cerr << "error: " << error.what() << "\n";
    return 1;
  }
}

std::filesystem::file_status output_path_status(const std::filesystem::path& path) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (error && error != std::errc::no_such_file_or_directory && error != std::errc::not_a_directory) {
    throw InputError("cannot use the output path " + path.string() + ": " + error.message() + " (choose another folder)");
  }
  // A parent that is a file (not_a_directory): nothing is there, and creating it says why.
  return error ? std::filesystem::file_status(std::filesystem::file_type::not_found) : status;
}

void create_output_folder(const std::filesystem::path& folder) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) {
    throw InputError("cannot create the output folder " + folder.string() + ": " + error.message() +
                     " (choose another -o)");
  }
}

std::string version_text() { return std::string(RUNOUT_VERSION) + " (" + git_revision() + ")"; }

bool written_by_another_runout(const std::string& version, const std::string& revision) {
  return version != RUNOUT_VERSION || revision != git_revision();
}

std::string join_arguments(int argc, char** argv) {
  std::string line;
  for (int k = 0; k < argc; ++k) {
    if (k > 0) line += ' ';
    line += argv[k];
  }
  return line;
}

}  // namespace runout::app
