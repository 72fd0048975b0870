#pragma once
// What a run reports over time and at its end (ARCHITECTURE.md, "What a run reports").
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/simulation.hpp"
#include "metrics/deposit.hpp"

namespace runout::metrics {

struct Sample {
  double time = 0.0;         // s
  long step = 0;
  double time_step = 0.0;    // s
  Fronts fronts;
  double max_speed = 0.0;    // m/s
  core::Energies energies;
  double static_area = 0.0;  // m2, points slower than the flowing threshold
  double flowing_area = 0.0; // m2
  double total_volume = 0.0; // m2, sum of point volumes (per metre of width)
  double grid_mass_error = 0.0;
};

// Final numbers (metrics.json), SI units; normalised forms as in C2009 Table 1.
struct Summary {
  double aspect_ratio = 0.0;
  double H_ini = 0.0, L_ini = 0.0;      // m
  double L_fin = 0.0, delta_L = 0.0;    // m
  // Final heights of the deposit's surface above the base (the tops of the points; docs/theory.md,
  // "What a run reports"): largest, and in the first cell at the back wall, m.
  double H_fin = 0.0;
  double H_fin_back_wall = 0.0;
  // The largest final thickness from the points' volumes (area in a cell-wide bin / its width), m:
  // it counts any numerical volume gain (volume_relative_change) and aliases between bins.
  double H_fin_from_volume = 0.0;
  double t_fin = 0.0;                   // s, NaN when the front had not stopped by the end
  double flow_start = 0.0;              // s, the gate's removal (walls.gate_removal_time_s)
  double flow_duration() const { return t_fin - flow_start; }  // s: what C2009's t_fin measures
  double t_c = 0.0;                     // s, sqrt(H_ini / g)
  double front_mass99 = 0.0, farthest_point = 0.0;  // m
  // The final front at half and at twice metrics.front_threshold, m: how much L_fin hangs on the
  // threshold (a thin tip near it flickers in and out of the front).
  double L_fin_half_threshold = 0.0, L_fin_double_threshold = 0.0;
  // Fahrboeschung (travel angle; ARCHITECTURE.md, "What a run reports"): atan(drop / reach) from
  // the top of the source (the highest material at release, its rearmost point) to the deposit's
  // distal end (the front at L_fin, on the base), deg; NaN when the reach is not positive.
  double fahrboeschung_deg = 0.0;
  double fahrboeschung_drop = 0.0, fahrboeschung_reach = 0.0;  // m
  // The far end of the domain in x (the grid's edge: the step collapse's end wall), m, and the first
  // sample time at which a point's edge came within one cell of it (the end then acts on the flow,
  // which it stops: L_fin and delta_L are the domain's, not the flow's), s; NaN when none did.
  double domain_end = 0.0;
  double time_reached_domain_end = std::numeric_limits<double>::quiet_NaN();
  bool reached_domain_end() const { return std::isfinite(time_reached_domain_end); }
  double mass_relative_change = 0.0;
  double volume_relative_change = 0.0;  // sum of point volumes against the initial
  double deposit_area_relative_change = 0.0;  // area under the final surface against the initial
  // The deposit's area short of the points' volume, as a fraction of the initial volume. Where the
  // points tile the deposit its surface encloses their volume and a little more (0.4-2.2 % more
  // in the validation study's Table-1 rows with 3 x 3 points up to a = 5); where a flow stretched
  // the material several-fold the points lie in lines with empty cells between them and the
  // surface encloses less (docs/validation_history.md, "Points in lines": 6 % less at a = 4, 26 % less at
  // a = 20 with 2 x 2 points).
  double area_shortfall() const { return volume_relative_change - deposit_area_relative_change; }
  static constexpr double points_in_lines_shortfall = 0.05;
  bool points_in_lines() const { return area_shortfall() > points_in_lines_shortfall; }
  double max_energy_residual = 0.0;     // J/m, largest |residual| over the run
  double gravity_work = 0.0;            // J/m at the end
  double max_grid_mass_error = 0.0;
  long n_points = 0, n_cells = 0, n_steps = 0;   // n_points at the end: seeded and split
  long n_points_split = 0;                        // points split in two since release
  std::string stop_reason;
};

class Recorder {
 public:
  Recorder(const core::Simulation& simulation);

  void sample(const core::Simulation& simulation, double time_step);
  // The samples and the initial sums of a run resumed from its checkpoint, so that the time series,
  // the arrest test and the relative changes go on as if the run had never stopped (the sums are
  // restored, not recomputed: summed over the points in another order they could differ in the
  // last bit).
  void restore(std::vector<Sample> samples, double initial_mass, double initial_volume, const Vec2& source_top) {
    samples_ = std::move(samples);
    initial_mass_ = initial_mass;
    initial_volume_ = initial_volume;
    source_top_ = source_top;
  }
  double initial_mass() const { return initial_mass_; }      // kg/m, at release
  double initial_volume() const { return initial_volume_; }  // m2, sum of the points' initial areas
  // The top of the source at release, where the Fahrboeschung is measured from (Summary), m: x its
  // rearmost edge, z its highest top edge. Taken when the Recorder is made, at release, before any
  // point splits (a split point's halves share its release position with half its area each).
  const Vec2& source_top() const { return source_top_; }
  // The run may stop: the front has arrested (still for the arrest window) and every point has
  // been slower than the stop speed for the stop window (ARCHITECTURE.md, "Front and stop").
  bool arrested() const;
  Summary summary(const core::Simulation& simulation, const std::string& stop_reason) const;
  DepositProfile profile(const core::Simulation& simulation) const;

  // Points faster than this count as flowing (metrics.flowing_speed sqrt(g H_ini)), m/s.
  double flowing_speed() const { return settings_.flowing_speed * std::sqrt(gravity_ * H_ini_); }
  const std::vector<Sample>& samples() const { return samples_; }
  double t_c() const { return t_c_; }

 private:
  double arrest_time() const;
  config::MetricsConfig settings_;
  double H_ini_ = 0.0, L_ini_ = 0.0, gravity_ = 9.81, t_c_ = 0.0;
  double flow_start_ = 0.0;  // s, the gate's removal: the arrest is sought from then on (walls.gate_removal_time_s)
  double x_min_ = 0.0, bin_width_ = 0.0;
  int n_bins_ = 0;
  double z_base_ = 0.0;
  double initial_mass_ = 0.0;
  double initial_volume_ = 0.0;
  Vec2 source_top_ = Vec2::Zero();
  std::vector<Sample> samples_;
};

}  // namespace runout::metrics
