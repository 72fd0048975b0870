#include "metrics/recorder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace runout::metrics {

Recorder::Recorder(const core::Simulation& simulation) {
  const auto& scene = simulation.scene();
  settings_ = scene.config.metrics;
  flow_start_ = scene.config.walls.gate_removal_time;
  H_ini_ = scene.height_initial;
  L_ini_ = scene.length_initial;
  gravity_ = scene.gravity.norm();
  t_c_ = std::sqrt(H_ini_ / gravity_);
  const auto& geometry = simulation.grid().geometry;
  x_min_ = geometry.origin.x();
  bin_width_ = geometry.cell_size;
  n_bins_ = geometry.n_cells_x;
  z_base_ = geometry.origin.y();
  const auto& points = simulation.points();
  for (std::size_t p = 0; p < points.size(); ++p) {
    initial_mass_ += points.mass[p];
    initial_volume_ += points.volume0[p];
  }
  // The source's top: the highest top edge of the material at release, and of the points within a
  // tenth of a bin of that height the rearmost edge (the flow runs towards +x): for the step
  // collapse the column's top at the back wall, (0, H_ini) to the relaxation's settling.
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t p = 0; p < points.size(); ++p) top = std::max(top, points.x[p].y() + half_side(points.volume0[p]));
  double rear = std::numeric_limits<double>::infinity();
  for (std::size_t p = 0; p < points.size(); ++p) {
    const double half = half_side(points.volume0[p]);
    if (points.x[p].y() + half >= top - 0.1 * bin_width_) rear = std::min(rear, points.x[p].x() - half);
  }
  source_top_ = Vec2(rear, top);
}

DepositProfile Recorder::profile(const core::Simulation& simulation) const {
  return deposit_profile(simulation.points(), x_min_, bin_width_, n_bins_, z_base_);
}

void Recorder::sample(const core::Simulation& simulation, double time_step) {
  const auto& points = simulation.points();
  Sample s;
  s.time = simulation.time();
  s.step = simulation.n_steps();
  s.time_step = time_step;
  s.fronts = fronts(points, profile(simulation), settings_.front_threshold * H_ini_);
  s.max_speed = simulation.max_speed();
  s.energies = simulation.energies();
  const double flowing = flowing_speed();
  for (std::size_t p = 0; p < points.size(); ++p) {
    const double volume = points.volume(p);
    s.total_volume += volume;
    (points.v[p].norm() > flowing ? s.flowing_area : s.static_area) += volume;
  }
  s.grid_mass_error = simulation.grid_mass_error();
  samples_.push_back(s);
}

double Recorder::arrest_time() const {
  std::vector<double> times, front;
  times.reserve(samples_.size());
  front.reserve(samples_.size());
  for (const auto& s : samples_) {
    if (s.time < flow_start_) continue;  // held by the gate: still, but not yet released
    times.push_back(s.time);
    front.push_back(s.fronts.front);
  }
  return metrics::arrest_time(times, front, settings_.arrest_advance * L_ini_, settings_.arrest_window * t_c_);
}

bool Recorder::arrested() const {
  if (samples_.empty()) return false;
  const double t_fin = arrest_time();
  if (!std::isfinite(t_fin)) return false;
  const double now = samples_.back().time;
  const double window = settings_.stop_window * t_c_;
  if (now - t_fin < window) return false;
  const double stop_speed = settings_.stop_speed * std::sqrt(gravity_ * H_ini_);
  for (auto s = samples_.rbegin(); s != samples_.rend() && now - s->time <= window; ++s) {
    if (s->max_speed >= stop_speed) return false;
  }
  return true;
}

Summary Recorder::summary(const core::Simulation& simulation, const std::string& stop_reason) const {
  Summary out;
  const auto& points = simulation.points();
  const DepositProfile final_profile = profile(simulation);
  const Fronts final_fronts = fronts(points, final_profile, settings_.front_threshold * H_ini_);
  out.H_ini = H_ini_;
  out.L_ini = L_ini_;
  out.aspect_ratio = H_ini_ / L_ini_;
  out.L_fin = final_fronts.front;
  out.delta_L = out.L_fin - L_ini_;
  out.H_fin = *std::max_element(final_profile.surface.begin(), final_profile.surface.end());
  out.H_fin_back_wall = final_profile.surface.front();
  out.H_fin_from_volume = *std::max_element(final_profile.thickness.begin(), final_profile.thickness.end());
  out.t_fin = arrest_time();
  out.flow_start = flow_start_;
  out.t_c = t_c_;
  out.front_mass99 = final_fronts.mass99;
  out.farthest_point = final_fronts.farthest;
  out.L_fin_half_threshold = fronts(points, final_profile, 0.5 * settings_.front_threshold * H_ini_).front;
  out.L_fin_double_threshold = fronts(points, final_profile, 2.0 * settings_.front_threshold * H_ini_).front;
  out.fahrboeschung_drop = source_top_.y() - z_base_;
  out.fahrboeschung_reach = out.L_fin - source_top_.x();
  out.fahrboeschung_deg = out.fahrboeschung_reach > 0.0
                              ? std::atan2(out.fahrboeschung_drop, out.fahrboeschung_reach) * 180.0 / std::numbers::pi
                              : std::numeric_limits<double>::quiet_NaN();
  out.domain_end = x_min_ + n_bins_ * bin_width_;
  for (const auto& s : samples_) {
    if (s.fronts.farthest >= out.domain_end - bin_width_) {
      out.time_reached_domain_end = s.time;
      break;
    }
  }
  double mass = 0.0, volume = 0.0;
  for (std::size_t p = 0; p < points.size(); ++p) {
    mass += points.mass[p];
    volume += points.volume(p);
  }
  out.mass_relative_change = (mass - initial_mass_) / initial_mass_;
  out.volume_relative_change = (volume - initial_volume_) / initial_volume_;
  double area_under_surface = 0.0;
  for (double surface : final_profile.surface) area_under_surface += surface * final_profile.bin_width;
  out.deposit_area_relative_change = (area_under_surface - initial_volume_) / initial_volume_;
  for (const auto& s : samples_) {
    out.max_energy_residual = std::max(out.max_energy_residual, std::abs(s.energies.residual));
    out.max_grid_mass_error = std::max(out.max_grid_mass_error, s.grid_mass_error);
  }
  out.gravity_work = simulation.energies().gravity_work;
  out.n_points = static_cast<long>(points.size());
  out.n_points_split = simulation.points_split();
  out.n_cells = simulation.grid().geometry.n_cells();
  out.n_steps = simulation.n_steps();
  out.stop_reason = stop_reason;
  return out;
}

}  // namespace runout::metrics
