#include "material/linear_elastic.hpp"

#include "material/parameter_check.hpp"

namespace runout {

void validate(const LinearElastic& model) {
  constexpr const char* name = "linear elastic";
  require_parameter(model.youngs_modulus > 0.0, name, "Young's modulus must be > 0 Pa", model.youngs_modulus);
  require_parameter(model.poisson_ratio > -1.0 && model.poisson_ratio < 0.5, name,
                    "Poisson's ratio must lie in (-1, 0.5)", model.poisson_ratio);
}

double bulk_modulus(double youngs_modulus, double poisson_ratio) {
  return youngs_modulus / (3.0 * (1.0 - 2.0 * poisson_ratio));
}

double shear_modulus(double youngs_modulus, double poisson_ratio) {
  return youngs_modulus / (2.0 * (1.0 + poisson_ratio));
}

double lame_lambda(double youngs_modulus, double poisson_ratio) {
  return youngs_modulus * poisson_ratio / ((1.0 + poisson_ratio) * (1.0 - 2.0 * poisson_ratio));
}

Sym3 elastic_stress_increment(double youngs_modulus, double poisson_ratio, const Sym3& d_eps) {
  const double lambda = lame_lambda(youngs_modulus, poisson_ratio);
  const double two_g = 2.0 * shear_modulus(youngs_modulus, poisson_ratio);
  const double volumetric = lambda * d_eps.trace();
  return {volumetric + two_g * d_eps.xx, volumetric + two_g * d_eps.zz, two_g * d_eps.xz,
          volumetric + two_g * d_eps.yy};
}

Eigen::Matrix4d elastic_stiffness(double youngs_modulus, double poisson_ratio) {
  const double lambda = lame_lambda(youngs_modulus, poisson_ratio);
  const double two_g = 2.0 * shear_modulus(youngs_modulus, poisson_ratio);
  Eigen::Matrix4d stiffness = Eigen::Matrix4d::Zero();
  for (int row : {0, 1, 3}) {
    for (int column : {0, 1, 3}) stiffness(row, column) = lambda;
    stiffness(row, row) += two_g;
  }
  stiffness(2, 2) = two_g;
  return stiffness;
}

double elastic_energy_density(double youngs_modulus, double poisson_ratio, const Sym3& sigma) {
  const double mean = sigma.trace() / 3.0;
  const Sym3 deviator{sigma.xx - mean, sigma.zz - mean, sigma.xz, sigma.yy - mean};
  return mean * mean / (2.0 * bulk_modulus(youngs_modulus, poisson_ratio)) +
         contract(deviator, deviator) / (4.0 * shear_modulus(youngs_modulus, poisson_ratio));
}

MaterialState update(const LinearElastic& model, const MaterialState& state, const Sym3& d_eps) {
  return {state.sigma + elastic_stress_increment(model.youngs_modulus, model.poisson_ratio, d_eps),
          state.eps_p};
}

double bulk_modulus(const LinearElastic& model) {
  return bulk_modulus(model.youngs_modulus, model.poisson_ratio);
}

double shear_modulus(const LinearElastic& model) {
  return shear_modulus(model.youngs_modulus, model.poisson_ratio);
}

}  // namespace runout
