#pragma once
// Isotropic linear elasticity in plane strain: the model of elastic zones and tests, and the
// elastic part of every elastoplastic model.
#include "material/material_state.hpp"
#include "material/tensor.hpp"

#include <Eigen/Core>

namespace runout {

struct LinearElastic {
  double youngs_modulus;  // E, Pa
  double poisson_ratio;   // nu, -
};

// Throws std::invalid_argument unless E > 0 and -1 < nu < 0.5.
void validate(const LinearElastic& model);

// Moduli of isotropic elasticity from E and nu.
double bulk_modulus(double youngs_modulus, double poisson_ratio);   // K = E / (3 (1 - 2 nu))
double shear_modulus(double youngs_modulus, double poisson_ratio);  // G = E / (2 (1 + nu))
double lame_lambda(double youngs_modulus, double poisson_ratio);    // lambda = K - 2 G / 3

// C : d_eps = lambda tr(d_eps) I + 2 G d_eps; d_eps carries tensor shear (eps_xz, not gamma_xz).
Sym3 elastic_stress_increment(double youngs_modulus, double poisson_ratio, const Sym3& d_eps);

// The same map as a 4x4 matrix in the order (xx, zz, xz, yy), acting on tensor shear.
Eigen::Matrix4d elastic_stiffness(double youngs_modulus, double poisson_ratio);

// 0.5 sigma : C^-1 : sigma = p^2 / (2 K) + s : s / (4 G) (p mean stress, s deviator), J/m3.
double elastic_energy_density(double youngs_modulus, double poisson_ratio, const Sym3& sigma);

MaterialState update(const LinearElastic& model, const MaterialState& state, const Sym3& d_eps);

double bulk_modulus(const LinearElastic& model);
double shear_modulus(const LinearElastic& model);

}  // namespace runout
