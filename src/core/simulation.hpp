#pragma once
// The Eulerian-Lagrangian solver: a fixed grid, material points carrying the state, one explicit
// step at a time (ARCHITECTURE.md, "The core"; docs/theory.md, "The material point method").
//
//   Simulation sim(scene);
//   sim.form_initial_state();          // K0 (or gravity) stress + damped relaxation, gate closed
//   while (sim.time() < end) sim.step();
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/boundary.hpp"
#include "core/fluidity.hpp"
#include "core/grid.hpp"
#include "core/points.hpp"
#include "core/transfer.hpp"
#include "domain/scene.hpp"

namespace runout::core {

// The run cannot go on (a non-finite value, a point leaving the grid, an inverted element).
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Energies {           // J per metre of width
  double kinetic = 0.0;
  double potential = 0.0;   // relative to the state at release
  double elastic = 0.0;     // stored elastic energy
  double internal_work = 0.0;      // cumulative stress power since release (elastic + plastic)
  double plastic_dissipation = 0.0;  // internal_work - (elastic - elastic at release)
  double contact_dissipation = 0.0;  // removed by walls and base since release
  // Kinetic energy the point-grid transfers removed since release, measured at each transfer
  // (docs/theory.md, "Energies"): points-to-grid and grid-to-points each lose a weighted variance.
  double transfer_dissipation = 0.0;
  double gravity_work = 0.0;         // = -potential
  // What no account explains: kinetic at release - (kinetic + potential + internal work + contact
  // and transfer dissipation); docs/theory.md, "Energies", derives the terms it holds.
  double residual = 0.0;
};

// Everything a run needs to continue exactly where it was (a checkpoint's content): the points,
// the clock, the energy accounts and the walls. The grid is rebuilt every step and not part of it.
struct SimulationState {
  double time = 0.0;
  long n_steps = 0;
  double max_speed = 0.0;
  double grid_mass_error = 0.0;
  double internal_work = 0.0;
  double potential_at_release = 0.0;
  double elastic_at_release = 0.0;
  double kinetic_at_release = 0.0;
  double transfer_dissipation = 0.0;
  double total_mass = 0.0;        // kg/m, summed at release in the seeding order
  double initial_volume = 0.0;    // m2, likewise
  double energy_scale = 0.0;      // J/m, the energy guard's scale at release (set_release_references), likewise
  Points points;
  std::vector<WallState> walls;
};

// Wall time spent in each phase of the explicit step since release (or since a resume), s
// (docs/performance.md); relaxation steps are not counted.
struct PhaseTimes {
  long steps = 0;
  double bins = 0.0;        // grouping the points by strip, reordering them by cell
  double to_grid = 0.0;     // points-to-grid (MUSL: both transfers)
  double grid = 0.0;        // nodal velocities, walls, contact, damping
  double to_points = 0.0;   // grid-to-points
  double stress = 0.0;      // F-bar, objective update, constitutive return, energy sums
  double checks = 0.0;      // guards and committing the new state
  double total() const { return bins + to_grid + grid + to_points + stress + checks; }
};

struct RelaxationReport {
  int n_steps = 0;
  double out_of_balance = 0.0;    // sum |unbalanced nodal force| / sum |nodal weight|
  double tolerance = 0.0;
  bool converged = false;
  bool stopped = false;           // ended by the caller's stop request (Ctrl-C), not released
};

class Simulation {
 public:
  explicit Simulation(const domain::Scene& scene);

  // `stop`, asked before every relaxation step, ends the relaxation early (report.stopped; the
  // material is then not released and step() may not follow): a Ctrl-C during a long relaxation.
  RelaxationReport form_initial_state(const std::function<bool()>& stop = {});
  // Damped quasi-static steps from the current state (simulated time does not advance) until the
  // out-of-balance force falls below `tolerance` or `max_steps` are done, or `stop` says so; gravity
  // grows linearly over the first `ramp_steps`. Used by form_initial_state() and for quasi-static
  // loading.
  RelaxationReport relax(int max_steps, double tolerance, int ramp_steps = 0, const std::function<bool()>& stop = {});
  // One explicit step; returns the time step used.
  double step();

  // Every step_interval-th step reorders the point arrays by cell, for memory locality.
  static constexpr int reorder_interval = 32;

  double time() const { return time_; }
  long n_steps() const { return n_steps_; }
  double max_speed() const { return max_speed_; }
  double time_step_estimate() const;
  // |sum of nodal masses - sum of point masses| / point mass, at the last points-to-grid transfer.
  double grid_mass_error() const { return grid_mass_error_; }
  Energies energies() const;
  const PhaseTimes& phase_times() const { return phase_times_; }
  // Threads the parallel loops use (solver.threads, else OpenMP's default).
  int threads() const { return threads_; }

  const Points& points() const { return points_; }
  const Grid& grid() const { return grid_; }
  const domain::Scene& scene() const { return scene_; }
  const std::vector<WallState>& walls() const { return boundaries_.walls(); }
  double initial_volume() const { return initial_volume_; }
  // Points split in two since release (grid.split_spacing_cells); points().size() grew as much.
  long points_split() const { return n_split_; }
  // The state after release, to checkpoint; restore() continues from it instead of
  // form_initial_state() (the scene must be the one the state came from: same points and walls).
  SimulationState state() const;
  // The same without the points (state().points stays empty), for a checkpoint written beside
  // points() instead of a copy of them (io::write_checkpoint with points).
  SimulationState state_without_points() const;
  void restore(const SimulationState& state);
  double total_mass() const { return total_mass_; }
  // The material whose law a point follows now (its own, or the weak base layer's).
  int active_material(std::size_t p) const;

  // For verification tests: points added by hand instead of seeded zones, then prepared.
  Points& mutable_points() { return points_; }
  void set_gravity(const Vec2& gravity) { gravity_ = gravity; }
  // A wall's settings, to change them between steps (tests; later, triggers): its friction, its
  // speed along the inward normal (negative: away from the material). Throws for an unknown name.
  domain::Wall& wall(const std::string& name);

  // The phases of one explicit step, in the order step() runs them; public for the benchmarks
  // (tests/benchmark), which time each alone. They do not move the clock.
  // Sums over the new state for the energy guard (J per metre).
  struct StepSums {
    double internal_work = 0.0;
    double kinetic = 0.0;
    double potential = 0.0;   // relative to the release state's datum (as Energies)
    // The guards' findings: the first point whose new state is not finite, and the first whose
    // new position leaves the grid (the number of points when there is none).
    std::int64_t non_finite = 0;
    std::int64_t outside = 0;
  };
  void bin_points(long step_index);                  // reorder by cell now and then; strips
  void transfer_to_grid();                           // reset the reached nodes; points-to-grid
  void update_grid(double dt, bool relaxing, double* out_of_balance);  // walls, velocities
  TransferResult transfer_to_points(bool relaxing);                    // and MUSL's second pass
  StepSums update_stress(double dt);                 // F-bar, objective update, return mapping
  void check_and_commit(double dt, const StepSums& sums, const TransferResult& transfer);

 private:
  void seed_zones();
  void prepare_points();
  void set_release_references();
  void assign_initial_stress();
  double advance(bool relaxing, double* out_of_balance, long step_index);
  void reorder_points();
  double mass_floor() const;
  double point_kinetic_energy(const std::vector<Vec2>& v, const std::vector<Mat2>& C);
  void compute_grid_velocities(double dt, bool relaxing, double* out_of_balance);
  // The cell whose F-bar average applies at x, and the step's deformation increment at point p
  // (after update_stress has summed the cells): the stress update and the commit both take it
  // from here, so that the deformation gradient kept is the one the stress saw, bit for bit.
  int fbar_cell(const Vec2& x) const;
  Mat2 deformation_increment(std::size_t p, double dt) const;
  void check_new_state(double dt, const StepSums& sums) const;
  void solve_fluidity();  // this step's fluidity_correction_ (update_stress, where fluidity_ is held)
  void commit_new_state(double dt);
  void split_points();
  void mark_release();
  double potential_of(const Vec2& x, double mass) const { return -mass * gravity_.dot(x); }

  domain::Scene scene_;
  Grid grid_;
  Points points_;
  Boundaries boundaries_;
  Kernels kernels_;
  Workspace work_;
  Vec2 gravity_;
  bool apic_ = true;
  double flip_ = 0.0;            // solver.flip_fraction, after release
  bool usl_ = true;
  bool fbar_ = true;
  double cfl_ = 0.3;
  double split_spacing_ = 0.0;   // grid.split_spacing_cells in m; 0 = points never split
  long n_split_ = 0;             // points split since release
  double wave_speed_ = 0.0;      // largest p-wave speed of the materials, m/s
  double time_ = 0.0;
  long n_steps_ = 0;
  double max_speed_ = 0.0;
  double grid_mass_error_ = 0.0;
  double total_mass_ = 0.0;
  double initial_volume_ = 0.0;
  double internal_work_ = 0.0;
  double potential_at_release_ = 0.0;
  double elastic_at_release_ = 0.0;
  double kinetic_at_release_ = 0.0;
  double transfer_dissipation_ = 0.0;
  // This step's transfer loss, added to transfer_dissipation_ once the step commits; and the
  // nodal masses of the material alone (before the walls' images), which weigh grid-to-points,
  // over the nodes of reset_box_ in for_each_node's order.
  double step_transfer_loss_ = 0.0;
  std::vector<double> material_node_mass_;
  // With FLIP: the material's own nodal velocities as points-to-grid left them, before the walls'
  // images and the force (p_i / m_i; zero at or below the mass floor), node-indexed over the grid
  // and written over reset_box_: FLIP's old nodal field (transfer.hpp).
  GridArray<Vec2> flip_old_velocity_;
  std::vector<WallState> walls_before_step_;  // step()'s copy, put back when a guard stops the step
  double energy_scale_ = 0.0;    // total energy at release with potential above the grid's base
  double time_step_at_release_ = 0.0;
  bool recording_ = false;       // after release: energies and wall forces are accounted
  NodeBox reset_box_;            // the nodes the last step wrote (the next reset clears them)
  PhaseTimes phase_times_;
  int threads_ = 1;
  // The nonlocal fluidity's field, where a material flows by it (none otherwise: no solve), and
  // this step's samples and corrections, by point.
  std::optional<FluidityField> fluidity_;
  std::vector<FluiditySample> fluidity_samples_;
  std::vector<double> fluidity_correction_;
};

}  // namespace runout::core
