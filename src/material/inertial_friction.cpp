#include "material/inertial_friction.hpp"

#include <algorithm>
#include <cmath>

#include "material/parameter_check.hpp"

namespace runout {

double equivalent_shear_rate(const Sym3& d_eps, double dt) {
  const double mean = d_eps.trace() / 3.0;
  const Sym3 deviator{d_eps.xx - mean, d_eps.zz - mean, d_eps.xz, d_eps.yy - mean};
  const double strain = std::sqrt(2.0 * contract(deviator, deviator));
  // A step of no length has no rate (and strain / 0 would make the angle NaN, which every
  // return's test fails silently): the static angle.
  return dt > 0.0 ? strain / dt : 0.0;
}

double inertial_fraction(const InertialFriction& inertial, double shear_rate, double pressure, double density) {
  // I / (I0 + I) = gamma_dot d sqrt(rho) / (I0 sqrt(p) + gamma_dot d sqrt(rho)): finite at p = 0.
  const double driving = shear_rate * inertial.grain_diameter * std::sqrt(density);
  const double confining = inertial.reference_inertial_number * std::sqrt(std::max(pressure, 0.0));
  return driving > 0.0 ? driving / (confining + driving) : 0.0;
}

void validate(const InertialFriction& inertial) {
  constexpr const char* model = "Mohr-Coulomb";  // the model that carries these parameters
  require_parameter(inertial.grain_diameter >= 0.0 && std::isfinite(inertial.grain_diameter), model,
                    "grain diameter must be finite and >= 0 m", inertial.grain_diameter);
  require_parameter(inertial.friction_rise >= 0.0 && std::isfinite(inertial.friction_rise), model,
                    "friction rise mu_2 - mu_s must be finite and >= 0", inertial.friction_rise);
  require_parameter(inertial.reference_inertial_number > 0.0 && std::isfinite(inertial.reference_inertial_number),
                    model, "reference inertial number I0 must be finite and > 0", inertial.reference_inertial_number);
}

}  // namespace runout
