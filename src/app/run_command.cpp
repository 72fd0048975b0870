// `runout run`: the whole path of a run, from the site file to the outputs, and its continuation
// from OUT/checkpoint.h5 with --resume (docs/checkpoint.md).
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "app/commands.hpp"
#include "app/cpu_time.hpp"
#include "app/errors.hpp"
#include "app/revision.hpp"
#include "core/simulation.hpp"
#include "domain/scene.hpp"
#include "io/checkpoint.hpp"
#include "io/run_outputs.hpp"
#include "metrics/recorder.hpp"

namespace runout::app {
namespace {

namespace fs = std::filesystem;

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

constexpr const char* checkpoint_name = "checkpoint.h5";

// The files a run writes; --overwrite removes exactly these, nothing else of the user's.
const char* const run_files[] = {"run.pvd", "terrain.vtp", "metrics.json", "timeseries.csv", "profiles.csv",
                                 "summary.png", "run.log", checkpoint_name};

bool is_frame_file(const std::string& name) {
  return (name.starts_with("points_") && name.ends_with(".vtp")) || (name.starts_with("grid_") && name.ends_with(".vti"));
}

bool is_run_file(const std::string& name) {
  for (const char* run_file : run_files) {
    if (name == run_file) return true;
  }
  return is_frame_file(name);
}

// The temporaries of the atomic writes (".<name>.tmp.<pid>.<n>", io/atomic_file.hpp) that a killed
// run left behind in the folder and its frames: never outputs, removed before a run writes there.
void remove_stale_temporaries(const fs::path& folder) {
  static const std::regex temporary(R"(\.(.+)\.tmp\.[0-9]+\.[0-9]+)");
  for (const fs::path& place : {folder, folder / "frames"}) {
    if (!fs::is_directory(place)) continue;
    for (const auto& entry : fs::directory_iterator(place)) {
      std::smatch match;
      const std::string name = entry.path().filename().string();
      if (entry.is_regular_file() && std::regex_match(name, match, temporary) && is_run_file(match[1].str())) {
        fs::remove(entry.path());
      }
    }
  }
}

void prepare_output_folder(const fs::path& folder, bool overwrite) {
  const fs::file_status status = output_path_status(folder);
  if (fs::exists(status) && !fs::is_directory(status)) {
    throw InputError("output " + folder.string() + " exists and is not a folder");
  }
  // OUT/frames must be a folder the run can write into; checked before --overwrite removes
  // anything, so that a run that cannot start loses no earlier outputs.
  const fs::file_status frames = output_path_status(folder / "frames");
  if (fs::exists(frames) && !fs::is_directory(frames)) {
    throw InputError("output " + (folder / "frames").string() +
                     " exists and is not a folder (the run writes its frames there): move it, or choose another -o");
  }
  if (fs::exists(status) && !fs::is_empty(folder)) {
    if (!overwrite) {
      throw InputError("output folder " + folder.string() +
                       " is not empty (an earlier run?): choose another -o, or add --overwrite to replace "
                       "the outputs of a run there");
    }
    remove_stale_temporaries(folder);
    for (const char* name : run_files) fs::remove(folder / name);
    if (fs::is_directory(folder / "frames")) {
      for (const auto& entry : fs::directory_iterator(folder / "frames")) {
        if (is_frame_file(entry.path().filename().string())) fs::remove(entry.path());
      }
    }
  }
  create_output_folder(folder);
}

class Progress {
 public:
  // A resumed run starts at start_time after start_steps: rates count this session's steps only.
  Progress(bool quiet, double end_time, double start_time, long start_steps)
      : quiet_(quiet),
        end_time_(end_time),
        start_time_(start_time),
        start_steps_(start_steps),
        interactive_(isatty(STDERR_FILENO)) {}
  void update(const core::Simulation& simulation, bool force = false) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (!force && since < (interactive_ ? 0.5 : 10.0)) return;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0.0 ? (simulation.n_steps() - start_steps_) / elapsed : 0.0;
    const double t = simulation.time();
    const double remaining = t > start_time_ ? elapsed * (end_time_ - t) / (t - start_time_) : 0.0;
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
  double start_time_;
  long start_steps_;
  bool interactive_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_{};
};

// The flow met the far end of the domain, which stopped it: its runout is the domain's.
std::string domain_end_warning(const metrics::Summary& s) {
  std::ostringstream text;
  text << std::setprecision(4) << "the flow reached the end of the domain (x = " << s.domain_end
       << " m) at t = " << s.time_reached_domain_end
       << " s, which then held it: L_fin and delta_L are bounded by the domain, not by the flow; "
          "enlarge the domain (step.domain_length_m) and run again";
  return text.str();
}

// The points lie in lines with empty cells between them: the deposit's surface encloses less than
// their volume, and H_fin and delta_L depend on the number of points a cell.
std::string points_in_lines_warning(const metrics::Summary& s) {
  std::ostringstream text;
  text << std::setprecision(3) << "the deposit's area is " << 100.0 * s.area_shortfall()
       << " % of the initial area short of the points' volume: the points lie in lines with empty cells "
          "between them, where the flow stretched the material several-fold, and H_fin and delta_L depend on "
          "the points a cell (docs/validation_history.md, \"Points in lines\"); run again with more "
          "(grid.points_per_cell) and compare";
  return text.str();
}

std::string summary_text(const metrics::Summary& s, const io::RunCost& cost, double session_wall_time) {
  std::ostringstream text;
  text << std::setprecision(4);
  text << "aspect ratio a = H_ini/L_ini = " << s.aspect_ratio << " (H_ini = " << s.H_ini << " m, L_ini = " << s.L_ini
       << " m)\n";
  text << "runout delta_L = " << s.delta_L << " m (L_fin = " << s.L_fin << " m), delta_L/L_ini = " << s.delta_L / s.L_ini
       << "\n";
  text << "final height H_fin = " << s.H_fin << " m (at the back wall " << s.H_fin_back_wall << " m), H_fin/L_ini = "
       << s.H_fin / s.L_ini << "\n";
  if (std::isfinite(s.t_fin)) {
    text << "arrest t_fin = " << s.t_fin << " s";
    if (s.flow_start > 0.0) text << ", " << s.flow_duration() << " s after the gate's removal";
    text << " = " << s.flow_duration() / s.t_c << " t_c\n";
  } else {
    text << "arrest: the front had not stopped by the end of the run\n";
  }
  text << "Fahrboeschung " << s.fahrboeschung_deg << " deg (drop " << s.fahrboeschung_drop << " m over "
       << s.fahrboeschung_reach << " m)\n";
  text << "volume change " << 100.0 * s.volume_relative_change << " %, mass change " << s.mass_relative_change << "\n";
  if (s.reached_domain_end()) text << "warning: " << domain_end_warning(s) << "\n";
  if (s.points_in_lines()) text << "warning: " << points_in_lines_warning(s) << "\n";
  text << s.n_points << " points";
  if (s.n_points_split > 0) text << " (" << s.n_points - s.n_points_split << " seeded, " << s.n_points_split << " split)";
  text << ", " << s.n_cells << " cells, " << s.n_steps << " steps, " << std::setprecision(3) << cost.wall_s
       << " s wall time";
  if (cost.sessions > 1) text << " in " << cost.sessions << " sessions (" << session_wall_time << " s in this one)";
  text << "; stopped: " << s.stop_reason << "\n";
  return text.str();
}

// RUNOUT_DEBUG_SIGINT_AT_STEP=N raises SIGINT right after step N (docs/checkpoint.md, "Testing"):
// the path of a user's Ctrl-C, handler included, at a step a test can reproduce. Negative: unset.
long debug_interrupt_step() {
  const char* text = std::getenv("RUNOUT_DEBUG_SIGINT_AT_STEP");
  if (text == nullptr) return -1;
  char* end = nullptr;
  const long step = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || step < 1) {
    throw InputError(std::string("RUNOUT_DEBUG_SIGINT_AT_STEP='") + text + "' is not a step number (1, 2, ...)");
  }
  return step;
}

// The checkpoint of the run in `folder`, checked against the site before anything there changes:
// a missing, damaged or foreign checkpoint stops the command (status 2), never a fresh start.
io::Checkpoint checkpoint_to_resume(const fs::path& folder, const config::SiteConfig& site) {
  if (!fs::is_directory(output_path_status(folder))) {
    throw InputError("cannot resume: " + folder.string() + " is not a folder (give the output folder of a run)");
  }
  const fs::path file = folder / checkpoint_name;
  if (!fs::exists(file)) {
    throw InputError("cannot resume: there is no " + file.string() +
                     " (the run stopped before its first checkpoint, or the folder holds no run); nothing was "
                     "changed: to start again, run with -o " + folder.string() + " --overwrite");
  }
  io::Checkpoint checkpoint;
  try {
    checkpoint = io::read_checkpoint(file);
  } catch (const io::CheckpointVersionError& error) {
    throw InputError(std::string("cannot resume: ") + error.what() +
                     ". Resume it with the runout that wrote it, or start the run again with -o " + folder.string() +
                     " --overwrite; nothing was changed in " + folder.string());
  } catch (const io::CheckpointError& error) {
    throw InputError(std::string("cannot resume from a damaged checkpoint: ") + error.what() +
                     "; nothing was changed in " + folder.string());
  }
  const auto& saved = checkpoint.provenance;
  if (saved.config_hash != site.config_hash) {
    // The hash covers every key's effective value, so a runout with other defaults can hash the
    // same site file differently (docs/sites.md, "The configuration hash").
    const std::string writer =
        written_by_another_runout(saved.version, saved.git_revision)
            ? "; the checkpoint was written by runout " + saved.version + " (git " + saved.git_revision +
                  "), whose site keys or defaults may differ from this one's (" + version_text() +
                  "): if the site is the same, resume with that runout"
            : std::string();
    throw InputError("cannot resume: the site's config hash " + site.config_hash + " (" + site.file.string() +
                     " with the --set options given) is not the checkpoint's " + saved.config_hash + " (" +
                     saved.site_file + ", command: " + saved.command_line +
                     "): resume with the same site file and --set options (site.name, by default the site folder's "
                     "name, counts: a renamed or copied site folder hashes differently)" + writer);
  }
  if (checkpoint.status == io::RunStatus::finished) {
    throw InputError("nothing to resume: the run in " + folder.string() + " has finished (" + checkpoint.stop_reason +
                     ")");
  }
  if (checkpoint.status == io::RunStatus::failed) {
    throw InputError("cannot resume: the run in " + folder.string() + " stopped (" + checkpoint.stop_reason +
                     "), and with the same settings it would stop again at the same step; " + file.string() +
                     " holds its last good state (docs/checkpoint.md)");
  }
  return checkpoint;
}

std::string checkpoint_text(const io::Checkpoint& checkpoint) {
  std::ostringstream text;
  text << std::setprecision(6) << "checkpoint.h5 at t = " << checkpoint.simulation.time << " s, step "
       << checkpoint.simulation.n_steps << " (" << io::to_string(checkpoint.status) << ", written "
       << checkpoint.written_utc << ")";
  return text.str();
}

// The loop's schedule: simulated times of the next sample, frame and checkpoint, s.
struct Schedule {
  double next_sample = 0.0;
  double next_frame = 0.0;
  double next_checkpoint = 0.0;
};

// The first time past t of an event every `interval` that was due at `next`, in its phase.
double next_after(double next, double interval, double t) {
  return next + interval * std::ceil((t - next) / interval + 1e-12);
}

// The relaxation before release, told in run.log: how it ended, or why the simulation could not
// go on (the SimulationError goes on to the caller, status 3, with the same words on stderr).
// Ctrl-C and SIGTERM end it early (report.stopped).
core::RelaxationReport form_initial_state(core::Simulation& simulation, io::RunOutputs& outputs, bool quiet) {
  core::RelaxationReport relaxation;
  try {
    relaxation = simulation.form_initial_state([] { return interrupt_requested.load(); });
  } catch (const core::SimulationError& error) {
    outputs.log(std::string("simulation failed in the initial relaxation, before release: ") + error.what());
    throw;
  }
  if (relaxation.stopped) return relaxation;
  std::ostringstream relaxed;
  relaxed << "initial state: " << relaxation.n_steps << " relaxation steps, out-of-balance " << relaxation.out_of_balance
          << " (tolerance " << relaxation.tolerance << ")" << (relaxation.converged ? "" : " NOT CONVERGED");
  outputs.log(relaxed.str());
  if (!relaxation.converged && !quiet) std::cerr << "warning: " << relaxed.str() << "\n";
  return relaxation;
}

int run(const RunOptions& options) {
  const long interrupt_at_step = debug_interrupt_step();
  const config::SiteConfig site = config::load_site(options.site, options.overrides);
  const domain::Scene scene = domain::build_scene(site);
  core::Simulation simulation(scene);
  const bool resuming = !options.resume.empty();
  std::optional<io::Checkpoint> resumed;
  fs::path folder;
  if (resuming) {
    folder = options.resume;
    resumed = checkpoint_to_resume(folder, site);
    try {
      simulation.restore(resumed->simulation);
    } catch (const std::invalid_argument& error) {
      throw InputError("cannot resume: " + (folder / checkpoint_name).string() + " does not fit the site: " +
                       error.what());
    }
    remove_stale_temporaries(folder);
  } else {
    folder = options.output.empty() ? fs::path("out") / site.name : fs::path(options.output);
    prepare_output_folder(folder, options.overwrite);
  }

  const io::RunProvenance provenance{RUNOUT_VERSION,      git_revision(),       site.config_hash,
                                     utc_now(),           site.file.string(),   options.command_line,
                                     resuming ? checkpoint_text(*resumed) : ""};
  io::RunOutputs outputs(folder, provenance);
  if (resuming) outputs.continue_log();
  outputs.log("runout " + version_text() + ", " + utc_now());
  outputs.log("command: " + options.command_line);
  outputs.log("site: " + site.file.string() + " (config hash " + site.config_hash + ")");
  // From here on a Ctrl-C or SIGTERM ends the run in order: the relaxation stops, or the time loop
  // saves a checkpoint and stops (docs/checkpoint.md).
  std::signal(SIGINT, request_interrupt);
  std::signal(SIGTERM, request_interrupt);
  const auto wall_start = std::chrono::steady_clock::now();
  const double cpu_start = process_cpu_seconds();
  // The run's cost so far: the earlier sessions' (to the checkpoint resumed from) and this one's.
  const io::RunCost earlier = resuming ? resumed->cost : io::RunCost{};
  const auto this_session = [&] {
    return io::RunCost{std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count(),
                       process_cpu_seconds() - cpu_start, 1};
  };
  core::RelaxationReport relaxation;
  if (resuming) {
    relaxation = resumed->relaxation;
  } else {
    for (const auto& physics : scene.physics.active) outputs.log("runs: " + physics);
    for (const auto& [what, why] : scene.physics.left_out) outputs.log("left out: " + what + " (" + why + ")");
    outputs.log(std::to_string(simulation.points().size()) + " points, " +
                std::to_string(simulation.grid().geometry.n_cells()) + " cells of " +
                std::to_string(scene.grid.cell_size) + " m");
    relaxation = form_initial_state(simulation, outputs, options.quiet);
    if (relaxation.stopped) {
      // Nothing was released, so there is no state to resume from: the run starts again.
      const std::string text = "interrupted in the initial relaxation, after " + std::to_string(relaxation.n_steps) +
                               " steps, before release; no checkpoint: start the run again with -o " + folder.string() +
                               " --overwrite";
      outputs.log(text);
      if (!options.quiet) std::cerr << text << "\n";
      return exit_interrupted;
    }
  }

  metrics::Recorder recorder(simulation);
  const auto& output = site.output;
  Schedule schedule;
  const fs::path checkpoint_file = folder / checkpoint_name;
  const auto save_checkpoint = [&](io::RunStatus run_status, const std::string& reason) {
    io::Checkpoint checkpoint;
    checkpoint.provenance = provenance;
    checkpoint.written_utc = utc_now();
    checkpoint.status = run_status;
    checkpoint.stop_reason = reason;
    checkpoint.simulation = simulation.state_without_points();  // the points are written from the simulation
    checkpoint.relaxation = relaxation;
    checkpoint.samples = recorder.samples();
    checkpoint.initial_mass = recorder.initial_mass();
    checkpoint.initial_volume = recorder.initial_volume();
    checkpoint.source_top = recorder.source_top();
    checkpoint.next_sample_time = schedule.next_sample;
    checkpoint.next_frame_time = schedule.next_frame;
    checkpoint.next_checkpoint_time = schedule.next_checkpoint;
    checkpoint.outputs = outputs.written();
    checkpoint.cost = earlier.and_then(this_session());
    io::write_checkpoint(checkpoint_file, checkpoint, simulation.points());
  };
  if (resuming) {
    recorder.restore(resumed->samples, resumed->initial_mass, resumed->initial_volume, resumed->source_top);
    outputs.resume(resumed->outputs, recorder);
    outputs.log("resumed from " + provenance.resumed_from);
    if (written_by_another_runout(resumed->provenance.version, resumed->provenance.git_revision)) {
      const std::string warning = "the checkpoint was written by runout " + resumed->provenance.version + " (" +
                                  resumed->provenance.git_revision + "): the run continues, but not necessarily "
                                  "as that version would have continued it";
      outputs.log("warning: " + warning);
      if (!options.quiet) std::cerr << "warning: " << warning << "\n";
    }
    schedule = {resumed->next_sample_time, resumed->next_frame_time, resumed->next_checkpoint_time};
  } else {
    recorder.sample(simulation, simulation.time_step_estimate());
    outputs.write_terrain(simulation);
    outputs.write_frame(simulation, recorder, output.vtk);
    schedule = {output.sample_interval, output.frame_interval, output.checkpoint_interval};
    if (output.checkpoint_interval > 0.0) save_checkpoint(io::RunStatus::running, "");  // at release
  }

  const double end_time = site.solver.end_time;
  std::string stop_reason = "end time reached";
  Progress progress(options.quiet, end_time, simulation.time(), simulation.n_steps());
  int status = exit_ok;
  try {
    while (true) {
      const double dt = simulation.step();
      const double t = simulation.time();
      if (simulation.n_steps() == interrupt_at_step) std::raise(SIGINT);
      if (t >= schedule.next_sample || t >= end_time) {
        recorder.sample(simulation, dt);
        schedule.next_sample = next_after(schedule.next_sample, output.sample_interval, t);
        if (recorder.arrested()) {
          stop_reason = "all material stopped";
          break;
        }
      }
      // At every frame time, with or without VTK files: the deposit's profile over time
      // (profiles.csv) is one of the run's outputs either way.
      if (t >= schedule.next_frame) {
        outputs.write_frame(simulation, recorder, output.vtk);
        schedule.next_frame = next_after(schedule.next_frame, output.frame_interval, t);
      }
      if (t >= end_time) break;
      if (interrupt_requested) {
        stop_reason = "interrupted";
        status = exit_interrupted;
        save_checkpoint(io::RunStatus::interrupted, stop_reason);
        break;
      }
      if (output.checkpoint_interval > 0.0 && t >= schedule.next_checkpoint) {
        schedule.next_checkpoint = next_after(schedule.next_checkpoint, output.checkpoint_interval, t);
        save_checkpoint(io::RunStatus::running, "");
      }
      progress.update(simulation);
    }
  } catch (const core::SimulationError& error) {
    stop_reason = std::string("simulation failed: ") + error.what();
    status = exit_simulation_failed;
    // The step that failed left the points as they were before it (core's guarantee), so this is
    // the last good state, kept for inspection (docs/checkpoint.md).
    save_checkpoint(io::RunStatus::failed, stop_reason);
  } catch (...) {
    // An output that could not be written, or memory run out: the tables as far as the run got
    // (they may lag behind the frames; RunOutputs::write_frame) before the error is reported.
    try {
      outputs.finish(recorder);
    } catch (...) {
      // the error on its way out says what could not be written
    }
    throw;
  }
  progress.finish();
  // The checkpoints of an interrupted or failed run were written above, before this last sample
  // and frame, so that a resumed run goes on exactly as the uninterrupted one.
  if (recorder.samples().back().step != simulation.n_steps()) recorder.sample(simulation, simulation.time_step_estimate());
  if (outputs.last_frame_time() < simulation.time()) outputs.write_frame(simulation, recorder, output.vtk);
  outputs.finish(recorder);
  const io::RunCost session = this_session();
  const io::RunCost cost = earlier.and_then(session);
  const metrics::Summary summary = recorder.summary(simulation, stop_reason);
  outputs.write_metrics(summary, relaxation, cost, session, simulation);
  if (output.summary_png) outputs.write_summary_figure(simulation, recorder, summary);
  const std::string text = summary_text(summary, cost, session.wall_s);
  outputs.log(text);
  // The finished checkpoint last: a run killed before it still has its last periodic checkpoint,
  // which --resume takes to write the end again, where one killed after a finished checkpoint but
  // before metrics.json would be neither resumable nor done.
  if (status == exit_ok) save_checkpoint(io::RunStatus::finished, stop_reason);
  if (options.print_summary) std::cout << "runout: " << site.name << " -> " << folder.string() << "\n" << text;
  if (status == exit_simulation_failed) std::cerr << "error: " << stop_reason << "\n";
  if (status == exit_interrupted && options.print_summary && !options.quiet) {
    std::cerr << "interrupted: continue with  runout run " << options.site << " --resume " << folder.string()
              << "  (and the same --set options)\n";
  }
  return status;
}

}  // namespace

int run_site(const RunOptions& options) {
  return guarded([&] {
    config::reject_repeated_overrides(options.overrides);
    return run(options);
  });
}

}  // namespace runout::app
