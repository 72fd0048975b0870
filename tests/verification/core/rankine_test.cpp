// Rankine's active earth pressure: a cohesionless Mohr-Coulomb backfill behind a smooth wall on a
// smooth base. As the wall moves away, the thrust on it falls from the at-rest value K0 rho g H^2 / 2
// to the active one, Ka rho g H^2 / 2 with Ka = (1 - sin phi) / (1 + sin phi), reached once the
// whole backfill has yielded (Terzaghi 1943, ch. 5: the active pressure is the least thrust a
// retreating wall sees).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/simulation.hpp"
#include "verification/core/lab_scene.hpp"

namespace runout {
namespace {

class Rankine : public ::testing::TestWithParam<double> {};

// What is measured, and why the least thrust rather than a time average.
// - Smooth wall and base: horizontal equilibrium of any vertical slice makes the integral of
//   sigma_xx over the height the same at every section, and yield bounds it from below by Ka
//   times the integral of sigma_zz, the weight moment rho g H^2 / 2. The thrust equals Ka only
//   when every section is at active yield at once, which a slow retreat reaches after a wall
//   movement of ~1e-5 m ((K0 - Ka) sigma_v / M times the width 0.2 m).
// - After that the backfill is a mechanism in neutral equilibrium, with no damping in the flow:
//   whatever disturbs it (the onset, the cohesionless points at the free surface) unloads parts
//   of it elastically, and since yield bounds the thrust from below every disturbance raises it.
//   A time average taken after yield is therefore biased high, and the bias does not shrink with
//   a slower wall (h = 0.01 m: +2.6 % averaged over 0.1-0.3 s at 2 mm/s, +5.9 % over 0.1-0.6 s at
//   0.5 mm/s). The least thrust of the retreat is the active thrust: the thrust falls smoothly
//   to it (with the wall still, the backfill's kinetic energy stays ~1e-10 J/m, no ringing).
// - The wall force (the change of the material's normal momentum across the wall) agrees with
//   the section thrust from the point stresses, -sum V_p sigma_xx,p / width, to 0.3 %: the
//   measure is the stress of the backfill, not an artefact of the wall's accounting.
// - Wall speed 1 mm/s, reached over 0.1 s: the dynamic undershoot of the minimum scales with the
//   speed (h = 0.01 m: -0.51 % at 2 mm/s, -0.13 % at 1 mm/s, +0.05 % at 0.5 mm/s). The wall
//   node's velocity is imposed while its grid line stays put; by t = 0.08 s it has moved
//   ~3e-5 m, 0.006 h, so the image taken at the grid line is exact to that.
// Measured: Ka = 0.3329 (-0.13 %) at h = 0.01 m and 0.3377 (+1.3 %) at h = 0.005 m, the minimum
// at t = 0.049 and 0.048 s. Tolerance: the 3 %.
TEST_P(Rankine, LeastThrustOnARetreatingSmoothWallIsActive) {
  const double h = GetParam();
  const double width = 0.2, height = 0.2, density = 2000.0, g = 9.81, phi_deg = 30.0;
  auto scene = testing::block_scene(testing::mohr_coulomb_material(density, 1.0e7, 0.3, 0.0, phi_deg), h,
                                    static_cast<int>(std::lround(0.3 / h)), static_cast<int>(std::lround(0.24 / h)),
                                    0.0, width, height);
  scene.config.initial.method = config::InitialStress::k0;
  scene.config.initial.relaxation_tolerance = 1e-4;
  scene.walls = {testing::mirror_wall("back", 0, 0.0, +1), testing::contact_wall("wall", 0, width, -1, 0.0),
                 testing::contact_wall("base", 1, 0.0, +1, 0.0)};
  core::Simulation simulation(scene);
  simulation.form_initial_state();
  const core::WallState* wall = testing::wall_state(simulation, "wall");
  ASSERT_NE(wall, nullptr);
  const double weight_moment = 0.5 * density * g * height * height;
  const double speed = 1e-3, ramp = 0.1, end = 0.08;
  double least_thrust = std::numeric_limits<double>::infinity();
  double time_of_least = 0.0;
  double section_thrust_at_least = 0.0;
  double first_thrust = 0.0;
  while (simulation.time() < end) {
    simulation.wall("wall").normal_velocity = -speed * std::min(1.0, simulation.time() / ramp);
    simulation.step();
    if (first_thrust == 0.0) first_thrust = wall->normal_force;
    if (wall->normal_force < least_thrust) {
      least_thrust = wall->normal_force;
      time_of_least = simulation.time();
      const auto& points = simulation.points();
      double stress_area = 0.0;
      for (std::size_t p = 0; p < points.size(); ++p) stress_area += points.volume(p) * points.sigma[p].xx;
      section_thrust_at_least = -stress_area / width;
    }
  }
  const double phi = phi_deg * M_PI / 180.0;
  const double k0 = 1.0 - std::sin(phi);
  const double ka = (1.0 - std::sin(phi)) / (1.0 + std::sin(phi));
  const double measured_ka = least_thrust / weight_moment;
  RecordProperty("measured_Ka", std::to_string(measured_ka));
  RecordProperty("time_of_least_thrust_s", std::to_string(time_of_least));
  // Before the wall moves the thrust is the K0 state's (first-order discretisation error of the
  // self-weight stress, ~1 % at H/h = 20; ElasticColumn).
  EXPECT_NEAR(first_thrust / weight_moment, k0, 0.01 * k0);
  // The least thrust came before the end: the thrust fell to it and rose again, so the backfill
  // was fully active, not still on its way down.
  EXPECT_LT(time_of_least, 0.9 * end);
  EXPECT_NEAR(measured_ka, ka, 0.03 * ka);
  // The wall's force is the backfill's stress (argued above; 1 % for the wall's inertia and the
  // part of the block beyond the wall's stencil that carries it dynamically).
  EXPECT_NEAR(section_thrust_at_least, least_thrust, 0.01 * least_thrust);
}

INSTANTIATE_TEST_SUITE_P(TwoCellSizes, Rankine, ::testing::Values(0.01, 0.005));

}  // namespace
}  // namespace runout
