#include "material/nonlocal_fluidity.hpp"

#include <algorithm>
#include <cmath>

#include "material/angle_memo.hpp"
#include "material/parameter_check.hpp"
#include "material/principal.hpp"

namespace runout {

namespace {

struct Deviator {
  double mean = 0.0;  // trace / 3, Pa (tension positive)
  Sym3 s;
  double shear = 0.0;  // sqrt(s : s / 2)
};

Deviator deviator_of(const Sym3& sigma) {
  Deviator d;
  d.mean = sigma.trace() / 3.0;
  d.s = {sigma.xx - d.mean, sigma.zz - d.mean, sigma.xz, sigma.yy - d.mean};
  d.shear = std::sqrt(0.5 * contract(d.s, d.s));
  return d;
}

// sin and tan of the friction angle (detail::AngleMemo): a material's angle comes round at every
// point, unless it softens.
detail::AngleFunctions friction_functions(double friction_angle) {
  thread_local detail::AngleMemo memo;
  return memo(friction_angle);
}

double confinement(double mean, double cohesion, const detail::AngleFunctions& friction) {
  return -mean + cohesion / friction.tangent;
}

// sqrt(P / (rho d^2)) / b: the local fluidity's scale, g_loc = k (mu - mu_s) / mu; 1/s.
double local_rate_scale(const NonlocalFluidity& fluidity, double confinement, double density) {
  return std::sqrt(confinement / density) / (fluidity.grain_diameter * fluidity.local_slope);
}

}  // namespace

StressRatio stress_ratio(const Sym3& sigma, double cohesion, double friction_angle) {
  const Deviator d = deviator_of(sigma);
  StressRatio ratio;
  ratio.shear = d.shear;
  const detail::AngleFunctions friction = friction_functions(friction_angle);
  ratio.confinement = confinement(d.mean, cohesion, friction);
  ratio.static_mu = friction.sine;
  ratio.mu = ratio.confinement > 0.0 ? d.shear / ratio.confinement : 0.0;
  return ratio;
}

double local_fluidity(const NonlocalFluidity& fluidity, const StressRatio& ratio, double density) {
  if (ratio.confinement <= 0.0 || ratio.mu <= ratio.static_mu) return 0.0;
  return local_rate_scale(fluidity, ratio.confinement, density) * (ratio.mu - ratio.static_mu) / ratio.mu;
}

double inverse_square_length(const NonlocalFluidity& fluidity, const StressRatio& ratio) {
  const double length = fluidity.amplitude * fluidity.grain_diameter;
  return std::max(std::abs(ratio.mu - ratio.static_mu), 0.01) / (length * length);
}

std::optional<MaterialState> fluidity_return(const NonlocalFluidity& fluidity, double density, double shear_modulus,
                                             double cohesion, double friction_angle, double tension, const Sym3& trial,
                                             double eps_p, double dt, double correction) {
  const Deviator d = deviator_of(trial);
  const detail::AngleFunctions friction = friction_functions(friction_angle);
  const double P = confinement(d.mean, cohesion, friction);
  if (!(P > 0.0) || d.mean > tension) return std::nullopt;
  const double mu_s = friction.sine;
  const double k = local_rate_scale(fluidity, P, density);
  const double c = correction;
  const double tau_tr = d.shear;
  // gamma_dot_p = max(0, k max(0, mu - mu_s) + c mu): continuous, piecewise linear in tau, and
  // increasing wherever it is positive, so tau + G dt gamma_dot_p(tau) = tau_tr has one root.
  const auto rate = [&](double tau) { return std::max(0.0, k * std::max(0.0, tau / P - mu_s) + c * tau / P); };
  if (tau_tr <= 0.0) return MaterialState{trial, eps_p};
  const double a = shear_modulus * dt;
  const double tau_s = mu_s * P;
  double tau = tau_tr;
  if (rate(tau_tr) <= 0.0) {
    // No flow: the trial's deviator, within the cut-off below.
  } else if (tau_s + a * rate(tau_s) >= tau_tr) {
    // Below mu_s: only the nonlocal part flows (c > 0 here, or the rate would be 0 at tau_tr).
    tau = tau_tr / (1.0 + a * c / P);
  } else {
    tau = (tau_tr + a * k * mu_s) / (1.0 + a * (k + c) / P);
  }
  tau = std::clamp(tau, 0.0, tau_tr);
  double scale = tau / tau_tr;
  // The cut-off: the largest principal stress mean + scale s_1 at most t (s_1 > 0, the deviator's
  // largest principal value, as its trace is 0; mean <= t above).
  const double s_1 = principal_stresses(d.s)[0];
  if (d.mean + scale * s_1 > tension) scale = std::max(0.0, (tension - d.mean) / s_1);
  tau = scale * tau_tr;
  const Sym3 sigma{d.mean + scale * d.s.xx, d.mean + scale * d.s.zz, scale * d.s.xz, d.mean + scale * d.s.yy};
  return MaterialState{sigma, eps_p + (tau_tr - tau) / shear_modulus};
}

void validate(const NonlocalFluidity& fluidity) {
  constexpr const char* model = "Mohr-Coulomb";  // the model that carries these parameters
  require_parameter(fluidity.grain_diameter >= 0.0 && std::isfinite(fluidity.grain_diameter), model,
                    "nonlocal grain diameter must be finite and >= 0 m", fluidity.grain_diameter);
  require_parameter(fluidity.amplitude > 0.0 && std::isfinite(fluidity.amplitude), model,
                    "nonlocal amplitude A must be finite and > 0", fluidity.amplitude);
  require_parameter(fluidity.local_slope > 0.0 && std::isfinite(fluidity.local_slope), model,
                    "local slope b must be finite and > 0", fluidity.local_slope);
}

}  // namespace runout
