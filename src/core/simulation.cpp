#include "core/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/kinematics.hpp"
#include "geometry/seeding.hpp"

namespace runout::core {
namespace {

GridGeometry grid_geometry(const domain::GridSpec& spec) {
  GridGeometry geometry;
  geometry.origin = spec.origin;
  geometry.cell_size = spec.cell_size;
  geometry.n_cells_x = spec.n_cells_x;
  geometry.n_cells_z = spec.n_cells_z;
  return geometry;
}

// Length of the vertical line through x that lies inside the polygon above height z.
double vertical_extent_above(const geometry::Polygon& polygon, double x, double z) {
  std::vector<double> crossings;
  const auto& vertices = polygon.vertices;
  for (std::size_t k = 0; k < vertices.size(); ++k) {
    const Vec2& a = vertices[k];
    const Vec2& b = vertices[(k + 1) % vertices.size()];
    // Half-open rule so that a vertex on the line counts once.
    if ((a.x() <= x && x < b.x()) || (b.x() <= x && x < a.x())) {
      const double t = (x - a.x()) / (b.x() - a.x());
      crossings.push_back(a.y() + t * (b.y() - a.y()));
    }
  }
  std::sort(crossings.begin(), crossings.end());
  double extent = 0.0;
  for (std::size_t k = 0; k + 1 < crossings.size(); k += 2) {
    extent += std::max(0.0, crossings[k + 1] - std::max(crossings[k], z));
  }
  return extent;
}

std::string describe_point(const Points& points, std::size_t p, const std::vector<domain::Material>& materials) {
  std::ostringstream text;
  text << "point " << p << " (material '" << materials[points.material[p]].name << "', at x = " << points.x[p].x()
       << " m, z = " << points.x[p].y() << " m)";
  return text.str();
}

}  // namespace

Simulation::Simulation(const domain::Scene& scene)
    : scene_(scene),
      grid_(grid_geometry(scene.grid)),
      boundaries_(scene.walls, grid_.geometry),
      kernels_(make_kernels(scene.grid.shape)),
      gravity_(scene.gravity) {
  const auto& solver = scene.config.solver;
  apic_ = solver.transfer == config::VelocityTransfer::apic;
  usl_ = solver.scheme == config::TransferScheme::usl;
  fbar_ = solver.fbar;
  cfl_ = solver.cfl;
  for (const auto& material : scene_.materials) {
    wave_speed_ = std::max(wave_speed_, std::sqrt(p_wave_modulus(material.model) / material.density));
  }
  seed_zones();
}

void Simulation::seed_zones() {
  const double spacing = scene_.grid.cell_size / scene_.grid.points_per_cell;
  const auto method = scene_.grid.seeding == config::Seeding::gmsh ? geometry::SeedMethod::gmsh_quads
                                                                   : geometry::SeedMethod::lattice;
  for (std::size_t zone_id = 0; zone_id < scene_.zones.size(); ++zone_id) {
    const auto& zone = scene_.zones[zone_id];
    const auto& material = scene_.materials[zone.material];
    for (const auto& seed : geometry::seed_polygon(zone.polygon, spacing, method)) {
      points_.add(seed.position, seed.area, material.density, zone.material, static_cast<int>(zone_id));
    }
  }
}

int Simulation::active_material(std::size_t p) const {
  const int own = points_.material[p];
  const auto& weak = scene_.weak_layer;
  if (weak.active && points_.x[p].y() < weak.top) return weak.weakened_of[own];
  return own;
}

// K0: sigma_zz from the overburden of every zone above the point, sigma_xx = sigma_yy = K0 sigma_zz
// (ARCHITECTURE.md, "Initial state"); or nothing, when gravity is switched on instead.
void Simulation::assign_initial_stress() {
  const double g = gravity_.norm();
  for (std::size_t p = 0; p < points_.size(); ++p) {
    points_.sigma[p] = Sym3{};
    if (scene_.config.initial.method != config::InitialStress::k0) continue;
    double overburden = 0.0;
    for (const auto& zone : scene_.zones) {
      overburden += scene_.materials[zone.material].density * g *
                    vertical_extent_above(zone.polygon, points_.x[p].x(), points_.x[p].y());
    }
    const double k0 = scene_.materials[points_.material[p]].k0;
    points_.sigma[p] = Sym3{-k0 * overburden, -overburden, 0.0, -k0 * overburden};
  }
}

double Simulation::time_step_estimate() const {
  // CFL on the p-wave speed plus the point speed (ARCHITECTURE.md, "Time step"), unless a step is
  // forced for debugging (solver.debug_time_step_s).
  if (scene_.config.solver.debug_time_step > 0.0) return scene_.config.solver.debug_time_step;
  return cfl_ * grid_.geometry.cell_size / (wave_speed_ + max_speed_);
}

double Simulation::mass_floor() const {
  // A node with less mass than this carries no meaningful velocity (round-off of far stencil tails).
  return 1e-12 * total_mass_ / std::max<std::size_t>(1, points_.size());
}

void Simulation::compute_grid_velocities(double dt, bool relaxing, double* out_of_balance) {
  const std::size_t n = grid_.mass.size();
  const double floor = mass_floor();
  std::vector<Vec2>& v = grid_.velocity;
  for (std::size_t i = 0; i < n; ++i) {
    const double m = grid_.mass[i];
    v[i] = m > floor ? Vec2((grid_.momentum[i] + dt * grid_.force[i]) / m) : Vec2::Zero();
  }
  boundaries_.apply_wall_velocities(grid_, dt, recording_);
  if (!relaxing) return;
  // Relaxation: the unbalanced force is the undamped force as the walls leave it; local (Cundall)
  // damping then opposes the motion by a fraction of it, component by component.
  const double alpha = scene_.config.initial.damping;
  double unbalanced = 0.0;
  double weight = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double m = grid_.mass[i];
    if (m <= floor) continue;
    const Vec2 v_old = grid_.momentum[i] / m;
    const Vec2 force = m * (v[i] - v_old) / dt;
    unbalanced += force.norm();
    weight += m * gravity_.norm();
    Vec2 damped = force;
    for (int c = 0; c < 2; ++c) {
      if (v_old[c] != 0.0) damped[c] -= alpha * std::abs(force[c]) * (v_old[c] > 0.0 ? 1.0 : -1.0);
    }
    v[i] = v_old + dt * damped / m;
  }
  boundaries_.impose_wall_motion(grid_);
  if (out_of_balance) *out_of_balance = weight > 0.0 ? unbalanced / weight : 0.0;
}

// The objective stress update of C2009 eqs. 6-9 at every point, with F-bar.
void Simulation::update_stress(double dt) {
  auto& L = work_.velocity_gradient;
  const auto& geometry = grid_.geometry;
  const auto cell_index = [&](const Vec2& x) {
    const int cell = geometry.cell_of(x);
    return std::clamp(cell, 0, geometry.n_cells() - 1);
  };
  if (fbar_) {
    std::fill(work_.cell_volume.begin(), work_.cell_volume.end(), 0.0);
    std::fill(work_.cell_volume_change.begin(), work_.cell_volume_change.end(), 0.0);
    for (std::size_t p = 0; p < points_.size(); ++p) {
      const Mat2 dF = Mat2::Identity() + dt * L[p];
      const int cell = cell_index(points_.x[p]);
      const double volume = points_.volume(p);
      work_.cell_volume[cell] += volume;
      work_.cell_volume_change[cell] += volume * dF.determinant();
    }
  }
  double work = 0.0;
  for (std::size_t p = 0; p < points_.size(); ++p) {
    Mat2 dF = Mat2::Identity() + dt * L[p];
    if (fbar_) {
      const int cell = cell_index(points_.x[p]);
      dF = fbar(dF, work_.cell_volume_change[cell] / work_.cell_volume[cell]);
    }
    if (!(dF.determinant() > 0.0)) {
      throw SimulationError("the deformation of " + describe_point(points_, p, scene_.materials) +
                            " inverted in one step at t = " + std::to_string(time_) +
                            " s: the time step is too large for the velocities (lower solver.cfl)");
    }
    const ObjectiveIncrement increment = objective_increment(dF);
    const MaterialState rotated{rotate(points_.sigma[p], increment.rotation), points_.eps_p[p]};
    const auto& model = scene_.materials[active_material(p)].model;
    const MaterialState updated = update(model, rotated, increment.d_eps);
    points_.F[p] = dF * points_.F[p];
    work += points_.volume(p) * 0.5 * contract(rotated.sigma + updated.sigma, increment.d_eps);
    points_.sigma[p] = updated.sigma;
    points_.eps_p[p] = updated.eps_p;
  }
  if (recording_) internal_work_ += work;
}

void Simulation::check_points() const {
  const auto& geometry = grid_.geometry;
  for (std::size_t p = 0; p < points_.size(); ++p) {
    const Vec2& x = work_.x_next[p];
    if (!std::isfinite(x.x()) || !std::isfinite(x.y())) {
      throw SimulationError("non-finite position of " + describe_point(points_, p, scene_.materials) +
                            " at t = " + std::to_string(time_) + " s");
    }
    if (!geometry.inside(x)) {
      std::ostringstream text;
      text << describe_point(points_, p, scene_.materials) << " would leave the grid at t = " << time_
           << " s (moving to x = " << x.x() << ", z = " << x.y()
           << "): enlarge the domain (step.domain_length_m) or check the walls";
      throw SimulationError(text.str());
    }
  }
}

double Simulation::step() {
  if (!recording_) throw std::logic_error("Simulation::step() before form_initial_state()");
  boundaries_.update_active(time_);
  const double dt = advance(false, nullptr);
  time_ += dt;
  ++n_steps_;
  return dt;
}

// One explicit step (docs/theory.md, "One explicit step"); relaxation adds local damping and
// always uses USL, its state being quasi-static.
double Simulation::advance(bool relaxing, double* out_of_balance) {
  const double dt = time_step_estimate();
  kernels_.points_to_grid(points_, gravity_, apic_, grid_);
  double grid_mass = 0.0;
  for (double m : grid_.mass) grid_mass += m;
  grid_mass_error_ = std::abs(grid_mass - total_mass_) / total_mass_;
  boundaries_.fold(grid_, dt);
  compute_grid_velocities(dt, relaxing, out_of_balance);

  const bool usl = usl_ || relaxing;
  const TransferResult transfer = kernels_.grid_to_points(grid_, dt, apic_, usl, points_, work_);
  if (!usl) {
    // MUSL: the strain rate comes from the grid velocities of the updated point momenta.
    kernels_.momentum_to_grid(points_, apic_, grid_);
    boundaries_.fold_momentum(grid_);
    const double floor = mass_floor();
    for (std::size_t i = 0; i < grid_.mass.size(); ++i) {
      grid_.velocity[i] = grid_.mass[i] > floor ? Vec2(grid_.momentum[i] / grid_.mass[i]) : Vec2::Zero();
    }
    kernels_.velocity_gradient(grid_, points_, work_);
  }
  update_stress(dt);
  check_points();
  std::swap(points_.x, work_.x_next);
  max_speed_ = transfer.max_speed;
  if (!std::isfinite(max_speed_)) {
    throw SimulationError("non-finite velocity at t = " + std::to_string(time_) + " s");
  }
  return dt;
}

RelaxationReport Simulation::form_initial_state() {
  total_mass_ = 0.0;
  initial_volume_ = 0.0;
  for (std::size_t p = 0; p < points_.size(); ++p) {
    total_mass_ += points_.mass[p];
    initial_volume_ += points_.volume0[p];
  }
  work_.resize(points_.size(), grid_.geometry.n_cells());
  assign_initial_stress();
  const auto& initial = scene_.config.initial;
  // With the gravity method, gravity is applied in increments over the first quarter of the
  // allowed steps (C2009 para. 24); K0 starts from (near) equilibrium at full gravity.
  const int ramp_steps =
      initial.method == config::InitialStress::gravity ? std::max(1, initial.relaxation_max_steps / 4) : 0;
  const RelaxationReport report = relax(initial.relaxation_max_steps, initial.relaxation_tolerance, ramp_steps);
  mark_release();
  return report;
}

RelaxationReport Simulation::relax(int max_steps, double tolerance, int ramp_steps) {
  RelaxationReport report;
  report.tolerance = tolerance;
  const bool was_recording = recording_;
  recording_ = false;
  const Vec2 full_gravity = gravity_;
  for (report.n_steps = 0; report.n_steps < max_steps; ++report.n_steps) {
    if (ramp_steps > 0) gravity_ = full_gravity * std::min(1.0, (report.n_steps + 1.0) / ramp_steps);
    advance(true, &report.out_of_balance);
    const bool loaded = report.n_steps + 1 >= ramp_steps;
    if (loaded && report.out_of_balance < tolerance) {
      report.converged = true;
      ++report.n_steps;
      break;
    }
  }
  gravity_ = full_gravity;
  recording_ = was_recording;
  return report;
}

void Simulation::mark_release() {
  for (std::size_t p = 0; p < points_.size(); ++p) {
    points_.v[p] = Vec2::Zero();
    points_.C[p] = Mat2::Zero();
    points_.x_start[p] = points_.x[p];
  }
  max_speed_ = 0.0;
  recording_ = true;
  time_ = 0.0;
  n_steps_ = 0;
  internal_work_ = 0.0;
  for (auto& wall : boundaries_.walls()) wall.dissipated = 0.0;
  boundaries_.update_active(time_);
  potential_at_release_ = 0.0;
  const Energies start = energies();
  potential_at_release_ = start.potential;
  elastic_at_release_ = start.elastic;
  kinetic_at_release_ = 0.0;
}

SimulationState Simulation::state() const {
  if (!recording_) throw std::logic_error("Simulation::state() before form_initial_state()");
  return {time_,          n_steps_,           max_speed_,           grid_mass_error_, internal_work_,
          potential_at_release_, elastic_at_release_, kinetic_at_release_, points_, boundaries_.walls()};
}

void Simulation::restore(const SimulationState& state) {
  if (state.points.size() != points_.size()) {
    throw std::invalid_argument("the saved state holds " + std::to_string(state.points.size()) +
                                " points, the scene seeds " + std::to_string(points_.size()) +
                                ": it comes from another site or other settings");
  }
  if (state.walls.size() != boundaries_.walls().size()) {
    throw std::invalid_argument("the saved state holds " + std::to_string(state.walls.size()) +
                                " walls, the scene has " + std::to_string(boundaries_.walls().size()));
  }
  for (std::size_t w = 0; w < state.walls.size(); ++w) {
    if (state.walls[w].wall.name != boundaries_.walls()[w].wall.name) {
      throw std::invalid_argument("the saved state's wall '" + state.walls[w].wall.name +
                                  "' is not the scene's wall '" + boundaries_.walls()[w].wall.name + "'");
    }
  }
  points_ = state.points;
  boundaries_.walls() = state.walls;
  total_mass_ = 0.0;
  initial_volume_ = 0.0;
  for (std::size_t p = 0; p < points_.size(); ++p) {
    total_mass_ += points_.mass[p];
    initial_volume_ += points_.volume0[p];
  }
  work_.resize(points_.size(), grid_.geometry.n_cells());
  time_ = state.time;
  n_steps_ = state.n_steps;
  max_speed_ = state.max_speed;
  grid_mass_error_ = state.grid_mass_error;
  internal_work_ = state.internal_work;
  potential_at_release_ = state.potential_at_release;
  elastic_at_release_ = state.elastic_at_release;
  kinetic_at_release_ = state.kinetic_at_release;
  recording_ = true;
}

domain::Wall& Simulation::wall(const std::string& name) {
  for (auto& state : boundaries_.walls()) {
    if (state.wall.name == name) return state.wall;
  }
  throw std::invalid_argument("no wall named '" + name + "'");
}

Energies Simulation::energies() const {
  Energies e;
  double potential = 0.0;
  for (std::size_t p = 0; p < points_.size(); ++p) {
    const double m = points_.mass[p];
    e.kinetic += 0.5 * m * points_.v[p].squaredNorm();
    potential -= m * gravity_.dot(points_.x[p]);
    e.elastic += points_.volume(p) * elastic_energy_density(scene_.materials[active_material(p)].model, points_.sigma[p]);
  }
  e.potential = potential - potential_at_release_;
  e.internal_work = internal_work_;
  e.plastic_dissipation = internal_work_ - (e.elastic - elastic_at_release_);
  for (const auto& wall : boundaries_.walls()) e.contact_dissipation += wall.dissipated;
  e.gravity_work = -e.potential;
  e.residual = kinetic_at_release_ - (e.kinetic + e.potential + e.internal_work + e.contact_dissipation);
  return e;
}

}  // namespace runout::core
