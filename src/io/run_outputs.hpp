#pragma once
// The files of `runout run SITE -o OUT` (ARCHITECTURE.md, "Outputs"): OUT/run.pvd with
// frames/points_NNNN.vtp and frames/grid_NNNN.vti, terrain.vtp, metrics.json, timeseries.csv,
// profiles.csv, summary.png and run.log. Every file is replaced atomically, so a run killed at any
// moment leaves the previous, readable version of each.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/simulation.hpp"
#include "io/pvd_series.hpp"
#include "metrics/recorder.hpp"

namespace runout::io {

// What made the outputs (STYLE.md habit 11).
struct RunProvenance {
  std::string version;
  std::string git_revision;
  std::string config_hash;
  std::string date_utc;
  std::string site_file;
  std::string command_line;
  std::string resumed_from;  // empty, or the checkpoint a resumed run continued from
};

// What a run has cost, over every session of it (a resumed run adds its own to what its checkpoint
// says the earlier ones cost up to that checkpoint; work done after it and lost is not counted, so
// the sum is what the run would have cost uninterrupted, give or take the reading of the checkpoint).
struct RunCost {
  double wall_s = 0.0;  // wall time from the initial relaxation on, s
  double cpu_s = 0.0;   // CPU time of the process (user + system, every thread) over the same, s
  int sessions = 0;     // how many sessions the run took (1: never resumed)
  // This cost and one more session's.
  RunCost and_then(const RunCost& session) const { return {wall_s + session.wall_s, cpu_s + session.cpu_s, sessions + 1}; }
};

// What the outputs of a run hold so far (saved in its checkpoint): run.pvd's frames and
// profiles.csv's rows (time_s, x_m, thickness_m, surface_m).
struct WrittenOutputs {
  std::vector<PvdFrame> frames;
  std::vector<std::vector<double>> profile_rows;
  int n_frames = 0;
  double last_frame_time = -1.0;  // s; negative before the first frame
};

class RunOutputs {
 public:
  // The folder must exist and be empty (the command line checks and creates it), unless the run
  // is resumed (resume()).
  RunOutputs(std::filesystem::path folder, RunProvenance provenance);
  ~RunOutputs();

  // Continues the outputs of a run in the folder from its checkpoint: run.pvd, profiles.csv and
  // timeseries.csv are rewritten to hold exactly what they held when the checkpoint was taken
  // (what a killed or interrupted run wrote after it is forgotten, and frames numbered from
  // written.n_frames on are removed, to be written again).
  void resume(const WrittenOutputs& written, const metrics::Recorder& recorder);
  // Keeps the lines already in the folder's run.log: the next ones are appended to them. Call it
  // before the first log() of a resumed run.
  void continue_log();
  WrittenOutputs written() const;

  void write_terrain(const core::Simulation& simulation);
  // A frame of every point field and of the grid, appended to run.pvd (unless `vtk` is false:
  // output.vtk); the deposit profile at this time joins profiles.csv, which with timeseries.csv is
  // written again when it has grown by a quarter or ten seconds have passed (run_outputs.cpp: and
  // twenty times its last rewrite's time).
  void write_frame(const core::Simulation& simulation, const metrics::Recorder& recorder, bool vtk = true);
  // profiles.csv and timeseries.csv brought up to date: at the end of a run, before metrics.json.
  void finish(const metrics::Recorder& recorder);
  // `cost`: the whole run's, over every session; `session`: this session's part of it.
  void write_metrics(const metrics::Summary& summary, const core::RelaxationReport& relaxation, const RunCost& cost,
                     const RunCost& session, const core::Simulation& simulation);
  void write_summary_figure(const core::Simulation& simulation, const metrics::Recorder& recorder,
                            const metrics::Summary& summary);
  void log(const std::string& line);
  int n_frames() const;
  double last_frame_time() const;
  const std::filesystem::path& folder() const { return folder_; }

 private:
  void write_vtk_frame(const core::Simulation& simulation, const metrics::Recorder& recorder);
  void write_tables(const metrics::Recorder& recorder);
  void write_timeseries(const metrics::Recorder& recorder);
  void write_log();
  struct State;
  std::filesystem::path folder_;
  RunProvenance provenance_;
  std::unique_ptr<State> state_;
};

}  // namespace runout::io
