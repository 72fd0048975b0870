#include "io/run_outputs.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/csv_table.hpp"
#include "io/json_object.hpp"
#include "io/output_error.hpp"
#include "io/pvd_series.hpp"
#include "io/summary_figure.hpp"
#include "io/vtk_grid.hpp"
#include "io/vtk_lines.hpp"
#include "io/vtk_points.hpp"

namespace runout::io {

struct RunOutputs::State {
  explicit State(const std::filesystem::path& folder) : series(folder / "run.pvd") {}
  PvdSeries series;
  std::vector<std::vector<double>> profile_rows;  // time, x, thickness, surface
  std::vector<std::string> log_lines;
  int n_frames = 0;
  double last_frame_time = -1.0;
  // profiles.csv and timeseries.csv as last written: their rows then, and when (tables_due).
  std::size_t profile_rows_written = 0;
  std::size_t samples_written = 0;
  std::chrono::steady_clock::time_point tables_written_at = std::chrono::steady_clock::now();
  std::chrono::duration<double> table_write_time{0.0};  // of the last rewrite
  int table_writes = 0;
};

namespace {

Provenance as_vtk_provenance(const RunProvenance& p) {
  return {{"runout_version", p.version}, {"git_revision", p.git_revision}, {"config_hash", p.config_hash},
          {"date_utc", p.date_utc}, {"site_file", p.site_file}};
}

// profiles.csv and timeseries.csv are rewritten whole, atomically, so that a reader never sees a
// torn file; rewritten at every frame, the bytes written grew with the square of the number of
// frames (docs/robustness.md). So they are rewritten at a frame only when either has grown by a
// quarter since it was last written, or when ten seconds of wall time have passed and twenty times
// the last rewrite's own time, and always by finish(). The sizes written by growth then rise
// geometrically, their sum below five times the final files' (1 / (1 - 1/1.25)); the rewrites by
// time take at most a twentieth of the wall time. During a run the tables are at most a fifth of
// their rows, or ten seconds (twenty rewrites' time), behind the frames.
constexpr double table_growth = 0.25;
constexpr std::chrono::duration<double> table_staleness{10.0};
constexpr double table_write_share = 1.0 / 20.0;

bool grown(std::size_t rows, std::size_t rows_written) {
  return static_cast<double>(rows) >= (1.0 + table_growth) * static_cast<double>(rows_written) && rows > rows_written;
}

std::string frame_name(const char* stem, int index) {
  char name[64];
  std::snprintf(name, sizeof name, "%s_%04d", stem, index);
  return name;
}

}  // namespace

RunOutputs::RunOutputs(std::filesystem::path folder, RunProvenance provenance)
    : folder_(std::move(folder)), provenance_(std::move(provenance)), state_(std::make_unique<State>(folder_)) {
  std::error_code error;
  std::filesystem::create_directories(folder_ / "frames", error);
  if (error) throw OutputError(folder_ / "frames", "cannot create the frames folder: " + error.message());
}

RunOutputs::~RunOutputs() = default;

void RunOutputs::resume(const WrittenOutputs& written, const metrics::Recorder& recorder) {
  namespace fs = std::filesystem;
  // run.pvd as on disk, less the frames after the checkpoint's last one (every later frame has a
  // later time, since time grows with each step); rebuilt from the checkpoint's list if that does
  // not give it back (a missing or different run.pvd).
  const fs::path pvd_file = folder_ / "run.pvd";
  bool series_restored = false;
  if (fs::is_regular_file(pvd_file)) {
    try {
      PvdSeries on_disk = PvdSeries::read(pvd_file);
      on_disk.remove_after(written.last_frame_time);
      const auto& frames = on_disk.frames();
      series_restored = frames.size() == written.frames.size() &&
                        std::equal(frames.begin(), frames.end(), written.frames.begin(), [](const auto& a, const auto& b) {
                          return a.time == b.time && a.file == b.file && a.part == b.part;
                        });
      if (series_restored) state_->series = std::move(on_disk);
    } catch (const OutputError&) {
      series_restored = false;
    }
  }
  if (!series_restored) {
    state_->series = PvdSeries(pvd_file);
    for (const auto& frame : written.frames) state_->series.add(frame.time, frame.file, frame.part);
    // No frames (output.vtk = false): no run.pvd, as in a run never interrupted.
    if (written.frames.empty()) {
      std::error_code ignored;
      fs::remove(pvd_file, ignored);
    }
  }
  state_->n_frames = written.n_frames;
  state_->last_frame_time = written.last_frame_time;
  // Frame files a run wrote after its checkpoint, numbered from n_frames on: the resumed run
  // writes its own under these names; any left over would be listed nowhere.
  static const std::regex frame_file(R"((points|grid)_([0-9]+)\.(vtp|vti))");
  std::vector<fs::path> later_frames;
  for (const auto& entry : fs::directory_iterator(folder_ / "frames")) {
    std::smatch match;
    const std::string name = entry.path().filename().string();
    if (std::regex_match(name, match, frame_file) && std::stol(match[2].str()) >= written.n_frames) {
      later_frames.push_back(entry.path());
    }
  }
  for (const auto& file : later_frames) fs::remove(file);
  state_->profile_rows = written.profile_rows;
  write_tables(recorder);
}

void RunOutputs::continue_log() {
  std::vector<std::string> earlier_lines;
  std::ifstream log_file(folder_ / "run.log");
  for (std::string line; std::getline(log_file, line);) earlier_lines.push_back(line);
  state_->log_lines.insert(state_->log_lines.begin(), earlier_lines.begin(), earlier_lines.end());
}

WrittenOutputs RunOutputs::written() const {
  return {state_->series.frames(), state_->profile_rows, state_->n_frames, state_->last_frame_time};
}

int RunOutputs::n_frames() const { return state_->n_frames; }
double RunOutputs::last_frame_time() const { return state_->last_frame_time; }

void RunOutputs::log(const std::string& line) {
  state_->log_lines.push_back(line);
  write_log();
}

void RunOutputs::write_log() {
  std::string text;
  for (const auto& line : state_->log_lines) text += line + "\n";
  write_text_atomically(folder_ / "run.log", text);
}

void RunOutputs::write_terrain(const core::Simulation& simulation) {
  std::vector<double> xz;
  for (const auto& point : simulation.scene().terrain.points) {
    xz.push_back(point.x());
    xz.push_back(point.y());
  }
  write_polyline_vtp(folder_ / "terrain.vtp", xz, as_vtk_provenance(provenance_));
}

void RunOutputs::write_frame(const core::Simulation& simulation, const metrics::Recorder& recorder, bool vtk) {
  if (vtk) write_vtk_frame(simulation, recorder);
  const double time = simulation.time();
  state_->last_frame_time = time;
  const metrics::DepositProfile profile = recorder.profile(simulation);
  for (std::size_t k = 0; k < profile.thickness.size(); ++k) {
    state_->profile_rows.push_back({time, profile.bin_center(k), profile.thickness[k], profile.surface[k]});
  }
  const State& s = *state_;
  const auto since_written = std::chrono::steady_clock::now() - s.tables_written_at;
  if (grown(s.profile_rows.size(), s.profile_rows_written) || grown(recorder.samples().size(), s.samples_written) ||
      (since_written >= table_staleness && since_written >= s.table_write_time / table_write_share)) {
    write_tables(recorder);
  }
}

void RunOutputs::finish(const metrics::Recorder& recorder) {
  if (state_->profile_rows.size() != state_->profile_rows_written || recorder.samples().size() != state_->samples_written) {
    write_tables(recorder);
  }
}

void RunOutputs::write_tables(const metrics::Recorder& recorder) {
  const auto start = std::chrono::steady_clock::now();
  write_csv_atomically(folder_ / "profiles.csv", {"time_s", "x_m", "thickness_m", "surface_m"}, state_->profile_rows);
  write_timeseries(recorder);
  state_->profile_rows_written = state_->profile_rows.size();
  state_->samples_written = recorder.samples().size();
  state_->tables_written_at = std::chrono::steady_clock::now();
  state_->table_write_time = state_->tables_written_at - start;
  ++state_->table_writes;
}

void RunOutputs::write_vtk_frame(const core::Simulation& simulation, const metrics::Recorder& recorder) {
  const auto& points = simulation.points();
  const std::size_t n = points.size();
  std::vector<double> positions(2 * n), velocity(2 * n), displacement(2 * n), stress(4 * n), plastic_strain(n),
      opening(n), volume(n), mass(n), pressure(n);
  std::vector<std::int32_t> material(n), flowing(n), id(n);
  const double flowing_speed = recorder.flowing_speed();
  for (std::size_t p = 0; p < n; ++p) {
    positions[2 * p] = points.x[p].x();
    positions[2 * p + 1] = points.x[p].y();
    velocity[2 * p] = points.v[p].x();
    velocity[2 * p + 1] = points.v[p].y();
    displacement[2 * p] = points.x[p].x() - points.x_start[p].x();
    displacement[2 * p + 1] = points.x[p].y() - points.x_start[p].y();
    const Sym3& s = points.sigma[p];
    stress[4 * p] = s.xx;
    stress[4 * p + 1] = s.zz;
    stress[4 * p + 2] = s.xz;
    stress[4 * p + 3] = s.yy;
    plastic_strain[p] = points.eps_p[p];
    opening[p] = points.opening[p];
    volume[p] = points.volume(p);
    mass[p] = points.mass[p];
    pressure[p] = -s.trace() / 3.0;
    material[p] = points.material[p];
    id[p] = points.id[p];
    flowing[p] = points.v[p].norm() > flowing_speed ? 1 : 0;
  }
  const auto provenance = as_vtk_provenance(provenance_);
  const int index = state_->n_frames;
  const std::string points_file = "frames/" + frame_name("points", index) + ".vtp";
  write_points_vtp(folder_ / points_file, positions,
                   {vector_xz_field("velocity", velocity), vector_xz_field("displacement", displacement),
                    plane_strain_tensor_field("effective_stress", stress), scalar_field("plastic_strain", plastic_strain),
                    scalar_field("opening", opening), scalar_field("volume", volume), scalar_field("mass", mass),
                    scalar_field("mean_pressure", pressure)},
                   {{"id", id}, {"material", material}, {"flowing", flowing}}, provenance);

  const auto& grid = simulation.grid();
  const auto& geometry = grid.geometry;
  const std::size_t n_nodes = grid.mass.size();
  std::vector<double> node_velocity(2 * n_nodes);
  for (std::size_t i = 0; i < n_nodes; ++i) {
    node_velocity[2 * i] = grid.velocity[i].x();
    node_velocity[2 * i + 1] = grid.velocity[i].y();
  }
  NodeGrid node_grid;
  node_grid.origin_x = geometry.origin.x() - core::GridGeometry::ghost * geometry.cell_size;
  node_grid.origin_z = geometry.origin.y() - core::GridGeometry::ghost * geometry.cell_size;
  node_grid.spacing = geometry.cell_size;
  node_grid.n_nodes_x = geometry.n_nodes_x();
  node_grid.n_nodes_z = geometry.n_nodes_z();
  const std::string grid_file = "frames/" + frame_name("grid", index) + ".vti";
  // The nodal mass as the walls leave it: near a wall it includes the mirror image of the material
  // (docs/theory.md, "Walls and base"), hence the name.
  write_grid_vti(folder_ / grid_file, node_grid,
                 {scalar_field("mass_with_wall_images", std::vector<double>(grid.mass.begin(), grid.mass.end())), vector_xz_field("velocity", node_velocity)},
                 {}, provenance);

  const double time = simulation.time();
  state_->series.add(time, points_file, 0);
  state_->series.add(time, grid_file, 1);
  ++state_->n_frames;
}

void RunOutputs::write_timeseries(const metrics::Recorder& recorder) {
  const std::vector<std::string> columns = {
      "time_s", "step", "time_step_s", "front_m", "front_mass99_m", "farthest_point_m", "max_speed_m_s",
      "kinetic_J_m", "potential_J_m", "elastic_J_m", "plastic_dissipation_J_m", "contact_dissipation_J_m",
      "transfer_dissipation_J_m", "gravity_work_J_m", "energy_residual_J_m", "static_area_m2", "flowing_area_m2", "total_volume_m2",
      "grid_mass_error"};
  std::vector<std::vector<double>> rows;
  rows.reserve(recorder.samples().size());
  for (const auto& s : recorder.samples()) {
    const auto& e = s.energies;
    rows.push_back({s.time, static_cast<double>(s.step), s.time_step, s.fronts.front, s.fronts.mass99,
                    s.fronts.farthest, s.max_speed, e.kinetic, e.potential, e.elastic, e.plastic_dissipation,
                    e.contact_dissipation, e.transfer_dissipation, e.gravity_work, e.residual, s.static_area, s.flowing_area, s.total_volume,
                    s.grid_mass_error});
  }
  write_csv_atomically(folder_ / "timeseries.csv", columns, rows);
}

void RunOutputs::write_metrics(const metrics::Summary& s, const core::RelaxationReport& relaxation, const RunCost& cost,
                               const RunCost& session, const core::Simulation& simulation) {
  const auto& scene = simulation.scene();
  const double g = scene.gravity.norm();
  JsonObject normalised;
  normalised.set("delta_L_over_L_ini", s.delta_L / s.L_ini)
      .set("H_fin_over_L_ini", s.H_fin / s.L_ini)
      .set("t_fin_over_sqrt_L_ini_over_g", s.flow_duration() / std::sqrt(s.L_ini / g))
      .set("t_fin_over_t_c", s.flow_duration() / s.t_c);
  JsonObject energy;
  energy.set("gravity_work_J_m", s.gravity_work)
      .set("max_abs_residual_J_m", s.max_energy_residual)
      .set("max_abs_residual_over_gravity_work", s.gravity_work > 0.0 ? s.max_energy_residual / s.gravity_work : NAN);
  JsonObject initial;
  initial.set("relaxation_steps", relaxation.n_steps)
      .set("out_of_balance", relaxation.out_of_balance)
      .set("tolerance", relaxation.tolerance)
      .set("converged", relaxation.converged);
  JsonObject provenance;
  provenance.set("runout_version", provenance_.version)
      .set("git_revision", provenance_.git_revision)
      .set("config_hash", provenance_.config_hash)
      .set("date_utc", provenance_.date_utc)
      .set("site_file", provenance_.site_file)
      .set("command_line", provenance_.command_line);
  if (!provenance_.resumed_from.empty()) provenance.set("resumed_from", provenance_.resumed_from);
  // The explicit step's own cost (this session: since release, or since the resume).
  const core::PhaseTimes& phases = simulation.phase_times();
  const double step_time = phases.total();
  JsonObject phase_seconds;
  phase_seconds.set("bins_and_reordering", phases.bins)
      .set("points_to_grid", phases.to_grid)
      .set("grid_and_walls", phases.grid)
      .set("grid_to_points", phases.to_points)
      .set("stress_update", phases.stress)
      .set("guards_and_commit", phases.checks);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  JsonObject performance;
  performance.set("threads", simulation.threads())
      .set("steps", phases.steps)
      .set("step_wall_time_s", step_time)
      .set("point_updates_per_s",
           step_time > 0.0 ? static_cast<double>(phases.steps) * static_cast<double>(simulation.points().size()) / step_time
                           : 0.0)
      .set("phase_seconds", phase_seconds)
      .set("table_writes", state_->table_writes)
      .set("peak_rss_bytes", static_cast<double>(usage.ru_maxrss) * 1024.0);
  JsonObject root;
  root.set("site", scene.config.name)
      .set("aspect_ratio", s.aspect_ratio)
      .set("L_ini_m", s.L_ini)
      .set("H_ini_m", s.H_ini)
      .set("L_fin_m", s.L_fin)
      .set("delta_L_m", s.delta_L)
      .set("H_fin_m", s.H_fin)
      .set("H_fin_back_wall_m", s.H_fin_back_wall)
      .set("H_fin_from_volume_m", s.H_fin_from_volume)
      .set("t_fin_s", s.t_fin)
      .set("flow_duration_s", s.flow_duration())
      .set("t_c_s", s.t_c)
      .set("normalised", normalised)
      .set("front_mass99_m", s.front_mass99)
      .set("L_fin_at_half_threshold_m", s.L_fin_half_threshold)
      .set("L_fin_at_double_threshold_m", s.L_fin_double_threshold)
      .set("fahrboeschung_deg", s.fahrboeschung_deg)
      .set("fahrboeschung_drop_m", s.fahrboeschung_drop)
      .set("fahrboeschung_reach_m", s.fahrboeschung_reach)
      .set("farthest_point_m", s.farthest_point)
      .set("domain_end_m", s.domain_end)
      .set("reached_domain_end", s.reached_domain_end())
      .set("time_reached_domain_end_s", s.time_reached_domain_end)
      .set("mass_relative_change", s.mass_relative_change)
      .set("volume_relative_change", s.volume_relative_change)
      .set("deposit_area_relative_change", s.deposit_area_relative_change)
      .set("max_grid_mass_error", s.max_grid_mass_error)
      .set("energy", energy)
      .set("initial_state", initial)
      .set("n_points", s.n_points)
      .set("n_points_seeded", s.n_points - s.n_points_split)
      .set("n_points_split", s.n_points_split)
      .set("n_cells", s.n_cells)
      .set("n_steps", s.n_steps)
      .set("cell_size_m", scene.grid.cell_size)
      .set("end_time_s", simulation.time())
      .set("stop_reason", s.stop_reason)
      .set("wall_time_s", cost.wall_s)
      .set("cpu_time_s", cost.cpu_s)
      .set("sessions", cost.sessions)
      .set("wall_time_this_session_s", session.wall_s)
      .set("cpu_time_this_session_s", session.cpu_s)
      .set("performance", performance)
      .set("provenance", provenance);
  write_json_atomically(folder_ / "metrics.json", root);
}

void RunOutputs::write_summary_figure(const core::Simulation& simulation, const metrics::Recorder& recorder,
                                      const metrics::Summary& summary) {
  const auto& scene = simulation.scene();
  const auto& points = simulation.points();
  SummaryFigure figure;
  figure.title = "runout: " + scene.config.name;
  for (const auto& point : scene.terrain.points) {
    figure.terrain_xz.push_back(point.x());
    figure.terrain_xz.push_back(point.y());
  }
  for (std::size_t p = 0; p < points.size(); ++p) {
    figure.initial_points.xz.push_back(points.x_start[p].x());
    figure.initial_points.xz.push_back(points.x_start[p].y());
    figure.initial_points.material.push_back(points.material[p]);
    figure.final_points.xz.push_back(points.x[p].x());
    figure.final_points.xz.push_back(points.x[p].y());
    figure.final_points.material.push_back(points.material[p]);
  }
  for (const auto& material : scene.materials) figure.material_names.push_back(material.name);
  for (const auto& sample : recorder.samples()) {
    figure.front_time.push_back(sample.time);
    figure.front_position.push_back(sample.fronts.front);
  }
  figure.point_spacing = scene.grid.cell_size / scene.grid.points_per_cell;
  char line[160];
  std::snprintf(line, sizeof line, "a = %.3g (H_ini %.3g m, L_ini %.3g m)", summary.aspect_ratio, summary.H_ini,
                summary.L_ini);
  figure.text_lines.emplace_back(line);
  std::snprintf(line, sizeof line, "runout delta_L = %.3f m (delta_L/L_ini = %.3g)", summary.delta_L,
                summary.delta_L / summary.L_ini);
  figure.text_lines.emplace_back(line);
  if (summary.reached_domain_end()) {
    std::snprintf(line, sizeof line, "bounded by the domain's end (x = %.3g m, reached at t = %.3g s)",
                  summary.domain_end, summary.time_reached_domain_end);
    figure.text_lines.emplace_back(line);
  }
  std::snprintf(line, sizeof line, "H_fin = %.3f m (H_fin/L_ini = %.3g)", summary.H_fin, summary.H_fin / summary.L_ini);
  figure.text_lines.emplace_back(line);
  if (std::isfinite(summary.t_fin)) {
    if (summary.flow_start > 0.0) {
      std::snprintf(line, sizeof line, "t_fin = %.3f s, %.3f s after the gate = %.3g t_c", summary.t_fin,
                    summary.flow_duration(), summary.flow_duration() / summary.t_c);
    } else {
      std::snprintf(line, sizeof line, "t_fin = %.3f s = %.3g t_c", summary.t_fin, summary.flow_duration() / summary.t_c);
    }
  } else {
    std::snprintf(line, sizeof line, "t_fin: the front had not stopped");
  }
  figure.text_lines.emplace_back(line);
  std::snprintf(line, sizeof line, "volume change %.2f %%", 100.0 * summary.volume_relative_change);
  figure.text_lines.emplace_back(line);
  if (summary.points_in_lines()) {
    std::snprintf(line, sizeof line, "points in lines: deposit area %.3g %% short of the volume", 100.0 * summary.area_shortfall());
    figure.text_lines.emplace_back(line);
  }
  std::snprintf(line, sizeof line, "%ld points (%ld split), h = %.4g m, %ld steps", summary.n_points,
                summary.n_points_split, scene.grid.cell_size, summary.n_steps);
  figure.text_lines.emplace_back(line);
  figure.text_lines.push_back("runout " + provenance_.version + " (" + provenance_.git_revision + "), config " +
                              provenance_.config_hash);
  write_summary_png(folder_ / "summary.png", figure);
}

}  // namespace runout::io
