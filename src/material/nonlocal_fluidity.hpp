#pragma once
// The nonlocal granular fluidity of Kamrin and Koval (2012, Phys. Rev. Lett. 108, 178301), as
// Henann and Kamrin (2013, PNAS 110, 6730) write it for a continuum (docs/theory.md, "Nonlocal
// fluidity"). The plastic shear rate is gamma_dot_p = g mu, with mu = tau / P the stress ratio and
// g the fluidity, 1/s, which obeys
//   g - xi^2 laplacian(g) = g_loc,   g_loc = sqrt(P / (rho d^2)) (mu - mu_s) / (b mu) for mu > mu_s, else 0,
//   xi = A d / sqrt(|mu - mu_s|).
// Far from any gradient g = g_loc, the local law mu = mu_s + b I (I = gamma_dot d / sqrt(P / rho)).
// Near a flowing zone, material below mu_s creeps: the flow has a width of its own, some xi, which
// a rate-independent material (and the local mu(I) law) leaves to the grid.
//
// The Mohr-Coulomb model carries these parameters; its friction and cohesion give mu_s and P. The
// grid solves for g (core/fluidity.hpp); a point's update takes its local part g_loc at the new
// stress, implicitly, and the rest, g - g_loc, from the grid (update_with_fluidity below).
#include "material/material_state.hpp"
#include "material/tensor.hpp"

#include <optional>

namespace runout {

struct NonlocalFluidity {
  double grain_diameter = 0.0;  // d, m; 0: none
  double amplitude = 0.48;      // A, -: the cooperativity length xi = A d / sqrt(|mu - mu_s|)
  double local_slope = 0.9377;  // b, -: the local law mu = mu_s + b I
};

// The stress ratio of a stress: tau = sqrt(s : s / 2) (s the deviator, three-dimensional), the
// confinement P = p + c cot(phi) (p = -trace / 3, tension positive), mu = tau / P, and the static
// ratio mu_s = sin(phi): a plane-strain flow at constant volume (s_yy = 0) has tau and p the
// in-plane maximum shear and mean stress, and its Mohr-Coulomb strength tau = P sin(phi) (Davis 1968
// at psi = 0). P <= 0: not confined, no ratio (mu = 0).
struct StressRatio {
  double shear = 0.0;        // tau, Pa
  double confinement = 0.0;  // P, Pa
  double mu = 0.0;
  double static_mu = 0.0;    // mu_s
};
StressRatio stress_ratio(const Sym3& sigma, double cohesion, double friction_angle);

// g_loc at a stress ratio, 1/s (0 where mu <= mu_s or P <= 0); density in kg/m3.
double local_fluidity(const NonlocalFluidity& fluidity, const StressRatio& ratio, double density);

// 1 / xi^2, 1/m2, with |mu - mu_s| taken at least 0.01: xi at most 10 A d, so that a zone at mu_s
// (where xi diverges) still has a length.
double inverse_square_length(const NonlocalFluidity& fluidity, const StressRatio& ratio);

// The deviatoric update of a step dt at fluidity g = max(0, g_loc(mu_new) + correction), solved
// exactly: from the elastic trial (shear tau_tr, deviator s_tr), tau_new + G dt gamma_dot_p(tau_new) =
// tau_tr with gamma_dot_p = g mu (piecewise linear in tau_new), s_new = s_tr tau_new / tau_tr, the mean
// stress unchanged (flow at constant volume). Where that puts the largest principal stress beyond the
// tension cut-off t, the deviator is scaled down further, along s_tr, until it is at t: the flow
// there is as fast as it must be to keep the stress within the cut-off (in simple shear mu at most
// 1 + (t - c cot(phi)) / P, P including c cot(phi)). The equivalent plastic strain grows by (tau_tr - tau_new) / G. `trial` is the elastic
// trial stress; `shear_modulus` G and `tension` t in Pa; cohesion and friction as for stress_ratio.
// None where the trial is not confined (P <= 0) or its mean stress is beyond t: no deviator keeps it
// within the cut-off, and the Mohr-Coulomb return (to the cut-off and its apex) takes the step.
std::optional<MaterialState> fluidity_return(const NonlocalFluidity& fluidity, double density, double shear_modulus,
                                             double cohesion, double friction_angle, double tension, const Sym3& trial,
                                             double eps_p, double dt, double correction);

// Throws std::invalid_argument naming the parameter unless d >= 0, A > 0 and b > 0, all finite.
void validate(const NonlocalFluidity& fluidity);

}  // namespace runout
