#pragma once
// OUT/checkpoint.h5: everything `runout run SITE --resume OUT` needs to continue a run exactly
// where it was (ARCHITECTURE.md, "Outputs"). One HDF5 file whose layout is documented in
// docs/checkpoint.md and readable with h5py: the points as datasets, the clock and the energy
// accounts as attributes, the walls, the run loop's schedule, the Recorder's samples (so that
// timeseries.csv and the arrest test continue) and the list of outputs already written.
//
// The file is written under a temporary name and renamed over the previous one (atomic_file.hpp),
// so a run killed at any moment leaves the previous checkpoint or the new one, never a torn file.
// Every numeric dataset carries a Fletcher-32 checksum and the file's metadata its own (HDF5 1.10
// format), so a damaged file is refused when read instead of resuming from wrong numbers.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/simulation.hpp"
#include "io/run_outputs.hpp"
#include "metrics/recorder.hpp"

namespace runout::io {

// Version of the layout of docs/checkpoint.md; read_checkpoint refuses any other.
inline constexpr int checkpoint_format_version = 5;  // 2: the points' opening; 3: J for F; 4: walls' holding strength, energy scale; 5: the run's cost

// Why the checkpoint was written; only `running` and `interrupted` ones can be resumed.
enum class RunStatus {
  running,      // a periodic checkpoint
  interrupted,  // SIGINT or SIGTERM
  failed,       // the simulation stopped (core::SimulationError): the last good state
  finished,     // the run ended (end time or arrest)
};

std::string to_string(RunStatus status);

struct Checkpoint {
  RunProvenance provenance;            // of the run that wrote it; config_hash is checked on resume
  std::string written_utc;             // when this checkpoint was written
  RunStatus status = RunStatus::running;
  std::string stop_reason;             // empty while running
  core::SimulationState simulation;
  core::RelaxationReport relaxation;   // of the initial state (metrics.json reports it)
  std::vector<metrics::Sample> samples;
  double initial_mass = 0.0;           // the Recorder's sums at release, kg/m and m2
  double initial_volume = 0.0;
  Vec2 source_top = Vec2::Zero();      // the Recorder's source top at release (x rear, z top), m
  // The run loop's schedule: simulated times of the next sample, frame and checkpoint, s.
  double next_sample_time = 0.0;
  double next_frame_time = 0.0;
  double next_checkpoint_time = 0.0;
  WrittenOutputs outputs;
  RunCost cost;                        // of the run up to this checkpoint, over its sessions so far
};

// A checkpoint that cannot be read: missing, not HDF5, truncated, damaged (a checksum fails),
// written by another format version, or missing or holding inconsistent data.
class CheckpointError : public std::runtime_error {
 public:
  CheckpointError(std::filesystem::path file, const std::string& message);
  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
};

// A checkpoint that is whole but of another format version than this runout reads (written by an
// older or a newer runout): no damage, and the runout that wrote it can still resume it.
class CheckpointVersionError : public CheckpointError {
 public:
  CheckpointVersionError(std::filesystem::path file, std::int64_t version, const std::string& written_by);
  std::int64_t version() const { return version_; }

 private:
  std::int64_t version_;
};

// Replaces `file` atomically. Throws OutputError when it cannot be written (the previous file, if
// any, is then left as it was).
void write_checkpoint(const std::filesystem::path& file, const Checkpoint& checkpoint);
// The same, with the points taken from `points` instead of checkpoint.simulation.points (which is
// then ignored and may be empty): a running simulation's own arrays, written without copying them
// (core::Simulation::state_without_points()).
void write_checkpoint(const std::filesystem::path& file, const Checkpoint& checkpoint, const core::Points& points);

// Reads a file write_checkpoint wrote, every field bit for bit. Throws CheckpointError.
Checkpoint read_checkpoint(const std::filesystem::path& file);

}  // namespace runout::io
