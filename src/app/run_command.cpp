// `runout run`: the whole path of a run, from the site file to the outputs.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "app/commands.hpp"
#include "app/errors.hpp"
#include "core/simulation.hpp"
#include "domain/scene.hpp"
#include "io/run_outputs.hpp"
#include "metrics/recorder.hpp"

namespace runout::app {
namespace {

std::atomic<bool> interrupt_requested{false};
extern "C" void request_interrupt(int) { interrupt_requested = true; }

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

// The files a run writes; --overwrite removes exactly these, nothing else of the user's.
const char* const run_files[] = {"run.pvd", "terrain.vtp", "metrics.json", "timeseries.csv", "profiles.csv",
                                 "summary.png", "run.log", "checkpoint.h5"};

void prepare_output_folder(const std::filesystem::path& folder, bool overwrite) {
  namespace fs = std::filesystem;
  if (fs::exists(folder) && !fs::is_directory(folder)) {
    throw InputError("output " + folder.string() + " exists and is not a folder");
  }
  if (fs::exists(folder) && !fs::is_empty(folder)) {
    if (!overwrite) {
      throw InputError("output folder " + folder.string() +
                       " is not empty (an earlier run?): choose another -o, or add --overwrite to replace "
                       "the outputs of a run there");
    }
    for (const char* name : run_files) fs::remove(folder / name);
    if (fs::is_directory(folder / "frames")) {
      for (const auto& entry : fs::directory_iterator(folder / "frames")) {
        const std::string name = entry.path().filename().string();
        const bool frame = (name.starts_with("points_") && name.ends_with(".vtp")) ||
                           (name.starts_with("grid_") && name.ends_with(".vti"));
        if (frame) fs::remove(entry.path());
      }
    }
  }
  fs::create_directories(folder);
}

class Progress {
 public:
  Progress(bool quiet, double end_time) : quiet_(quiet), end_time_(end_time), interactive_(isatty(STDERR_FILENO)) {}
  void update(const core::Simulation& simulation, bool force = false) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (!force && since < (interactive_ ? 0.5 : 10.0)) return;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0.0 ? simulation.n_steps() / elapsed : 0.0;
    const double t = simulation.time();
    const double remaining = t > 0.0 ? elapsed * (end_time_ - t) / t : 0.0;
    std::ostringstream line;
    line << std::fixed << std::setprecision(3) << "t = " << t << " / " << end_time_ << " s, " << simulation.n_steps()
         << " steps, " << std::setprecision(0) << rate << " steps/s, at most " << remaining << " s left";
    std::cerr << (interactive_ ? "\r" : "") << line.str() << (interactive_ ? "   " : "\n") << std::flush;
    last_ = now;
  }
  void finish() {
    if (!quiet_ && interactive_) std::cerr << "\n";
  }

 private:
  bool quiet_;
  double end_time_;
  bool interactive_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_{};
};

std::string summary_text(const metrics::Summary& s, double wall_time) {
  std::ostringstream text;
  text << std::setprecision(4);
  text << "aspect ratio a = H_ini/L_ini = " << s.aspect_ratio << " (H_ini = " << s.H_ini << " m, L_ini = " << s.L_ini
       << " m)\n";
  text << "runout delta_L = " << s.delta_L << " m (L_fin = " << s.L_fin << " m), delta_L/L_ini = " << s.delta_L / s.L_ini
       << "\n";
  text << "final height H_fin = " << s.H_fin << " m (at the back wall " << s.H_fin_back_wall << " m), H_fin/L_ini = "
       << s.H_fin / s.L_ini << "\n";
  if (std::isfinite(s.t_fin)) {
    text << "arrest t_fin = " << s.t_fin << " s = " << s.t_fin / s.t_c << " t_c\n";
  } else {
    text << "arrest: the front had not stopped by the end of the run\n";
  }
  text << "volume change " << 100.0 * s.volume_relative_change << " %, mass change " << s.mass_relative_change << "\n";
  text << s.n_points << " points, " << s.n_cells << " cells, " << s.n_steps << " steps, " << std::setprecision(3)
       << wall_time << " s wall time; stopped: " << s.stop_reason << "\n";
  return text.str();
}

int run(const RunOptions& options) {
  const config::SiteConfig site = config::load_site(options.site, options.overrides);
  const domain::Scene scene = domain::build_scene(site);
  core::Simulation simulation(scene);
  const std::filesystem::path folder = options.output.empty() ? std::filesystem::path("out") / site.name
                                                               : std::filesystem::path(options.output);
  prepare_output_folder(folder, options.overwrite);

  io::RunOutputs outputs(folder, {RUNOUT_VERSION, RUNOUT_GIT_REVISION, site.config_hash, utc_now(),
                                  site.file.string(), options.command_line});
  outputs.log("runout " + version_text() + ", " + utc_now());
  outputs.log("command: " + options.command_line);
  outputs.log("site: " + site.file.string() + " (config hash " + site.config_hash + ")");
  for (const auto& physics : scene.physics.active) outputs.log("runs: " + physics);
  for (const auto& [what, why] : scene.physics.left_out) outputs.log("left out: " + what + " (" + why + ")");
  outputs.log(std::to_string(simulation.points().size()) + " points, " +
              std::to_string(simulation.grid().geometry.n_cells()) + " cells of " +
              std::to_string(scene.grid.cell_size) + " m");

  const auto wall_start = std::chrono::steady_clock::now();
  const core::RelaxationReport relaxation = simulation.form_initial_state();
  std::ostringstream relaxed;
  relaxed << "initial state: " << relaxation.n_steps << " relaxation steps, out-of-balance " << relaxation.out_of_balance
          << " (tolerance " << relaxation.tolerance << ")" << (relaxation.converged ? "" : " NOT CONVERGED");
  outputs.log(relaxed.str());
  if (!relaxation.converged && !options.quiet) std::cerr << "warning: " << relaxed.str() << "\n";

  metrics::Recorder recorder(simulation);
  recorder.sample(simulation, simulation.time_step_estimate());
  outputs.write_terrain(simulation);
  outputs.write_frame(simulation, recorder);

  std::signal(SIGINT, request_interrupt);
  std::signal(SIGTERM, request_interrupt);
  const auto& output = site.output;
  const double end_time = site.solver.end_time;
  double next_sample = output.sample_interval;
  double next_frame = output.frame_interval;
  std::string stop_reason = "end time reached";
  Progress progress(options.quiet, end_time);
  int status = exit_ok;
  try {
    while (true) {
      const double dt = simulation.step();
      const double t = simulation.time();
      if (t >= next_sample || t >= end_time) {
        recorder.sample(simulation, dt);
        next_sample += output.sample_interval * std::ceil((t - next_sample) / output.sample_interval + 1e-12);
        if (recorder.arrested()) {
          stop_reason = "all material stopped";
          break;
        }
      }
      if (output.vtk && t >= next_frame) {
        outputs.write_frame(simulation, recorder);
        next_frame += output.frame_interval * std::ceil((t - next_frame) / output.frame_interval + 1e-12);
      }
      if (t >= end_time) break;
      if (interrupt_requested) {
        stop_reason = "interrupted";
        status = exit_interrupted;
        break;
      }
      progress.update(simulation);
    }
  } catch (const core::SimulationError& error) {
    stop_reason = std::string("simulation failed: ") + error.what();
    status = exit_simulation_failed;
  }
  progress.finish();
  if (recorder.samples().back().step != simulation.n_steps()) recorder.sample(simulation, simulation.time_step_estimate());
  if (outputs.last_frame_time() < simulation.time()) outputs.write_frame(simulation, recorder);
  const double wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const metrics::Summary summary = recorder.summary(simulation, stop_reason);
  outputs.write_metrics(summary, relaxation, wall_time, simulation);
  if (output.summary_png) outputs.write_summary_figure(simulation, recorder, summary);
  const std::string text = summary_text(summary, wall_time);
  outputs.log(text);
  std::cout << "runout: " << site.name << " -> " << folder.string() << "\n" << text;
  if (status == exit_simulation_failed) std::cerr << "error: " << stop_reason << "\n";
  return status;
}

}  // namespace

int run_site(const RunOptions& options) {
  return guarded([&] { return run(options); });
}

}  // namespace runout::app
