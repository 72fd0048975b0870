// The step gives the same bits on 1 and 2 threads (docs/theory.md, "One explicit step"): every
// node sums its contributions in an order fixed by the strips and the point order, and every sum
// over points adds fixed blocks in order. The reference is the 1-thread run, an independent
// execution of the same algorithm; any race or thread-dependent reduction shows as a difference
// in the last bits within a few steps, long before it shows in the physics.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

#include "core/simulation.hpp"
#include "domain/scene.hpp"
#include "material/mohr_coulomb.hpp"
#include "verification/core/lab_scene.hpp"

namespace runout {
namespace {

// A step collapse with enough points (5000) that every loop takes its parallel path
// (core::worth_parallel), run past a reordering of the points (every 32 steps) and well into the
// collapse, where many points yield. grain_diameter > 0: with the nonlocal fluidity of grains
// that size ([material.nonlocal]), whose solve runs every step.
config::SiteConfig collapse(int threads, double grain_diameter) {
  config::SiteConfig site;
  site.name = "threads";
  site.step.height = 0.4;
  site.step.aspect_ratio = 2.0;
  site.step.domain_length = 0.8;
  site.grid.cell_size = 0.008;
  site.solver.threads = threads;
  site.materials = {testing::granular_phi30_config()};
  site.materials[0].nonlocal_grain_diameter = grain_diameter;
  return site;
}

core::Simulation run(int threads, int steps, double grain_diameter) {
  const int callers = omp_get_max_threads();
  core::Simulation simulation(domain::build_scene(collapse(threads, grain_diameter)));
  simulation.form_initial_state();
  for (int k = 0; k < steps; ++k) simulation.step();
  // The step runs on its own count (geometry::ThreadCountScope) and leaves OpenMP's as it found it:
  // until 2026-12-25 the gmsh seeding set it to 1 for good, and this test compared one thread
  // with one thread.
  EXPECT_EQ(omp_get_max_threads(), callers);
  return simulation;
}

// The 1- and 2-thread runs of the same collapse, compared field by field and account by account.
void expect_the_bits_of_one_thread(double grain_diameter) {
  const int steps = 400;
  const core::Simulation one = run(1, steps, grain_diameter);
  const core::Simulation two = run(2, steps, grain_diameter);
  ASSERT_EQ(one.threads(), 1);
  ASSERT_EQ(two.threads(), 2);
  const auto& a = one.points();
  const auto& b = two.points();
  ASSERT_GT(a.size(), 4096u) << "too few points for the parallel paths";
  ASSERT_EQ(a.size(), b.size());
  int yielded = 0;
  for (std::size_t p = 0; p < a.size(); ++p) {
    ASSERT_EQ(a.id[p], b.id[p]) << p;
    EXPECT_EQ(a.x[p], b.x[p]) << "point " << a.id[p];
    EXPECT_EQ(a.v[p], b.v[p]) << "point " << a.id[p];
    EXPECT_EQ(a.C[p], b.C[p]) << "point " << a.id[p];
    EXPECT_EQ(a.J[p], b.J[p]) << "point " << a.id[p];
    EXPECT_EQ(a.sigma[p].xx, b.sigma[p].xx) << "point " << a.id[p];
    EXPECT_EQ(a.sigma[p].zz, b.sigma[p].zz) << "point " << a.id[p];
    EXPECT_EQ(a.sigma[p].xz, b.sigma[p].xz) << "point " << a.id[p];
    EXPECT_EQ(a.sigma[p].yy, b.sigma[p].yy) << "point " << a.id[p];
    EXPECT_EQ(a.eps_p[p], b.eps_p[p]) << "point " << a.id[p];
    yielded += a.eps_p[p] > 0.0;
  }
  EXPECT_GT(yielded, static_cast<int>(a.size() / 20)) << "the collapse should be under way";
  EXPECT_EQ(one.time(), two.time());
  const core::Energies e1 = one.energies();
  const core::Energies e2 = two.energies();
  EXPECT_EQ(e1.kinetic, e2.kinetic);
  EXPECT_EQ(e1.potential, e2.potential);
  EXPECT_EQ(e1.elastic, e2.elastic);
  EXPECT_EQ(e1.internal_work, e2.internal_work);
  EXPECT_EQ(e1.contact_dissipation, e2.contact_dissipation);
  EXPECT_EQ(e1.transfer_dissipation, e2.transfer_dissipation);
  EXPECT_EQ(e1.residual, e2.residual);
}

// Once the 2-thread run really ran on two threads (2026-12-25), this test failed in 2 of 6 runs on
// a busy machine: deterministic_sums balanced its blocks by times the threads were still writing
// (core/reduction.hpp). Each energy account is compared, not only their residual.
TEST(ThreadCount, TwoThreadsGiveTheBitsOfOne) { expect_the_bits_of_one_thread(0.0); }

// The same with the nonlocal fluidity (10 mm grains, as the study's test of the mechanism): its
// solve and the carry between points and nodes are said to give the same bits on any number of
// threads (docs/theory.md, "Nonlocal fluidity").
TEST(ThreadCount, TwoThreadsGiveTheBitsOfOneWithTheNonlocalFluidity) {
  const domain::Scene scene = domain::build_scene(collapse(2, 0.01));
  const auto* model = std::get_if<MohrCoulomb>(&scene.materials.at(0).model);
  ASSERT_TRUE(model != nullptr && nonlocal(*model)) << "the material should flow by the fluidity";
  expect_the_bits_of_one_thread(0.01);
}

}  // namespace
}  // namespace runout
