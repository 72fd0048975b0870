#pragma once
// What the tests of the rate-dependent models share (inertial_friction_test.cpp,
// nonlocal_fluidity_test.cpp): the step collapse's granular material, and steady simple shear by the
// steps of the core. Each test derives its own closed form.
#include "material/material.hpp"

#include <numbers>

namespace runout::steady_shear {

constexpr double degree = std::numbers::pi / 180.0;
constexpr double E = 10e6;
constexpr double nu = 0.3;
constexpr double cohesion = 1.0;    // Pa, the step collapse's
constexpr double density = 1500.0;  // kg/m3
constexpr double phi = 30.0 * degree;

inline MohrCoulomb sand() { return make_mohr_coulomb(E, nu, cohesion, phi, 0.0, 0.0); }

// The state after `steps` steps of simple shear at rate gamma_dot (d_eps = (0, 0, gamma_dot dt / 2, 0),
// 1e-3 of shear a step) from the isotropic effective stress -p0, each step's update taking the
// nonlocal fluidity's correction `correction` (1/s; ignored by a material without the fluidity).
inline MaterialState simple_shear(const ConstitutiveModel& model, double gamma_dot, double p0, int steps,
                                  double correction = 0.0) {
  const double dt = 1e-3 / gamma_dot;
  MaterialState state{{-p0, -p0, 0.0, -p0}, 0.0};
  double opening = 0.0;
  for (int step = 0; step < steps; ++step) {
    const OpeningUpdate next =
        update_with_opening(model, density, state, opening, {0.0, 0.0, 0.5 * gamma_dot * dt, 0.0}, dt, correction);
    state = next.state;
    opening = next.opening;
  }
  return state;
}

}  // namespace runout::steady_shear
