// Google Benchmark kernels of the explicit step (docs/performance.md): each phase alone and the
// whole step, on the peer's problem (ARCHITECTURE.md, "Performance targets"; issue "Performance"):
// a Mohr-Coulomb sand column 0.2 m wide and 0.4 m high, 4 mm cells, 2 x 2 points a cell
// (20,000 points) in a 1.0 m long domain (250 x 107 cells), released and run 200 steps so that the
// points move and yield before timing starts.
//
//   build/tests/runout_benchmarks --benchmark_counters_tabular=true
//
// Arguments: shape (0 linear, 1 quadratic B-spline), threads. Counters: point-updates per second
// (points x steps / wall time).
#include <benchmark/benchmark.h>

#include <omp.h>

#include <cmath>
#include <memory>

#include "core/simulation.hpp"
#include "domain/scene.hpp"

namespace runout {
namespace {

// The sand's rheology: rate independent (the peer's), with mu(I) friction, or with the nonlocal fluidity.
enum class Rheology { rate_independent, inertial, nonlocal };

config::SiteConfig peer_problem(config::ShapeFunction shape, Rheology rheology) {
  config::SiteConfig site;
  site.name = "benchmark";
  site.step.height = 0.4;
  site.step.aspect_ratio = 2.0;
  site.step.domain_length = 1.0;
  site.grid.cell_size = 0.004;
  site.grid.points_per_cell = 2;
  site.grid.shape = shape;
  site.grid.seeding = config::Seeding::lattice;
  // The peer's problem keeps its 20,000 points: no split (whose kernel kinematics_benchmark.cpp
  // times), so that every repetition and the stored baseline time the same problem.
  site.grid.split_spacing_cells = 0.0;
  config::MaterialConfig sand;
  sand.name = "sand";
  sand.density = 1600.0;
  sand.youngs_modulus = 10.0e6;
  sand.poisson_ratio = 0.3;
  sand.cohesion = 1.0;
  sand.friction_angle = 30.0 * M_PI / 180.0;
  sand.tension_cutoff = 1.0;
  // Rate-dependent friction (mu(I)) for stress_update_rate_dependent alone: 1 mm glass beads; the
  // nonlocal fluidity for stress_update_nonlocal alone: 10 mm grains (xi of 7 mm and more, some cells).
  sand.grain_diameter = rheology == Rheology::inertial ? 1e-3 : 0.0;
  sand.nonlocal_grain_diameter = rheology == Rheology::nonlocal ? 1e-2 : 0.0;
  site.materials = {sand};
  return site;
}

// One simulation per (shape, threads), released and moving.
std::unique_ptr<core::Simulation> moving_simulation(const benchmark::State& state,
                                                    Rheology rheology = Rheology::rate_independent) {
  const auto shape = state.range(0) == 0 ? config::ShapeFunction::linear : config::ShapeFunction::bspline2;
  omp_set_num_threads(static_cast<int>(state.range(1)));
  auto simulation = std::make_unique<core::Simulation>(domain::build_scene(peer_problem(shape, rheology)));
  simulation->form_initial_state();
  for (int k = 0; k < 200; ++k) simulation->step();
  return simulation;
}

void set_counters(benchmark::State& state, const core::Simulation& simulation) {
  state.counters["points"] = static_cast<double>(simulation.points().size());
  state.counters["point_updates_per_s"] = benchmark::Counter(
      static_cast<double>(simulation.points().size()) * state.iterations(), benchmark::Counter::kIsRate);
}

void time_whole_step(benchmark::State& state, Rheology rheology) {
  auto simulation = moving_simulation(state, rheology);
  for (auto _ : state) simulation->step();
  set_counters(state, *simulation);
}

void whole_step(benchmark::State& state) { time_whole_step(state, Rheology::rate_independent); }

// The same with the nonlocal fluidity ([material.nonlocal], 10 mm grains): the grid solve (serial, MIC(0),
// from the last step's field, as in a run), the points' samples and their returns. A whole step,
// because the solve's work depends on how much the field changed since the last one.
void whole_step_nonlocal(benchmark::State& state) { time_whole_step(state, Rheology::nonlocal); }

void points_to_grid(benchmark::State& state) {
  auto simulation = moving_simulation(state);
  simulation->bin_points(1);
  for (auto _ : state) simulation->transfer_to_grid();
  set_counters(state, *simulation);
}

// The grid phase changes the grid it works on (walls fold their images in), so every iteration
// starts from a fresh points-to-grid transfer, not timed.
void grid_update(benchmark::State& state) {
  auto simulation = moving_simulation(state);
  const double dt = simulation->time_step_estimate();
  simulation->bin_points(1);
  for (auto _ : state) {
    state.PauseTiming();
    simulation->transfer_to_grid();
    state.ResumeTiming();
    simulation->update_grid(dt, false, nullptr);
  }
  set_counters(state, *simulation);
}

void grid_to_points(benchmark::State& state) {
  auto simulation = moving_simulation(state);
  const double dt = simulation->time_step_estimate();
  simulation->bin_points(1);
  simulation->transfer_to_grid();
  simulation->update_grid(dt, false, nullptr);
  for (auto _ : state) benchmark::DoNotOptimize(simulation->transfer_to_points(false));
  set_counters(state, *simulation);
}

void time_stress_update(benchmark::State& state, Rheology rheology) {
  auto simulation = moving_simulation(state, rheology);
  const double dt = simulation->time_step_estimate();
  simulation->bin_points(1);
  simulation->transfer_to_grid();
  simulation->update_grid(dt, false, nullptr);
  simulation->transfer_to_points(false);
  for (auto _ : state) benchmark::DoNotOptimize(simulation->update_stress(dt));
  set_counters(state, *simulation);
}

void stress_update(benchmark::State& state) { time_stress_update(state, Rheology::rate_independent); }

// The same with the friction of [material.inertial] (1 mm beads): what an angle per point costs.
void stress_update_rate_dependent(benchmark::State& state) { time_stress_update(state, Rheology::inertial); }


void shapes_and_threads(benchmark::internal::Benchmark* benchmark) {
  benchmark->ArgNames({"bspline2", "threads"});
  for (int shape : {0, 1}) {
    for (int threads : {1, 2}) benchmark->Args({shape, threads});
  }
  benchmark->Unit(benchmark::kMicrosecond)->UseRealTime();
}

BENCHMARK(whole_step)->Apply(shapes_and_threads);
BENCHMARK(points_to_grid)->Apply(shapes_and_threads);
BENCHMARK(grid_update)->Apply(shapes_and_threads);
BENCHMARK(grid_to_points)->Apply(shapes_and_threads);
BENCHMARK(stress_update)->Apply(shapes_and_threads);
BENCHMARK(stress_update_rate_dependent)->Apply(shapes_and_threads);
BENCHMARK(whole_step_nonlocal)->Apply(shapes_and_threads);

}  // namespace
}  // namespace runout
