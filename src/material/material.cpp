#include "material/material.hpp"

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
