#include "material/mohr_coulomb.hpp"

#include "material/angle_memo.hpp"
#include "material/dual.hpp"
#include "material/linear_elastic.hpp"
#include "material/parameter_check.hpp"
#include "material/principal.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace runout {

namespace {

using detail::Dual;
using detail::larger_of;
using detail::smaller_of;
using detail::value_of;

template <class Scalar>
using Principal = std::array<Scalar, 3>;  // sorted, sigma_1 >= sigma_2 >= sigma_3

// Isotropic elasticity in principal stress space: D = lambda 1 1^T + 2 G I.
struct Elasticity {
  double lambda;
  double two_g;
};

Elasticity elasticity_of(const MohrCoulomb& m) {
  const double two_g = m.youngs_modulus / (1.0 + m.poisson_ratio);  // 2G = E / (1 + nu)
  return {two_g * m.poisson_ratio / (1.0 - 2.0 * m.poisson_ratio), two_g};  // lambda = 2G nu / (1 - 2 nu)
}

// sin and cos of a material's own angle (detail::AngleMemo). Only the initial and residual angles
// go in: angles inside the softening range vary from point to point and would only evict them.
detail::AngleFunctions material_angle_functions(double angle) {
  thread_local detail::AngleMemo memo;
  return memo(angle);
}

bool softens(const MohrCoulomb& m) { return m.softening_plastic_strain > 0.0; }

// The strength at one plastic strain in the form the return uses.
template <class Scalar>
struct Strength {
  Scalar sin_phi;
  Scalar cohesion_term;  // k = 2 c cos(phi)
  Scalar sin_psi;
  Scalar tension;        // t = min(tension_cutoff, c cot(phi))
};

// Linear softening from the initial values at eps_p = 0 to the residual ones at the reference
// strain, constant beyond.
template <class Scalar>
Scalar softening_fraction(const MohrCoulomb& m, const Scalar& eps_p) {
  if (!softens(m) || value_of(eps_p) <= 0.0) return Scalar(0.0);
  if (value_of(eps_p) >= m.softening_plastic_strain) return Scalar(1.0);
  return eps_p / m.softening_plastic_strain;
}

// c, phi and psi at an equivalent plastic strain (in Pa and rad), and how far softening has
// taken them from the initial values to the residual ones.
template <class Scalar>
struct Softened {
  Scalar fraction;
  Scalar cohesion;
  Scalar friction_angle;
  Scalar dilatancy_angle;
};

template <class Scalar>
Softened<Scalar> softened(const MohrCoulomb& m, const Scalar& eps_p) {
  const Scalar fraction = softening_fraction(m, eps_p);
  return {fraction, m.cohesion + (m.residual_cohesion - m.cohesion) * fraction,
          m.friction_angle + (m.residual_friction_angle - m.friction_angle) * fraction,
          m.dilatancy_angle + (m.residual_dilatancy_angle - m.dilatancy_angle) * fraction};
}

template <class Scalar>
Strength<Scalar> strength_of(const MohrCoulomb& m, const Scalar& eps_p) {
  using detail::sine_and_cosine;
  using std::sin;
  const Softened<Scalar> at = softened(m, eps_p);
  const Scalar& fraction = at.fraction;
  const Scalar& cohesion = at.cohesion;
  const Scalar& phi = at.friction_angle;
  const Scalar& psi = at.dilatancy_angle;
  const bool psi_zero = m.dilatancy_angle == 0.0 && m.residual_dilatancy_angle == 0.0;  // the usual case
  Strength<Scalar> s;
  Scalar cos_phi;
  if constexpr (std::is_same_v<Scalar, double>) {
    if (fraction == 0.0 || fraction == 1.0) {
      const detail::AngleFunctions friction = material_angle_functions(phi);
      s.sin_phi = friction.sine;
      cos_phi = friction.cosine;
      s.sin_psi = psi_zero ? 0.0 : material_angle_functions(psi).sine;
    } else {
      sine_and_cosine(phi, s.sin_phi, cos_phi);
      s.sin_psi = psi_zero ? 0.0 : sin(psi);
    }
  } else {
    sine_and_cosine(phi, s.sin_phi, cos_phi);
    s.sin_psi = psi_zero ? Scalar(0.0) : sin(psi);
  }
  const Scalar cohesion_cos_phi = cohesion * cos_phi;
  s.cohesion_term = 2.0 * cohesion_cos_phi;
  s.tension = Scalar(m.tension_cutoff);
  if (value_of(s.sin_phi) > 0.0) s.tension = smaller_of(s.tension, Scalar(cohesion_cos_phi / s.sin_phi));
  return s;
}

template <class Scalar>
bool admissible(const Principal<Scalar>& s, const Strength<Scalar>& st) {
  const double f = value_of((1.0 + st.sin_phi) * s[0] - (1.0 - st.sin_phi) * s[2] - st.cohesion_term);
  return f <= 0.0 && value_of(s[0]) <= value_of(st.tension);
}

template <class Scalar>
struct PrincipalReturn {
  Principal<Scalar> stress;
  ReturnRegion region;
};

// The return of a sorted trial stress to the admissible set at a fixed strength (perfect
// plasticity), in principal stresses. Every yield surface is a plane here, so each candidate
// return (one region of the table in docs/theory.md) is a closed-form solve of at most two
// equations. Flows, as stress-space directions of trial - sigma: D n for the Mohr-Coulomb planes
// (n the gradient of the potential with psi), and the principal axis e_i itself for the cut-off
// sigma_i = t, so that the cut-off truncates the offending principal stress and leaves the others
// (docs/theory.md gives the reasons). A candidate is accepted when its multipliers are >= 0 and
// its stress lies on its own facet of the admissible set (ordering and bounds), which is the same
// as the trial lying in its region; the regions tile principal stress space when
// (1 + 2 nu) sin(psi) < 1 - 2 nu (validate() demands it), so the first candidate accepted is the
// return. The order only saves time: the frequent returns first.
// tolerance: stress, the slack in those acceptance tests (rounding), after which the stress is
// clamped exactly onto the admissible set.
template <class Scalar>
PrincipalReturn<Scalar> return_to_admissible(const Principal<Scalar>& tr, const Strength<Scalar>& st,
                                             const Elasticity& el, double tolerance) {
  const Scalar& sin_phi = st.sin_phi;
  const Scalar& k = st.cohesion_term;
  const Scalar& sin_psi = st.sin_psi;
  const Scalar& t = st.tension;
  const Scalar p_phi = 1.0 + sin_phi;
  const Scalar q_phi = 1.0 - sin_phi;
  const Scalar p_psi = 1.0 + sin_psi;
  const Scalar q_psi = 1.0 - sin_psi;
  const double lambda = el.lambda;
  const double two_g = el.two_g;
  const auto v = [](const Scalar& x) { return value_of(x); };

  // sigma_3 on the Mohr-Coulomb plane for a given sigma_1, and where the plane meets sigma_1 = t.
  const auto mohr_coulomb_minor = [&](const Scalar& major) { return (p_phi * major - k) / q_phi; };
  const Scalar s_star = mohr_coulomb_minor(t);

  // Exact placement on the admissible set after a candidate is accepted within the tolerance:
  // sigma_1 <= t, ordered, on or inside the Mohr-Coulomb plane. Each step moves the stress by no
  // more than the tolerance; the derivative is that of the branch taken.
  const auto clamp = [&](Principal<Scalar> s, ReturnRegion region) {
    s[0] = smaller_of(s[0], t);
    s[1] = smaller_of(s[1], s[0]);
    s[2] = smaller_of(s[2], s[1]);
    s[2] = larger_of(s[2], mohr_coulomb_minor(s[0]));
    s[1] = larger_of(s[1], s[2]);
    return PrincipalReturn<Scalar>{s, region};
  };

  const Scalar f13 = p_phi * tr[0] - q_phi * tr[2] - k;
  if (v(f13) <= 0.0 && v(tr[0]) <= v(t)) return {tr, ReturnRegion::elastic};

  // Apex, first because separated material is frequent: every trial principal stress at or above
  // the cut-off, all three are cut to it. (When t = c cot(phi) the Mohr-Coulomb flows join in at
  // the apex and its region is larger; the rest of it is caught below.)
  const Principal<Scalar> apex_point{t, t, t};
  if (v(tr[2]) >= v(t) - tolerance) return {apex_point, ReturnRegion::apex};

  // D n for the Mohr-Coulomb flow directions n13 = (1 + sin psi, 0, -(1 - sin psi)) and its
  // permutations n23 (edge sigma_1 = sigma_2) and n12 (edge sigma_2 = sigma_3):
  // D n13 = (A, B, C) with A = 2 lambda sin psi + 2G (1 + sin psi), B = 2 lambda sin psi,
  // C = 2 lambda sin psi - 2G (1 - sin psi) (< 0 under the condition on psi above).
  const Scalar dn_major = 2.0 * lambda * sin_psi + two_g * p_psi;
  const Scalar dn_middle = 2.0 * lambda * sin_psi;
  const Scalar dn_minor = 2.0 * lambda * sin_psi - two_g * q_psi;
  // a13 . D n13 = 4 G (1 + sin phi sin psi / 3) + 4 K sin phi sin psi (de Souza Neto et al. 2008, Box 8.4)
  const Scalar main_modulus = 4.0 * lambda * sin_phi * sin_psi + 2.0 * two_g * (1.0 + sin_phi * sin_psi);

  // Main plane (de Souza Neto et al. 2008, Box 8.4): one multiplier from f13 = 0.
  if (v(f13) > 0.0) {
    const Scalar multiplier = f13 / main_modulus;
    Principal<Scalar> s{tr[0] - multiplier * dn_major, tr[1] - multiplier * dn_middle,
                        tr[2] - multiplier * dn_minor};
    if (v(s[0]) >= v(s[1]) - tolerance && v(s[1]) >= v(s[2]) - tolerance && v(s[0]) <= v(t) + tolerance) {
      s[2] = mohr_coulomb_minor(smaller_of(s[0], t));
      return clamp(s, ReturnRegion::main_plane);
    }
  }

  // Cut-off plane sigma_1 = t, inside the cone: sigma_1 is cut, sigma_2 and sigma_3 kept.
  if (v(tr[0]) > v(t) && v(tr[1]) <= v(t) + tolerance && v(tr[2]) >= v(s_star) - tolerance) {
    return clamp({t, tr[1], tr[2]}, ReturnRegion::tension_plane);
  }

  // Mohr-Coulomb edges (de Souza Neto et al. 2008, Box 8.5): two multipliers from
  // [main, coupling; coupling, main] (gamma_a, gamma_b) = (f13, f_b).
  const double multiplier_tolerance = tolerance / two_g;
  {
    // sigma_1 = sigma_2: f23 = (1 + sin phi) sigma_2 - (1 - sin phi) sigma_3 - k, a23 . D n13 = coupling.
    const Scalar f23 = p_phi * tr[1] - q_phi * tr[2] - k;
    const Scalar coupling = 4.0 * lambda * sin_phi * sin_psi + two_g * q_phi * q_psi;
    const Scalar determinant = main_modulus * main_modulus - coupling * coupling;
    const Scalar gamma_a = (main_modulus * f13 - coupling * f23) / determinant;
    const Scalar gamma_b = (main_modulus * f23 - coupling * f13) / determinant;
    if (v(gamma_a) >= -multiplier_tolerance && v(gamma_b) >= -multiplier_tolerance) {
      // D n13 + D n23 has (A + B) on sigma_1 and sigma_2: their mean after the return.
      const Scalar major = 0.5 * (tr[0] + tr[1]) - 0.5 * (gamma_a + gamma_b) * (dn_major + dn_middle);
      if (v(major) <= v(t) + tolerance) {
        return clamp({major, major, mohr_coulomb_minor(smaller_of(major, t))},
                     ReturnRegion::edge_triaxial_compression);
      }
    }
  }
  {
    // sigma_2 = sigma_3: f12 = (1 + sin phi) sigma_1 - (1 - sin phi) sigma_2 - k.
    const Scalar f12 = p_phi * tr[0] - q_phi * tr[1] - k;
    const Scalar coupling = 4.0 * lambda * sin_phi * sin_psi + two_g * p_phi * p_psi;
    const Scalar determinant = main_modulus * main_modulus - coupling * coupling;
    const Scalar gamma_a = (main_modulus * f13 - coupling * f12) / determinant;
    const Scalar gamma_c = (main_modulus * f12 - coupling * f13) / determinant;
    if (v(gamma_a) >= -multiplier_tolerance && v(gamma_c) >= -multiplier_tolerance) {
      // D n13 + D n12 has (B + C) on sigma_2 and sigma_3.
      const Scalar minor = 0.5 * (tr[1] + tr[2]) - 0.5 * (gamma_a + gamma_c) * (dn_middle + dn_minor);
      const Scalar major = (q_phi * minor + k) / p_phi;
      if (v(major) <= v(t) + tolerance) {
        return clamp({major, minor, minor}, ReturnRegion::edge_triaxial_extension);
      }
    }
  }

  // With t = c cot(phi) the cut-off meets the cone only at its apex: every corner is the apex.
  if (v(s_star) >= v(t) - tolerance) return {apex_point, ReturnRegion::apex};

  // Cut-off edge sigma_1 = sigma_2 = t: both cut, sigma_3 kept.
  if (v(tr[1]) >= v(t) - tolerance && v(tr[2]) <= v(t) + tolerance && v(tr[2]) >= v(s_star) - tolerance) {
    return clamp({t, t, tr[2]}, ReturnRegion::tension_edge);
  }

  // Corner line sigma_1 = t, sigma_3 = s* (main plane and cut-off): trial - gamma_a D n13 - gamma_t e1;
  // its sigma_3 row gives gamma_a, its sigma_1 row gamma_t.
  {
    const Scalar gamma_a = (tr[2] - s_star) / dn_minor;
    const Scalar gamma_t = tr[0] - t - gamma_a * dn_major;
    if (v(gamma_a) >= -multiplier_tolerance && v(gamma_t) >= -tolerance) {
      const Scalar middle = tr[1] - gamma_a * dn_middle;
      if (v(middle) <= v(t) + tolerance && v(middle) >= v(s_star) - tolerance) {
        return clamp({t, middle, s_star}, ReturnRegion::tension_main_corner);
      }
    }
  }

  // Corner points: trial - point must lie in the cone of the flows of the planes that meet there.
  {
    // (t, t, s*): generators D n13 = (A, B, C), D n23 = (B, A, C), e2, e1 in cyclic order; the
    // inequalities are the cone's facets (cross products of neighbouring generators).
    const double excess_1 = v(tr[0] - t);
    const double excess_2 = v(tr[1] - t);
    const double excess_3 = v(tr[2] - s_star);
    const double a = v(dn_major);
    const double b = v(dn_middle);
    const double c = v(dn_minor);
    if (excess_3 <= tolerance && -c * excess_1 + b * excess_3 >= -tolerance * a &&
        -c * excess_2 + b * excess_3 >= -tolerance * a &&
        -c * (excess_1 + excess_2) + (a + b) * excess_3 >= -tolerance * a) {
      return {Principal<Scalar>{t, t, s_star}, ReturnRegion::tension_compression_corner};
    }
  }
  {
    // (t, s*, s*): trial - point = gamma_a D n13 + gamma_c D n12 + gamma_t e1, D n12 = (A, C, B);
    // the sigma_2 and sigma_3 rows give [B, C; C, B] (gamma_a, gamma_c), the sigma_1 row gamma_t.
    const double excess_1 = v(tr[0] - t);
    const double excess_2 = v(tr[1] - s_star);
    const double excess_3 = v(tr[2] - s_star);
    const double b = v(dn_middle);
    const double c = v(dn_minor);
    const double determinant = b * b - c * c;
    const double gamma_a = (b * excess_2 - c * excess_3) / determinant;
    const double gamma_c = (b * excess_3 - c * excess_2) / determinant;
    const double gamma_t = excess_1 - v(dn_major) * (gamma_a + gamma_c);
    if (gamma_a >= -multiplier_tolerance && gamma_c >= -multiplier_tolerance && gamma_t >= -tolerance) {
      return {Principal<Scalar>{t, s_star, s_star}, ReturnRegion::tension_extension_corner};
    }
  }
  // Only rounding at a region boundary gets here: the hydrostatic point is always admissible.
  return {apex_point, ReturnRegion::apex};
}

// Increment of the equivalent plastic strain: sqrt(2 de_p : de_p) with de_p the deviator of the
// plastic strain increment D^-1 (trial - sigma) = dev(trial - sigma) / (2G) + volumetric part; in
// simple shear it equals the plastic engineering shear strain (docs/theory.md).
template <class Scalar>
Scalar equivalent_plastic_strain_increment(const Principal<Scalar>& tr, const Principal<Scalar>& s,
                                           const Elasticity& el) {
  using std::sqrt;
  const Principal<Scalar> d{tr[0] - s[0], tr[1] - s[1], tr[2] - s[2]};
  const Scalar mean = (d[0] + d[1] + d[2]) / 3.0;
  const Scalar e0 = d[0] - mean;
  const Scalar e1 = d[1] - mean;
  const Scalar e2 = d[2] - mean;
  return sqrt(2.0 * (e0 * e0 + e1 * e1 + e2 * e2)) / el.two_g;
}

template <class Scalar>
Principal<Scalar> as_scalar(const Principal<double>& s) {
  return {Scalar(s[0]), Scalar(s[1]), Scalar(s[2])};
}

struct PlasticSolution {
  Principal<double> stress;
  double eps_p;
  ReturnRegion region;
  bool softening_active;  // eps_p solved for inside the softening range (strength depends on it)
};

// Rounding slack of the acceptance tests: a few hundred ulps of the largest stress involved.
double return_tolerance(const Principal<double>& tr, double cohesion_term) {
  return 1e-13 * (cohesion_term + std::abs(tr[0]) + std::abs(tr[2]));
}

Sym3 trial_stress(const Elasticity& el, const Sym3& sigma, const Sym3& d_eps) {
  const double volumetric = el.lambda * d_eps.trace();
  return {sigma.xx + (volumetric + el.two_g * d_eps.xx), sigma.zz + (volumetric + el.two_g * d_eps.zz),
          sigma.xz + el.two_g * d_eps.xz, sigma.yy + (volumetric + el.two_g * d_eps.yy)};
}

// The plastic return with the strength at the plastic strain it produces. Without softening (or
// once past the reference strain) the strength is fixed and one return does. Otherwise the new
// eps solves the scalar equation R(eps) = eps_n + h(eps) - eps = 0, h the equivalent plastic strain
// increment of the return at strength(eps); R(eps_n) = h >= 0, so either R(eps_ref) >= 0 and the
// solution lies beyond the reference strain, or a root is bracketed in [eps_n, eps_ref), found by
// Newton (slope from a dual evaluation) safeguarded by bisection, at most max_iterations steps.
// The stress returned is always admissible at the strength of the eps_p returned with it.
PlasticSolution solve_plastic(const MohrCoulomb& m, const Elasticity& el, const Principal<double>& tr,
                              double eps_n, const Strength<double>& strength_n) {
  const double eps_ref = m.softening_plastic_strain;
  if (!softens(m) || eps_n >= eps_ref) {
    const double tolerance = return_tolerance(tr, strength_n.cohesion_term);
    const PrincipalReturn<double> r = return_to_admissible(tr, strength_n, el, tolerance);
    return {r.stress, eps_n + equivalent_plastic_strain_increment(tr, r.stress, el), r.region, false};
  }
  {
    const Strength<double> residual = strength_of(m, eps_ref);
    const PrincipalReturn<double> r = return_to_admissible(tr, residual, el, return_tolerance(tr, residual.cohesion_term));
    const double eps = eps_n + equivalent_plastic_strain_increment(tr, r.stress, el);
    if (eps >= eps_ref) return {r.stress, eps, r.region, false};
  }
  using Dual1 = Dual<1>;
  constexpr int max_iterations = 60;
  const double residual_tolerance = 1e-14 * eps_ref;
  const Principal<Dual1> trial = as_scalar<Dual1>(tr);
  double lower = eps_n;
  double upper = eps_ref;
  double eps = eps_n;
  PlasticSolution last{};
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    const Dual1 eps_dual = Dual1::seeded(eps, 0);
    const Strength<Dual1> st = strength_of(m, eps_dual);
    const double tolerance = return_tolerance(tr, st.cohesion_term.value);
    const PrincipalReturn<Dual1> r = return_to_admissible(trial, st, el, tolerance);
    const Dual1 residual = eps_n + equivalent_plastic_strain_increment(trial, r.stress, el) - eps_dual;
    last = {{r.stress[0].value, r.stress[1].value, r.stress[2].value}, eps, r.region, true};
    if (std::abs(residual.value) <= residual_tolerance) break;
    (residual.value > 0.0 ? lower : upper) = eps;
    if (upper - lower <= residual_tolerance) break;
    const double slope = residual.grad[0];
    double next = slope < 0.0 ? eps - residual.value / slope : 0.5 * (lower + upper);
    if (!(next > lower && next < upper)) next = 0.5 * (lower + upper);
    eps = next;
  }
  return last;
}

// d sigma_new / d sigma_trial for the plane-strain tensor in the order (xx, zz, xz, yy), from the
// derivatives of the sorted principal values, principal_jacobian(i, j) = d sigma_i / d trial_j.
// The eigenvectors are kept; the in-plane block is sigma = m' I + rho (in-plane trial deviator)
// with rho = r' / r (docs/theory.md), whose derivative carries the change of direction.
Eigen::Matrix4d tensor_jacobian(const PrincipalDecomposition& trial, const Principal<double>& returned,
                                const Eigen::Matrix3d& principal_jacobian, double radius_floor) {
  const int a = trial.in_plane_major_index();
  const int b = trial.in_plane_minor_index();
  const int y = trial.out_of_plane_index;
  const double r = trial.radius;
  const double d = trial.half_difference;
  const double xz = trial.shear;
  const bool distinct = r > radius_floor;
  // Derivatives of (m, d, xz, r, yy) of the trial with respect to (xx, zz, xz, yy).
  const Eigen::RowVector4d dm(0.5, 0.5, 0.0, 0.0);
  const Eigen::RowVector4d dd(0.5, -0.5, 0.0, 0.0);
  const Eigen::RowVector4d dxz(0.0, 0.0, 1.0, 0.0);
  const Eigen::RowVector4d dyy(0.0, 0.0, 0.0, 1.0);
  const Eigen::RowVector4d dr = distinct ? Eigen::RowVector4d((d * dd + xz * dxz) / r) : Eigen::RowVector4d::Zero();
  // Rows: d(sorted trial value) / d(tensor component).
  Eigen::Matrix<double, 3, 4> d_trial;
  d_trial.row(a) = dm + dr;
  d_trial.row(b) = dm - dr;
  d_trial.row(y) = dyy;
  const Eigen::Matrix<double, 3, 4> d_returned = principal_jacobian * d_trial;
  const Eigen::RowVector4d d_mean = 0.5 * (d_returned.row(a) + d_returned.row(b));
  const Eigen::RowVector4d d_half_gap = 0.5 * (d_returned.row(a) - d_returned.row(b));
  double rho = 0.0;
  Eigen::RowVector4d d_rho = Eigen::RowVector4d::Zero();
  if (distinct) {
    rho = 0.5 * (returned[a] - returned[b]) / r;
    d_rho = (d_half_gap - rho * dr) / r;
  } else {
    // r -> 0: rho -> d r' / d r (an isotropic map keeps an equal pair equal, so r' is linear in r).
    rho = 0.5 * (principal_jacobian(a, a) - principal_jacobian(a, b) - principal_jacobian(b, a) +
                 principal_jacobian(b, b));
  }
  Eigen::Matrix4d jacobian;
  jacobian.row(0) = d_mean + rho * dd + d * d_rho;
  jacobian.row(1) = d_mean - rho * dd - d * d_rho;
  jacobian.row(2) = rho * dxz + xz * d_rho;
  jacobian.row(3) = d_returned.row(y);
  return jacobian;
}

// The principal Jacobian of the converged return, by one dual evaluation seeded on the three trial
// values and eps_p; with softening active eps_p itself moves with the trial:
// d eps / d trial = (dh / d trial) / (1 - dh / d eps), from differentiating R(trial, eps) = 0.
Eigen::Matrix3d principal_jacobian(const MohrCoulomb& m, const Elasticity& el, const Principal<double>& tr,
                                   double eps_n, const PlasticSolution& solution) {
  using Dual4 = Dual<4>;
  const Principal<Dual4> trial{Dual4::seeded(tr[0], 0), Dual4::seeded(tr[1], 1), Dual4::seeded(tr[2], 2)};
  const Dual4 eps = solution.softening_active ? Dual4::seeded(solution.eps_p, 3) : Dual4(solution.eps_p);
  const Strength<Dual4> st = strength_of(m, eps);
  const double tolerance = return_tolerance(tr, st.cohesion_term.value);
  const PrincipalReturn<Dual4> r = return_to_admissible(trial, st, el, tolerance);
  Eigen::Matrix3d jacobian;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) jacobian(i, j) = r.stress[i].grad[j];
  }
  if (solution.softening_active) {
    const Dual4 h = equivalent_plastic_strain_increment(trial, r.stress, el);
    const double slope = 1.0 - h.grad[3];
    if (std::abs(slope) > 1e-12) {
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) jacobian(i, j) += r.stress[i].grad[3] * h.grad[j] / slope;
      }
    }
  }
  return jacobian;
}

}  // namespace

MohrCoulomb make_mohr_coulomb(double youngs_modulus, double poisson_ratio, double cohesion, double friction_angle,
                              double dilatancy_angle, double tension_cutoff) {
  const MohrCoulomb model{youngs_modulus, poisson_ratio, cohesion,       friction_angle, dilatancy_angle,
                          cohesion,       friction_angle, dilatancy_angle, 0.0,           tension_cutoff, {},
                          {}};
  validate(model);
  return model;
}

MohrCoulomb with_softening(MohrCoulomb model, double residual_cohesion, double residual_friction_angle,
                           double residual_dilatancy_angle, double softening_plastic_strain) {
  model.residual_cohesion = residual_cohesion;
  model.residual_friction_angle = residual_friction_angle;
  model.residual_dilatancy_angle = residual_dilatancy_angle;
  model.softening_plastic_strain = softening_plastic_strain;
  validate(model);
  return model;
}

MohrCoulomb with_inertial_friction(MohrCoulomb model, const InertialFriction& inertial) {
  model.inertial = inertial;
  validate(model);
  return model;
}

MohrCoulomb with_nonlocal_fluidity(MohrCoulomb model, const NonlocalFluidity& nonlocal) {
  model.nonlocal = nonlocal;
  validate(model);
  return model;
}

MaterialState update_with_fluidity(const MohrCoulomb& model, double density, const MaterialState& state,
                                   const Sym3& d_eps, double dt, double correction) {
  if (!nonlocal(model)) return update(model, state, d_eps);
  const Elasticity el = elasticity_of(model);
  const Sym3 trial = trial_stress(el, state.sigma, d_eps);
  const StrengthAt at = strength_at(model, state.eps_p);
  const std::optional<MaterialState> flowed =
      fluidity_return(model.nonlocal, density, shear_modulus(model), at.cohesion, at.friction_angle,
                      effective_tension_cutoff(model, state.eps_p), trial, state.eps_p, dt, correction);
  return flowed ? *flowed : update(model, state, d_eps);
}

MohrCoulomb at_inertial_fraction(const MohrCoulomb& model, double fraction) {
  if (fraction == 0.0) return model;  // at rest: the material's own angles (and their remembered sines)
  const double rise = model.inertial.friction_rise * fraction;
  MohrCoulomb at_rate = model;
  at_rate.friction_angle = std::atan(std::tan(model.friction_angle) + rise);
  // Without softening the residual angle is the initial one: the same value, computed once.
  at_rate.residual_friction_angle = model.residual_friction_angle == model.friction_angle
                                        ? at_rate.friction_angle
                                        : std::atan(std::tan(model.residual_friction_angle) + rise);
  return at_rate;
}

namespace {

void require(bool condition, const char* what, double value) {
  require_parameter(condition, "Mohr-Coulomb", what, value);
}

void validate_strength(double cohesion, double friction_angle, double dilatancy_angle, double poisson_ratio,
                       const char* which) {
  const std::string prefix = std::string(which) + " ";
  require(cohesion >= 0.0, (prefix + "cohesion must be >= 0 Pa").c_str(), cohesion);
  require(friction_angle >= 0.0 && friction_angle < 0.5 * std::numbers::pi,
          (prefix + "friction angle must lie in [0, pi/2) rad").c_str(), friction_angle);
  require(dilatancy_angle >= 0.0 && dilatancy_angle <= friction_angle,
          (prefix + "dilatancy angle must lie in [0, friction angle] rad").c_str(), dilatancy_angle);
  require(cohesion > 0.0 || friction_angle > 0.0,
          (prefix + "strength needs cohesion > 0 or friction angle > 0 (cohesion)").c_str(), cohesion);
  // Beyond this the Mohr-Coulomb flow D n13 points up the sigma_3 axis at the cut-off corners and
  // the return regions overlap (docs/theory.md); psi = 0 always passes.
  require((1.0 + 2.0 * poisson_ratio) * std::sin(dilatancy_angle) < 1.0 - 2.0 * poisson_ratio,
          (prefix + "dilatancy angle must satisfy (1 + 2 nu) sin(psi) < 1 - 2 nu with the tension cut-off "
                    "(psi < 14.5 deg at nu = 0.3)").c_str(),
          dilatancy_angle);
}

}  // namespace

void validate(const MohrCoulomb& model) {
  validate(LinearElastic{model.youngs_modulus, model.poisson_ratio});
  // The cut-off's truncation dissipates only for nu >= 0 (docs/theory.md, "Tension cut-off", (3)):
  // at nu < 0 a return to the cut-off can raise the elastic energy. The site files allow [0, 0.5).
  require(model.poisson_ratio >= 0.0, "Poisson's ratio must be >= 0 for Mohr-Coulomb (its tension cut-off)",
          model.poisson_ratio);
  validate_strength(model.cohesion, model.friction_angle, model.dilatancy_angle, model.poisson_ratio, "initial");
  validate_strength(model.residual_cohesion, model.residual_friction_angle, model.residual_dilatancy_angle,
                    model.poisson_ratio, "residual");
  require(model.tension_cutoff >= 0.0 && std::isfinite(model.tension_cutoff),
          "tension cut-off must be finite and >= 0 Pa", model.tension_cutoff);
  require(std::isfinite(model.softening_plastic_strain), "softening plastic strain must be finite",
          model.softening_plastic_strain);
  validate(model.inertial);
  validate(model.nonlocal);
  if (nonlocal(model)) {
    require(model.friction_angle > 0.0 && model.residual_friction_angle > 0.0,
            "the nonlocal fluidity needs a friction angle > 0 rad (its mu_s = sin(phi))", model.friction_angle);
    require(!rate_dependent(model),
            "the nonlocal fluidity has a rate dependence of its own (mu = mu_s + b I): give no mu(I) grain diameter "
            "beside it",
            model.inertial.grain_diameter);
  }
}

double scaled_softening_strain(double reference_strain, double reference_cell_size, double cell_size) {
  return reference_strain * reference_cell_size / cell_size;
}

StrengthAt strength_at(const MohrCoulomb& model, double eps_p) {
  const Softened<double> at = softened(model, eps_p);
  return {at.cohesion, at.friction_angle, at.dilatancy_angle};
}

double effective_tension_cutoff(const MohrCoulomb& model, double eps_p) {
  return strength_of(model, eps_p).tension;
}

double cone_dilation(const MohrCoulomb& model, const MaterialState& before, const Sym3& d_eps,
                     const MaterialState& after) {
  if (model.dilatancy_angle == 0.0 && model.residual_dilatancy_angle == 0.0) return 0.0;  // the usual case
  const double sin_psi = std::sin(strength_at(model, after.eps_p).dilatancy_angle);
  if (sin_psi == 0.0) return 0.0;
  const Elasticity el = elasticity_of(model);
  // The return keeps the trial's principal axes and the order of its principal values.
  const std::array<double, 3> trial = principal_stresses(trial_stress(el, before.sigma, d_eps));
  const std::array<double, 3> returned = principal_stresses(after.sigma);
  const double t = effective_tension_cutoff(model, after.eps_p);
  const double scale =
      std::abs(t) + std::max({std::abs(returned[0]), std::abs(returned[1]), std::abs(returned[2])});
  int at_cut_off = 0;
  double excess_below = 0.0;
  for (int i = 0; i < 3; ++i) {
    if (returned[i] >= t - 1e-9 * scale) {
      ++at_cut_off;
    } else {
      excess_below += trial[i] - returned[i];
    }
  }
  if (at_cut_off == 0 || at_cut_off == 3) return 0.0;
  const double middle = 2.0 * el.lambda * sin_psi;                          // B
  const double minor = 2.0 * el.lambda * sin_psi - el.two_g * (1.0 - sin_psi);  // C < 0 (validate())
  const double multipliers = excess_below / (at_cut_off == 1 ? middle + minor : minor);
  return std::max(0.0, 2.0 * sin_psi * multipliers);
}

const char* to_string(ReturnRegion region) {
  switch (region) {
    case ReturnRegion::elastic: return "elastic";
    case ReturnRegion::main_plane: return "main_plane";
    case ReturnRegion::edge_triaxial_compression: return "edge_triaxial_compression";
    case ReturnRegion::edge_triaxial_extension: return "edge_triaxial_extension";
    case ReturnRegion::tension_plane: return "tension_plane";
    case ReturnRegion::tension_edge: return "tension_edge";
    case ReturnRegion::tension_main_corner: return "tension_main_corner";
    case ReturnRegion::tension_compression_corner: return "tension_compression_corner";
    case ReturnRegion::tension_extension_corner: return "tension_extension_corner";
    case ReturnRegion::apex: return "apex";
  }
  return "unknown";
}

MaterialState update(const MohrCoulomb& model, const MaterialState& state, const Sym3& d_eps) {
  const Elasticity el = elasticity_of(model);
  const Sym3 trial = trial_stress(el, state.sigma, d_eps);
  const PrincipalDecomposition principal = principal_decomposition(trial);
  const Strength<double> strength = strength_of(model, state.eps_p);
  if (admissible(principal.values, strength)) return {trial, state.eps_p};
  const PlasticSolution solution = solve_plastic(model, el, principal.values, state.eps_p, strength);
  return {compose(principal, solution.stress), solution.eps_p};
}

UpdateWithTangent update_with_tangent(const MohrCoulomb& model, const MaterialState& state, const Sym3& d_eps) {
  const Elasticity el = elasticity_of(model);
  const Eigen::Matrix4d stiffness = elastic_stiffness(model.youngs_modulus, model.poisson_ratio);
  const Sym3 trial = trial_stress(el, state.sigma, d_eps);
  const PrincipalDecomposition principal = principal_decomposition(trial);
  const Strength<double> strength = strength_of(model, state.eps_p);
  if (admissible(principal.values, strength)) return {{trial, state.eps_p}, stiffness, ReturnRegion::elastic};
  const PlasticSolution solution = solve_plastic(model, el, principal.values, state.eps_p, strength);
  const Eigen::Matrix3d jacobian = principal_jacobian(model, el, principal.values, state.eps_p, solution);
  const double radius_floor = 1e-12 * (std::abs(principal.values[0]) + std::abs(principal.values[2]));
  const Eigen::Matrix4d tangent =
      tensor_jacobian(principal, solution.stress, jacobian, radius_floor) * stiffness;
  return {{compose(principal, solution.stress), solution.eps_p}, tangent, solution.region};
}

double yield_function(const MohrCoulomb& model, const MaterialState& state) {
  const Principal<double> s = principal_stresses(state.sigma);
  const Strength<double> st = strength_of(model, state.eps_p);
  const double mohr_coulomb = (1.0 + st.sin_phi) * s[0] - (1.0 - st.sin_phi) * s[2] - st.cohesion_term;
  return std::max(mohr_coulomb, s[0] - st.tension);
}

double bulk_modulus(const MohrCoulomb& model) { return bulk_modulus(model.youngs_modulus, model.poisson_ratio); }

double shear_modulus(const MohrCoulomb& model) { return shear_modulus(model.youngs_modulus, model.poisson_ratio); }

}  // namespace runout
