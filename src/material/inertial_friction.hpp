#pragma once
// Rate dependence of a friction angle: the mu(I) rheology of dense granular flow, its parameters and
// the inertial number of a step (docs/theory.md, "Rate-dependent friction"). The Mohr-Coulomb model
// carries the parameters and reads the angle from them (at_inertial_fraction in mohr_coulomb.hpp).
#include "material/tensor.hpp"

namespace runout {

// Jop, Forterre and Pouliquen (2006, Nature 441, 727): at a step's inertial number
// I = gamma_dot d / sqrt(p / rho), tan(phi(I)) = tan(phi) + friction_rise I / (I0 + I), for the initial
// and the residual angle alike. grain_diameter = 0: none.
struct InertialFriction {
  double grain_diameter = 0.0;               // d, m
  double friction_rise = 0.0;                // mu_2 - mu_s, -
  double reference_inertial_number = 0.279;  // I0, -
};

// The equivalent shear rate of a step, gamma_dot = sqrt(2 e : e) / dt, with e the deviator of the
// (three-dimensional, plane-strain) strain increment d_eps; 1/s. Simple shear at rate gamma_dot gives
// gamma_dot.
double equivalent_shear_rate(const Sym3& d_eps, double dt);

// I / (I0 + I) at I = shear_rate d / sqrt(p / density), p = -trace(sigma) / 3 the mean effective
// pressure, Pa: 0 at rest, 1 where p <= 0 (I infinite: no confinement, the largest friction).
double inertial_fraction(const InertialFriction& inertial, double shear_rate, double pressure, double density);

// Throws std::invalid_argument naming the parameter unless d >= 0, the rise >= 0 and I0 > 0, all finite.
void validate(const InertialFriction& inertial);

}  // namespace runout
