#include "core/simulation.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/LU>  // determinant
#include <omp.h>

#include "core/kinematics.hpp"
#include "core/reduction.hpp"
#include "core/shape.hpp"
#include "core/splitting.hpp"
#include "geometry/seeding.hpp"
#include "geometry/thread_count.hpp"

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

// Names a point by its seeding number, the `id` field of the frames (the arrays are reordered for
// locality, so an array position names no point a user can find).
std::string describe_point(const Points& points, std::size_t p, const std::vector<domain::Material>& materials) {
  std::ostringstream text;
  text << "point " << points.id[p] << " (the frames' id; material '" << materials[points.material[p]].name
       << "', at x = " << points.x[p].x() << " m, z = " << points.x[p].y() << " m)";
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
  flip_ = solver.flip_fraction;
  usl_ = solver.scheme == config::TransferScheme::usl;
  split_spacing_ = scene.grid.split_spacing;
  fbar_ = solver.fbar;
  cfl_ = solver.cfl;
  for (const auto& material : scene_.materials) {
    wave_speed_ = std::max(wave_speed_, std::sqrt(p_wave_modulus(material.model) / material.density));
    const auto* mohr_coulomb = std::get_if<MohrCoulomb>(&material.model);
    if (mohr_coulomb != nullptr && nonlocal(*mohr_coulomb) && !fluidity_) fluidity_.emplace(grid_.geometry);
  }
  seed_zones();
  // After seeding, which calls gmsh (geometry::seed_polygon gives OpenMP's count back); relax()
  // and step() run on this count (ThreadCountScope) and leave the caller's as it was.
  threads_ = solver.threads > 0 ? solver.threads : omp_get_max_threads();
}

void Simulation::seed_zones() {
  const double spacing = scene_.grid.cell_size / scene_.grid.points_per_cell;
  const auto method = scene_.grid.seeding == config::Seeding::gmsh ? geometry::SeedMethod::gmsh_quads
                                                                   : geometry::SeedMethod::lattice;
  for (std::size_t zone_id = 0; zone_id < scene_.zones.size(); ++zone_id) {
    const auto& zone = scene_.zones[zone_id];
    const auto& material = scene_.materials[zone.material];
    const auto seeds = geometry::seed_polygon(zone.polygon, spacing, method);
    // Exactly the room needed: grown by doubling, the fields would peak at up to twice their size
    // (and the allocator keeps what it was given), a third of the peak memory at 160k points.
    points_.reserve(points_.size() + seeds.size());
    for (const auto& seed : seeds) {
      points_.add(seed.position, seed.area, material.density, zone.material, static_cast<int>(zone_id));
    }
  }
}

int Simulation::active_material(std::size_t p) const {
  const int own = points_.material[p];
  const auto& weak = scene_.weak_layer;
  // A carried layer is the material below `top` at release (x_start; during the K0 relaxation,
  // where the point was seeded).
  if (weak.active && (weak.carried ? points_.x_start[p] : points_.x[p]).y() < weak.top) return weak.weakened_of[own];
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
  // forced for debugging (solver.debug_time_step_s): after release only, so that the run has a
  // good state to fail from (the relaxation before it is quasi-static and keeps its CFL step).
  if (recording_ && scene_.config.solver.debug_time_step > 0.0) return scene_.config.solver.debug_time_step;
  return cfl_ * grid_.geometry.cell_size / (wave_speed_ + max_speed_);
}

double Simulation::mass_floor() const {
  // A node with less mass than this carries no meaningful velocity (round-off of far stencil tails).
  return 1e-12 * total_mass_ / std::max<std::size_t>(1, points_.size());
}

void Simulation::compute_grid_velocities(double dt, bool relaxing, double* out_of_balance) {
  const double floor = mass_floor();
  const auto& geometry = grid_.geometry;
  for_each_node(geometry, reset_box_, true, [&](int node) {
    const double m = grid_.mass[node];
    grid_.force[node] = m > floor ? Vec2((grid_.momentum[node] + dt * grid_.force[node]) / m) : Vec2::Zero();
  });
  grid_.velocities_from_force();
  GridArray<Vec2>& v = grid_.velocity;
  boundaries_.apply_wall_velocities(grid_, dt, recording_);
  if (!relaxing) return;
  // Relaxation: the unbalanced force is the undamped force as the walls leave it; local (Cundall)
  // damping then opposes the motion by a fraction of it, component by component.
  const double alpha = scene_.config.initial.damping;
  double unbalanced = 0.0;
  double weight = 0.0;
  for_each_node(geometry, reset_box_, false, [&](int node) {
    const double m = grid_.mass[node];
    if (m <= floor) return;
    const Vec2 v_old = grid_.momentum[node] / m;
    const Vec2 force = m * (v[node] - v_old) / dt;
    unbalanced += force.norm();
    weight += m * gravity_.norm();
    Vec2 damped = force;
    for (int c = 0; c < 2; ++c) {
      if (v_old[c] != 0.0) damped[c] -= alpha * std::abs(force[c]) * (v_old[c] > 0.0 ? 1.0 : -1.0);
    }
    v[node] = v_old + dt * damped / m;
  });
  boundaries_.impose_wall_motion(grid_);
  if (out_of_balance) *out_of_balance = weight > 0.0 ? unbalanced / weight : 0.0;
}

// The kinetic energy of the points' velocity fields: 1/2 m_p |v_p|^2, plus with APIC the affine
// part 1/2 m_p tr(C_p D_p C_p^T) of v_p + C_p (x - x_p) over the stencil (D_p the inertia tensor
// of the weights, shape.hpp), which points-to-grid hands to the nodes with the rest.
double Simulation::point_kinetic_energy(const std::vector<Vec2>& v, const std::vector<Mat2>& C) {
  const auto& geometry = grid_.geometry;
  const bool linear = scene_.grid.shape == config::ShapeFunction::linear;
  return deterministic_sum(points_.size(), work_.block_sum, [&](std::size_t p) {
    double twice_per_mass = v[p].squaredNorm();
    if (apic_) {
      const Vec2 inertia = linear ? LinearShape::inertia_diagonal(points_.x[p], geometry)
                                  : QuadraticBSplineShape::inertia_diagonal(points_.x[p], geometry);
      twice_per_mass += inertia.x() * C[p].col(0).squaredNorm() + inertia.y() * C[p].col(1).squaredNorm();
    }
    return 0.5 * points_.mass[p] * twice_per_mass;
  });
}

int Simulation::fbar_cell(const Vec2& x) const {
  // As GridGeometry::cell_of, numbered inside the box of cells the points occupy.
  const auto& geometry = grid_.geometry;
  const NodeBox& box = work_.bins.cells;
  const auto [column, row] = geometry.cell_column_row(x);
  const int i = std::clamp(column, box.i0, box.i1);
  const int j = std::clamp(row, box.j0, box.j1);
  return (i - box.i0) + (j - box.j0) * (box.i1 - box.i0 + 1);
}

Mat2 Simulation::deformation_increment(std::size_t p, double dt) const {
  const Mat2 dF = Mat2::Identity() + dt * work_.velocity_gradient[p];
  if (!fbar_) return dF;
  const int cell = fbar_cell(points_.x[p]);
  return fbar(dF, work_.cell_volume_change[cell] / work_.cell_volume[cell]);
}

// The nonlocal fluidity's corrections g - g_loc, by point, from the stresses at the start of the
// step (docs/theory.md, "Nonlocal fluidity"). Points of a material without the fluidity, separated or
// not confined take no part.
void Simulation::solve_fluidity() {
  const auto n = static_cast<std::int64_t>(points_.size());
  fluidity_samples_.assign(points_.size(), FluiditySample{});
#pragma omp parallel for schedule(static) if (worth_parallel(points_.size()))
  for (std::int64_t p = 0; p < n; ++p) {
    const domain::Material& material = scene_.materials[active_material(p)];
    const auto* mohr_coulomb = std::get_if<MohrCoulomb>(&material.model);
    if (mohr_coulomb == nullptr || !nonlocal(*mohr_coulomb) || points_.opening[p] >= max_opening) continue;
    const StrengthAt strength = strength_at(*mohr_coulomb, points_.eps_p[p]);
    const StressRatio ratio = stress_ratio(points_.sigma[p], strength.cohesion, strength.friction_angle);
    if (!(ratio.confinement > 0.0)) continue;
    fluidity_samples_[p] = {local_fluidity(mohr_coulomb->nonlocal, ratio, material.density),
                            inverse_square_length(mohr_coulomb->nonlocal, ratio), points_.volume(p)};
  }
  try {
    fluidity_->solve(points_.x, fluidity_samples_, fluidity_correction_);
  } catch (const std::runtime_error& error) {
    throw SimulationError(std::string(error.what()) + " at t = " + std::to_string(time_) + " s");
  }
}

// The objective stress update of C2009 eqs. 6-9 at every point, with F-bar, into the workspace;
// on the way, the sums over the new state that the energy guard needs.
Simulation::StepSums Simulation::update_stress(double dt) {
  const auto& L = work_.velocity_gradient;
  if (fluidity_) solve_fluidity();
  if (fbar_) {
    // Each strip owns its cells, so the strips sum in parallel, each in point order.
    const PointBins& bins = work_.bins;
    for_strip_runs(bins, 0, 1, [&](int s) {
      for (std::int32_t k = bins.begin[s]; k < bins.begin[s + 1]; ++k) {
        const std::int32_t p = bins.points[k];
        const int cell = fbar_cell(points_.x[p]);
        work_.cell_volume[cell] = 0.0;
        work_.cell_volume_change[cell] = 0.0;
      }
      for (std::int32_t k = bins.begin[s]; k < bins.begin[s + 1]; ++k) {
        const std::int32_t p = bins.points[k];
        const Mat2 dF = Mat2::Identity() + dt * L[p];
        const int cell = fbar_cell(points_.x[p]);
        const double volume = points_.volume(p);
        work_.cell_volume[cell] += volume;
        work_.cell_volume_change[cell] += volume * dF.determinant();
      }
    });
  }
  // One pass: the stress update, the sums the energy guard needs (internal work; with the
  // energies recorded, the kinetic and potential energy of the new state), and the guards' checks
  // of the new state (finite, inside the grid), which each point's own values decide.
  const auto n = static_cast<std::int64_t>(points_.size());
  std::atomic<std::int64_t> inverted{n}, non_finite{n}, outside{n};
  const auto& geometry = grid_.geometry;
  const bool recording = recording_;
  const auto sum = deterministic_sums<3>(points_.size(), work_.block_sum, [&](std::size_t p) {
    const Vec2& v = work_.v_next[p];
    const Vec2 x = next_position(geometry, points_.x[p], v, dt);
    std::array<double, 3> terms{0.0, 0.0, 0.0};
    if (recording) terms = {0.0, 0.5 * points_.mass[p] * v.squaredNorm(), potential_of(x, points_.mass[p])};
    const Mat2 dF = deformation_increment(p, dt);
    if (!(dF.determinant() > 0.0)) {
      lower_to(inverted, static_cast<std::int64_t>(p));
      work_.sigma_next[p] = points_.sigma[p];
      work_.eps_p_next[p] = points_.eps_p[p];
      work_.opening_next[p] = points_.opening[p];
    } else {
      const ObjectiveIncrement increment = objective_increment(dF);
      const MaterialState rotated{rotate(points_.sigma[p], increment.rotation), points_.eps_p[p]};
      const domain::Material& material = scene_.materials[active_material(p)];
      const double correction = fluidity_ ? fluidity_correction_[p] : 0.0;
      const OpeningUpdate opened = update_with_opening(material.model, material.density, rotated, points_.opening[p],
                                                       increment.d_eps, dt, correction);
      const MaterialState& updated = opened.state;
      work_.sigma_next[p] = updated.sigma;
      work_.eps_p_next[p] = updated.eps_p;
      work_.opening_next[p] = opened.opening;
      const double volume = points_.volume(p) * dF.determinant();  // after the step
      terms[0] = volume * 0.5 * contract(rotated.sigma + updated.sigma, increment.d_eps);
    }
    const Sym3& sigma = work_.sigma_next[p];
    const bool finite = std::isfinite(x.x()) && std::isfinite(x.y()) && std::isfinite(v.x()) &&
                        std::isfinite(v.y()) && std::isfinite(sigma.xx) && std::isfinite(sigma.zz) &&
                        std::isfinite(sigma.xz) && std::isfinite(sigma.yy) && std::isfinite(work_.eps_p_next[p]);
    if (!finite) lower_to(non_finite, static_cast<std::int64_t>(p));
    else if (!geometry.inside(x)) lower_to(outside, static_cast<std::int64_t>(p));
    return terms;
  }, &work_.block_seconds);
  if (inverted < n) {
    // The numbers that tell a step too long (det dF far from 1) from a point whose volume had
    // already gone (V / V0 near 0 before the step, so that F-bar's cell average is not defined).
    const auto p = static_cast<std::size_t>(inverted);
    std::ostringstream text;
    text << "the deformation of " << describe_point(points_, p, scene_.materials) << " inverted in one step at t = "
         << std::to_string(time_) << " s (det dF = " << (Mat2::Identity() + dt * L[p]).determinant()
         << " before F-bar, its volume " << points_.volume(p) / points_.volume0[p]
         << " of its initial one before the step): ";
    if (points_.volume(p) < 1e-6 * points_.volume0[p]) {
      text << "its volume had vanished before the step, which a shorter step does not mend (a defect: please report it "
              "with the run's checkpoint.h5)";
    } else {
      text << "the time step is too large for the velocities (lower solver.cfl)";
    }
    throw SimulationError(text.str());
  }
  StepSums sums;
  sums.internal_work = sum[0];
  sums.non_finite = non_finite;
  sums.outside = outside;
  if (!recording_) return sums;
  sums.kinetic = sum[1];
  sums.potential = sum[2] - potential_at_release_;
  return sums;
}

// The guards (docs/theory.md, "Guards"): the new state is checked before it replaces the old
// one, so a failed step leaves the last good state in place.
void Simulation::check_new_state(double dt, const StepSums& sums) const {
  const auto n = static_cast<std::int64_t>(points_.size());
  const std::int64_t non_finite = sums.non_finite, outside = sums.outside;
  if (non_finite < n) {
    throw SimulationError("a non-finite value (NaN or infinity) in the new state of " +
                          describe_point(points_, non_finite, scene_.materials) + " at t = " + std::to_string(time_) +
                          " s: the step is unstable; lower solver.cfl (or remove solver.debug_time_step_s)");
  }
  if (outside < n) {
    const Vec2 x = next_position(grid_.geometry, points_.x[outside], work_.v_next[outside], dt);
    std::ostringstream text;
    text << describe_point(points_, outside, scene_.materials) << " would leave the grid at t = " << time_
         << " s (moving to x = " << x.x() << ", z = " << x.y()
         << "): enlarge the domain (step.domain_length_m) or check the walls";
    throw SimulationError(text.str());
  }
  if (!recording_) return;
  const auto& solver = scene_.config.solver;
  if (solver.debug_time_step <= 0.0 && dt < solver.time_step_floor * time_step_at_release_) {
    std::ostringstream text;
    text << "the time step fell to " << dt << " s at t = " << time_ << " s, below " << solver.time_step_floor
         << " of its value at release (" << time_step_at_release_ << " s): speeds of " << max_speed_
         << " m/s against a wave speed of " << wave_speed_ << " m/s; the run is unstable (lower solver.cfl)";
    throw SimulationError(text.str());
  }
  // Energy created: the material's energy (kinetic + potential + elastic + plastically dissipated,
  // whose last two add up to the elastic energy at release plus the internal work) above its
  // value at release plus the work of the moving walls. Gravity is in the potential.
  // The kinetic energy the walls and the transfers remove is left out: a wall is an external body
  // that takes energy (never gives it, unless it moves), and each transfer's loss is a weighted
  // variance, never negative (docs/theory.md, "Guards", "Energies"). With a FLIP fraction the
  // grid-to-point transfer can give kinetic energy back, which then counts here as created.
  double wall_work = 0.0;
  for (const auto& wall : boundaries_.walls()) wall_work += wall.work;
  const double material_energy = sums.kinetic + sums.potential + internal_work_ + sums.internal_work;
  const double created = material_energy - kinetic_at_release_ - wall_work;
  if (created > solver.energy_rise_limit * energy_scale_) {
    std::size_t fastest = 0;
    for (std::size_t p = 1; p < points_.size(); ++p) {
      if (work_.v_next[p].squaredNorm() > work_.v_next[fastest].squaredNorm()) fastest = p;
    }
    std::ostringstream text;
    text << "energy is being created at t = " << time_ << " s: the total energy rose " << created
         << " J/m above its value at release plus the external work, more than " << solver.energy_rise_limit
         << " of the energy at release (" << energy_scale_ << " J/m); the fastest is "
         << describe_point(points_, fastest, scene_.materials) << " at " << work_.v_next[fastest].norm()
         << " m/s. The step is unstable: lower solver.cfl (or remove solver.debug_time_step_s)";
    throw SimulationError(text.str());
  }
}

void Simulation::commit_new_state(double dt) {
  // J first: its increment's F-bar cell is found at the old position.
  // A point keeps only its volume ratio J, not F: the stress update is incremental
  // (ln DU of each step), so nothing else needs the history of F, and the product of the steps'
  // dF loses J in a point sheared for long. Its entries grow while its determinant stays near 1:
  // in the fixed weak layer's a = 10 run at 3.125 mm a point of the sheet on the base (plastic
  // strain 1660) had entries of 4e8, so det F, a difference of two products of 1.6e13, had no
  // digit left, fell to 0 and stopped the run (docs/validation_history.md, "The logarithmic strain
  // increment"). J times det dF each step keeps J to a few ulps a step.
  const auto n = static_cast<std::int64_t>(points_.size());
#pragma omp parallel for schedule(static) if (worth_parallel(points_.size()))
  for (std::int64_t p = 0; p < n; ++p) {
    const Mat2 dF = deformation_increment(p, dt);
    points_.J[p] = next_volume_ratio(points_.J[p], dF);
    limit_opening(points_.J[p], work_.opening_next[p], max_opening);
    points_.domain[p] = reduced_lattice_basis(dF * points_.domain[p]);
    points_.x[p] = next_position(grid_.geometry, points_.x[p], work_.v_next[p], dt);
  }
  std::swap(points_.v, work_.v_next);
  std::swap(points_.C, work_.C_next);
  std::swap(points_.sigma, work_.sigma_next);
  std::swap(points_.eps_p, work_.eps_p_next);
  std::swap(points_.opening, work_.opening_next);
}

double Simulation::step() {
  if (!recording_) throw std::logic_error("Simulation::step() before form_initial_state()");
  const geometry::ThreadCountScope threads(threads_);
  boundaries_.update_active(time_);
  // A step a guard stops leaves the state as it was before it: the points are committed only once
  // the guards pass, but the walls' accounts and the grid's mass error are written on the way.
  // (Copied into a member: the assignment reuses its storage, so the time loop allocates nothing.)
  walls_before_step_ = boundaries_.walls();
  const double grid_mass_error_before = grid_mass_error_;
  double dt = 0.0;
  try {
    dt = advance(false, nullptr, n_steps_);
  } catch (const SimulationError&) {
    boundaries_.walls() = walls_before_step_;
    grid_mass_error_ = grid_mass_error_before;
    throw;
  }
  time_ += dt;
  ++n_steps_;
  return dt;
}

// Reorders the point arrays by strip, then cell row, then column, so that the points of a cell
// and its neighbours lie together in memory (a counting sort on that cell order, stable).
void Simulation::reorder_points() {
  const auto& geometry = grid_.geometry;
  const int width = PointBins::strip_width;
  PointBins& bins = work_.bins;
  std::vector<std::int32_t>& key = bins.strip_of;
  std::vector<std::int32_t>& count = work_.cell_count;
  const auto n = static_cast<std::int32_t>(points_.size());
  std::int32_t key_min = std::numeric_limits<std::int32_t>::max(), key_max = -1;
  for (std::int32_t p = 0; p < n; ++p) {
    const auto [cell_column, cell_row] = geometry.cell_column_row(points_.x[p]);
    const int column = std::clamp(cell_column, 0, geometry.n_cells_x - 1);
    const int row = std::clamp(cell_row, 0, geometry.n_cells_z - 1);
    const int strip = column / width;
    key[p] = (strip * geometry.n_cells_z + row) * width + column % width;
    key_min = std::min(key_min, key[p]);
    key_max = std::max(key_max, key[p]);
  }
  // Counted over the keys that occur only (the strips the points occupy), not the whole domain.
  const std::size_t n_keys = n > 0 ? static_cast<std::size_t>(key_max - key_min) + 1 : 0;
  if (count.size() < n_keys + 1) count.resize(n_keys + 1);
  std::fill(count.begin(), count.begin() + static_cast<std::ptrdiff_t>(n_keys) + 1, 0);
  for (std::int32_t p = 0; p < n; ++p) {
    key[p] -= key_min;
    ++count[key[p] + 1];
  }
  for (std::size_t k = 1; k <= n_keys; ++k) count[k] += count[k - 1];
  std::vector<std::int32_t>& order = bins.points;
  for (std::int32_t p = 0; p < n; ++p) order[count[key[p]]++] = p;
  permute(points_, order, {work_.v_next, work_.C_next, work_.sigma_next, work_.eps_p_next, key});
}

void Simulation::bin_points(long step_index) {
  if (step_index % reorder_interval == 0) reorder_points();
  work_.bins.build(points_.x, grid_.geometry);
  work_.fit_cells();
}

void Simulation::transfer_to_grid() {
  grid_.reset(reset_box_.united(work_.bins.reach));
  reset_box_ = work_.bins.reach;
  kernels_.points_to_grid(points_, work_.bins, gravity_, apic_, grid_);
  if (flip_ > 0.0 && recording_) {
    if (flip_old_velocity_.empty()) flip_old_velocity_ = GridArray<Vec2>(static_cast<std::size_t>(grid_.geometry.n_nodes()));
    const double floor = mass_floor();
    for_each_node(grid_.geometry, reset_box_, true, [&](int node) {
      const double m = grid_.mass[node];
      flip_old_velocity_[node] = m > floor ? Vec2(grid_.momentum[node] / m) : Vec2::Zero();
    });
  }
  if (!recording_) return;
  // The projection's loss (docs/theory.md, "Energies"): the points' kinetic energy minus the
  // nodes' 1/2 |p_i|^2 / m_i, before the walls add their images.
  // The material's nodal masses are kept over the reached box only, in the order the serial loop
  // visits it (grid-to-points visits the same box in the same order); the array grows with the
  // box, rarely (as the F-bar cell arrays do).
  const double floor = mass_floor();
  double node_energy = 0.0;
  if (material_node_mass_.size() < reset_box_.size()) material_node_mass_.resize(reset_box_.size());
  std::size_t k = 0;
  for_each_node(grid_.geometry, reset_box_, false, [&](int node) {
    const double m = grid_.mass[node];
    material_node_mass_[k++] = m;
    if (m > floor) node_energy += 0.5 * grid_.momentum[node].squaredNorm() / m;
  });
  step_transfer_loss_ = point_kinetic_energy(points_.v, points_.C) - node_energy;
}

void Simulation::update_grid(double dt, bool relaxing, double* out_of_balance) {
  double grid_mass = 0.0;
  for_each_node(grid_.geometry, reset_box_, false, [&](int node) { grid_mass += grid_.mass[node]; });
  grid_mass_error_ = std::abs(grid_mass - total_mass_) / total_mass_;
  boundaries_.fold(grid_, dt);
  compute_grid_velocities(dt, relaxing, out_of_balance);
}

TransferResult Simulation::transfer_to_points(bool relaxing) {
  const bool usl = usl_ || relaxing;
  // The relaxation before release is quasi-static and damped: the transfer alone, no FLIP.
  const TransferResult transfer =
      kernels_.grid_to_points(grid_, apic_, usl, relaxing ? 0.0 : flip_, flip_old_velocity_, points_, work_);
  if (recording_) {
    // The interpolation's loss: the nodes' kinetic energy after the update and the walls, weighed
    // by the material's own nodal masses (those of the points' weights), minus the points' new one.
    // MUSL's remap below changes no point velocity, so it removes no kinetic energy from the
    // account (it smooths the velocities the strain rate is taken from: the internal work).
    double node_energy = 0.0;
    std::size_t k = 0;
    for_each_node(grid_.geometry, reset_box_, false, [&](int node) {
      node_energy += 0.5 * material_node_mass_[k++] * grid_.velocity[node].squaredNorm();
    });
    step_transfer_loss_ += node_energy - point_kinetic_energy(work_.v_next, work_.C_next);
  }
  if (!usl) {
    // MUSL: the strain rate comes from the grid velocities of the updated point momenta, mapped
    // afresh (the first transfer's momenta cleared first; the points still stand where they did,
    // so they reach the same box).
    for_each_node(grid_.geometry, reset_box_, true, [&](int node) { grid_.momentum[node] = Vec2::Zero(); });
    kernels_.momentum_to_grid(points_, work_, apic_, grid_);
    boundaries_.fold_momentum(grid_);
    const double floor = mass_floor();
    for_each_node(grid_.geometry, reset_box_, true, [&](int node) {
      grid_.velocity[node] = grid_.mass[node] > floor ? Vec2(grid_.momentum[node] / grid_.mass[node]) : Vec2::Zero();
    });
    kernels_.velocity_gradient(grid_, points_, work_);
  }
  return transfer;
}

// After release only (check_and_commit): the relaxation to the initial state leaves the seeded
// points whole.
void Simulation::split_points() {
  const std::size_t n_split = split_stretched_points(points_, split_spacing_, grid_.geometry, boundaries_.walls());
  if (n_split == 0) return;
  n_split_ += static_cast<long>(n_split);
  work_.fit_points(points_.size());
}

void Simulation::check_and_commit(double dt, const StepSums& sums, const TransferResult& transfer) {
  check_new_state(dt, sums);
  commit_new_state(dt);
  if (recording_) {
    internal_work_ += sums.internal_work;
    transfer_dissipation_ += step_transfer_loss_;
    if (split_spacing_ > 0.0) split_points();
  }
  max_speed_ = transfer.max_speed;
}

// One explicit step (docs/theory.md, "One explicit step"); relaxation adds local damping and
// always uses USL, its state being quasi-static.
double Simulation::advance(bool relaxing, double* out_of_balance, long step_index) {
  using Clock = std::chrono::steady_clock;
  auto lap_start = Clock::now();
  const auto lap = [&](double PhaseTimes::*phase) {
    const auto now = Clock::now();
    phase_times_.*phase += std::chrono::duration<double>(now - lap_start).count();
    lap_start = now;
  };
  const double dt = time_step_estimate();
  bin_points(step_index);
  lap(&PhaseTimes::bins);
  transfer_to_grid();
  lap(&PhaseTimes::to_grid);
  update_grid(dt, relaxing, out_of_balance);
  lap(&PhaseTimes::grid);
  const TransferResult transfer = transfer_to_points(relaxing);
  lap(&PhaseTimes::to_points);
  const StepSums sums = update_stress(dt);
  lap(&PhaseTimes::stress);
  check_and_commit(dt, sums, transfer);
  lap(&PhaseTimes::checks);
  if (!relaxing) ++phase_times_.steps;
  return dt;
}

void Simulation::prepare_points() {
  shrink_to_fit(points_);
  total_mass_ = 0.0;
  initial_volume_ = 0.0;
  for (std::size_t p = 0; p < points_.size(); ++p) {
    total_mass_ += points_.mass[p];
    initial_volume_ += points_.volume0[p];
  }
  work_.resize(points_.size(), grid_.geometry);
  material_node_mass_.clear();
  reset_box_ = NodeBox{};
  grid_.reset();
}

// The references of the guards: the time step at release (no motion yet) and the total energy
// then, with the potential counted from the lowest corner of the grid (a datum the scene fixes).
void Simulation::set_release_references() {
  time_step_at_release_ = cfl_ * grid_.geometry.cell_size / wave_speed_;
  const auto& geometry = grid_.geometry;
  const Vec2 extent = geometry.cell_size * Vec2(geometry.n_cells_x, geometry.n_cells_z);
  double lowest = std::numeric_limits<double>::infinity();
  for (const Vec2& corner : {geometry.origin, Vec2(geometry.origin + Vec2(extent.x(), 0.0)),
                             Vec2(geometry.origin + Vec2(0.0, extent.y())), Vec2(geometry.origin + extent)}) {
    lowest = std::min(lowest, -gravity_.dot(corner));
  }
  double potential_above_datum = 0.0;
  for (std::size_t p = 0; p < points_.size(); ++p) {
    potential_above_datum += potential_of(points_.x_start[p], points_.mass[p]) - points_.mass[p] * lowest;
  }
  energy_scale_ = potential_above_datum + elastic_at_release_ + kinetic_at_release_;
}

RelaxationReport Simulation::form_initial_state(const std::function<bool()>& stop) {
  prepare_points();
  assign_initial_stress();
  const auto& initial = scene_.config.initial;
  // With the gravity method, gravity is applied in increments over the first quarter of the
  // allowed steps (C2009 para. 24); K0 starts from (near) equilibrium at full gravity.
  const int ramp_steps =
      initial.method == config::InitialStress::gravity ? std::max(1, initial.relaxation_max_steps / 4) : 0;
  const RelaxationReport report = relax(initial.relaxation_max_steps, initial.relaxation_tolerance, ramp_steps, stop);
  if (!report.stopped) mark_release();
  return report;
}

RelaxationReport Simulation::relax(int max_steps, double tolerance, int ramp_steps, const std::function<bool()>& stop) {
  const geometry::ThreadCountScope threads(threads_);
  RelaxationReport report;
  report.tolerance = tolerance;
  const bool was_recording = recording_;
  recording_ = false;
  const Vec2 full_gravity = gravity_;
  for (report.n_steps = 0; report.n_steps < max_steps; ++report.n_steps) {
    if (stop && stop()) {
      report.stopped = true;
      break;
    }
    if (ramp_steps > 0) gravity_ = full_gravity * std::min(1.0, (report.n_steps + 1.0) / ramp_steps);
    advance(true, &report.out_of_balance, report.n_steps);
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
  phase_times_ = {};
  time_ = 0.0;
  n_steps_ = 0;
  internal_work_ = 0.0;
  transfer_dissipation_ = 0.0;
  for (auto& wall : boundaries_.walls()) wall.dissipated = wall.work = 0.0;
  boundaries_.update_active(time_);
  potential_at_release_ = 0.0;
  const Energies start = energies();
  potential_at_release_ = start.potential;
  elastic_at_release_ = start.elastic;
  kinetic_at_release_ = 0.0;
  set_release_references();
}

SimulationState Simulation::state() const {
  SimulationState state = state_without_points();
  state.points = points_;
  return state;
}

SimulationState Simulation::state_without_points() const {
  if (!recording_) throw std::logic_error("Simulation::state() before form_initial_state()");
  return {time_,
          n_steps_,
          max_speed_,
          grid_mass_error_,
          internal_work_,
          potential_at_release_,
          elastic_at_release_,
          kinetic_at_release_,
          transfer_dissipation_,
          total_mass_,
          initial_volume_,
          energy_scale_,
          {},
          boundaries_.walls()};
}

void Simulation::restore(const SimulationState& state) {
  // Split points (grid.split_spacing_cells) add to the seeded ones; nothing takes any away.
  const bool splits = split_spacing_ > 0.0;
  if (splits ? state.points.size() < points_.size() : state.points.size() != points_.size()) {
    throw std::invalid_argument("the saved state holds " + std::to_string(state.points.size()) +
                                " points, the scene seeds " + std::to_string(points_.size()) +
                                (splits ? " (and splits some)" : "") +
                                ": it comes from another site or other settings");
  }
  const std::size_t n_seeded = points_.size();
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
  const auto& saved = state.points;
  const std::size_t n = saved.size();
  bool complete = true;
  for_each_field(saved, [&](const auto& field) { complete = complete && field.size() == n; });
  if (!complete) throw std::invalid_argument("the saved state's point fields differ in length");
  points_ = saved;
  n_split_ = static_cast<long>(n - n_seeded);
  boundaries_.walls() = state.walls;
  prepare_points();
  total_mass_ = state.total_mass;
  initial_volume_ = state.initial_volume;
  time_ = state.time;
  n_steps_ = state.n_steps;
  max_speed_ = state.max_speed;
  grid_mass_error_ = state.grid_mass_error;
  internal_work_ = state.internal_work;
  potential_at_release_ = state.potential_at_release;
  elastic_at_release_ = state.elastic_at_release;
  kinetic_at_release_ = state.kinetic_at_release;
  transfer_dissipation_ = state.transfer_dissipation;
  recording_ = true;
  set_release_references();
  // As summed at release, in the seeding order: the points' order and number have changed since,
  // and a sum in another order can differ in its last bits (the guard's threshold with it).
  energy_scale_ = state.energy_scale;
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
  e.transfer_dissipation = transfer_dissipation_;
  e.gravity_work = -e.potential;
  e.residual = kinetic_at_release_ -
               (e.kinetic + e.potential + e.internal_work + e.contact_dissipation + e.transfer_dissipation);
  return e;
}

}  // namespace runout::core
