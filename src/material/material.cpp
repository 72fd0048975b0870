#include "material/material.hpp"
#include "material/principal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace runout {

namespace {

double youngs_modulus_of(const ConstitutiveModel& model) {
  return std::visit([](const auto& m) { return m.youngs_modulus; }, model);
}

double poisson_ratio_of(const ConstitutiveModel& model) {
  return std::visit([](const auto& m) { return m.poisson_ratio; }, model);
}

}  // namespace

void validate(const ConstitutiveModel& model) {
  std::visit([](const auto& m) { validate(m); }, model);
}

MaterialState update(const ConstitutiveModel& model, const MaterialState& state, const Sym3& d_eps) {
  return std::visit([&](const auto& m) { return update(m, state, d_eps); }, model);
}

UpdateWithTangent update_with_tangent(const LinearElastic& model, const MaterialState& state, const Sym3& d_eps) {
  return {update(model, state, d_eps), elastic_stiffness(model.youngs_modulus, model.poisson_ratio),
          ReturnRegion::elastic};
}

UpdateWithTangent update_with_tangent(const ConstitutiveModel& model, const MaterialState& state,
                                      const Sym3& d_eps) {
  return std::visit([&](const auto& m) { return update_with_tangent(m, state, d_eps); }, model);
}

double tension_limit(const ConstitutiveModel& model, double eps_p) {
  if (const auto* mohr_coulomb = std::get_if<MohrCoulomb>(&model)) return effective_tension_cutoff(*mohr_coulomb, eps_p);
  return std::numeric_limits<double>::infinity();
}

namespace {

// The opening and closing around a stress update (`update_stress(loading)` -> MaterialState).
template <class UpdateStress>
OpeningUpdate with_opening(const ConstitutiveModel& model, const MaterialState& state, double opening,
                           const Sym3& d_eps, UpdateStress&& update_stress) {
  // Compression closes the opening first: that much of the increment's (in-plane, isotropic)
  // volumetric part loads no contact.
  const double volumetric = d_eps.trace();
  // Separated, and not compressed: no contact, no stress; the volumetric strain opens.
  if (opening >= max_opening && volumetric >= 0.0) return {{Sym3{}, state.eps_p}, opening + volumetric};
  const double closed = volumetric < 0.0 ? std::min(opening, -volumetric) : 0.0;
  Sym3 loading = d_eps;
  loading.xx += 0.5 * closed;
  loading.zz += 0.5 * closed;
  const MaterialState updated = update_stress(loading);
  // At the cut-off, the volumetric strain beyond the elastic change of the mean stress opens.
  // The cone's dilation (psi > 0) at a corner with the cut-off is the model's, not an opening.
  double opened = 0.0;
  const double limit = tension_limit(model, updated.eps_p);
  if (std::isfinite(limit)) {  // a Mohr-Coulomb material: the only one with a cut-off
    const double scale = std::abs(limit) + std::max({std::abs(updated.sigma.xx), std::abs(updated.sigma.zz),
                                                     std::abs(updated.sigma.xz), std::abs(updated.sigma.yy)});
    if (principal_stresses(updated.sigma)[0] >= limit - 1e-9 * scale) {
      const double elastic = (updated.sigma.trace() - state.sigma.trace()) / (3.0 * bulk_modulus(model));
      opened = std::max(0.0, loading.trace() - elastic - cone_dilation(std::get<MohrCoulomb>(model), state, loading, updated));
    }
  }
  return {updated, opening - closed + opened};
}

}  // namespace

OpeningUpdate update_with_opening(const ConstitutiveModel& model, const MaterialState& state, double opening,
                                  const Sym3& d_eps) {
  return with_opening(model, state, opening, d_eps, [&](const Sym3& loading) { return update(model, state, loading); });
}

OpeningUpdate update_with_opening(const ConstitutiveModel& model, double density, const MaterialState& state,
                                  double opening, const Sym3& d_eps, double dt, double fluidity_correction) {
  const auto* mohr_coulomb = std::get_if<MohrCoulomb>(&model);
  if (mohr_coulomb != nullptr && nonlocal(*mohr_coulomb)) {
    return with_opening(model, state, opening, d_eps, [&](const Sym3& loading) {
      return update_with_fluidity(*mohr_coulomb, density, state, loading, dt, fluidity_correction);
    });
  }
  if (mohr_coulomb == nullptr || !rate_dependent(*mohr_coulomb)) return update_with_opening(model, state, opening, d_eps);
  const double fraction = inertial_fraction(mohr_coulomb->inertial, equivalent_shear_rate(d_eps, dt),
                                            -state.sigma.trace() / 3.0, density);
  return update_with_opening(ConstitutiveModel{at_inertial_fraction(*mohr_coulomb, fraction)}, state, opening, d_eps);
}

double bulk_modulus(const ConstitutiveModel& model) {
  return bulk_modulus(youngs_modulus_of(model), poisson_ratio_of(model));
}

double shear_modulus(const ConstitutiveModel& model) {
  return shear_modulus(youngs_modulus_of(model), poisson_ratio_of(model));
}

double p_wave_modulus(const ConstitutiveModel& model) {
  return bulk_modulus(model) + 4.0 / 3.0 * shear_modulus(model);
}

double elastic_energy_density(const ConstitutiveModel& model, const Sym3& sigma) {
  return elastic_energy_density(youngs_modulus_of(model), poisson_ratio_of(model), sigma);
}

}  // namespace runout
