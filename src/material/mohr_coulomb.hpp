#pragma once
// Mohr-Coulomb elastoplasticity with a tension cut-off, non-associated flow and optional linear
// softening of c, phi and psi with the equivalent plastic strain; plane strain, tension positive.
//
// Yield surfaces in principal stresses sigma_1 >= sigma_2 >= sigma_3 (all three, the out-of-plane
// yy included):
//   Mohr-Coulomb  f = (sigma_1 - sigma_3) + (sigma_1 + sigma_3) sin(phi) - 2 c cos(phi) <= 0
//   tension       sigma_1 <= t,  t = min(tension_cutoff, c cot(phi))
// Plastic flow: the Mohr-Coulomb potential with psi for phi; on the cut-off, the flow that cuts the
// offending principal stress to t and leaves the other two (stress truncation; docs/theory.md).
// The return is the principal-stress return mapping of de Souza Neto, Peric and Owen (2008,
// Boxes 8.4-8.5) extended with the cut-off plane and its corners; the regions it decides between
// are tabulated in docs/theory.md. The apex is always reached through the cut-off planes, so the
// return never divides by sin(psi) and psi = 0 (isochoric flow) is the ordinary case.
#include "material/inertial_friction.hpp"
#include "material/material_state.hpp"
#include "material/nonlocal_fluidity.hpp"
#include "material/tensor.hpp"

#include <Eigen/Core>

#include <cstdint>

namespace runout {

struct MohrCoulomb {
  double youngs_modulus;            // E, Pa
  double poisson_ratio;             // nu, -
  double cohesion;                  // c, Pa (initial, at eps_p = 0)
  double friction_angle;            // phi, rad (initial)
  double dilatancy_angle;           // psi, rad (initial), 0 <= psi <= phi
  double residual_cohesion;         // c after softening, Pa
  double residual_friction_angle;   // phi after softening, rad
  double residual_dilatancy_angle;  // psi after softening, rad
  double softening_plastic_strain;  // eps_p at which the residual values are reached; <= 0: none
  double tension_cutoff;            // t, Pa, largest principal stress allowed (>= 0); capped at c cot(phi)
  InertialFriction inertial;        // rate dependence of phi; none unless grain_diameter > 0
  NonlocalFluidity nonlocal;        // nonlocal granular fluidity; none unless grain_diameter > 0
};

// A material without softening (the residual values equal the initial ones). Validated.
MohrCoulomb make_mohr_coulomb(double youngs_modulus, double poisson_ratio, double cohesion,
                              double friction_angle, double dilatancy_angle, double tension_cutoff);

// The same material softening linearly to the residual values at softening_plastic_strain. Validated.
MohrCoulomb with_softening(MohrCoulomb model, double residual_cohesion, double residual_friction_angle,
                           double residual_dilatancy_angle, double softening_plastic_strain);

// The same material with the friction of the mu(I) rheology. Validated.
MohrCoulomb with_inertial_friction(MohrCoulomb model, const InertialFriction& inertial);

// The same material flowing by the nonlocal granular fluidity (nonlocal_fluidity.hpp) where it is
// confined and within its tension cut-off. Validated: phi > 0 and no mu(I) friction beside it.
MohrCoulomb with_nonlocal_fluidity(MohrCoulomb model, const NonlocalFluidity& nonlocal);

// Throws std::invalid_argument naming the parameter unless E > 0, 0 <= nu < 0.5, c >= 0,
// 0 <= phi < pi/2, 0 <= psi <= phi, (1 + 2 nu) sin(psi) < 1 - 2 nu, c > 0 or phi > 0 (initial and
// residual alike), t >= 0 and the softening strain is finite. update() never throws: call this
// once, where materials are built.
void validate(const MohrCoulomb& model);

// Regularisation of softening by the cell size (crack band, Bazant and Oh 1983): the plastic
// strain that takes c and phi to their residual values is inversely proportional to the width of
// the band that localises, about one cell, so that the work dissipated per unit area of the band
// does not depend on the grid. Returns reference_strain * reference_cell_size / cell_size.
double scaled_softening_strain(double reference_strain, double reference_cell_size, double cell_size);

// Strength at an equivalent plastic strain: linear from the initial values at eps_p = 0 to the
// residual ones at eps_p = softening_plastic_strain, constant beyond (and initial without softening).
struct StrengthAt {
  double cohesion;         // Pa
  double friction_angle;   // rad
  double dilatancy_angle;  // rad
};
StrengthAt strength_at(const MohrCoulomb& model, double eps_p);

// Whether phi depends on the rate of shear (a grain diameter is given).
inline bool rate_dependent(const MohrCoulomb& model) { return model.inertial.grain_diameter > 0.0; }

// Whether the material flows by the nonlocal fluidity (a nonlocal grain diameter is given).
inline bool nonlocal(const MohrCoulomb& model) { return model.nonlocal.grain_diameter > 0.0; }

// The step's update with the nonlocal fluidity: the fluidity's return (fluidity_return, within the
// tension cut-off) at the strength of state.eps_p, or the Mohr-Coulomb update (the return to the
// cut-off and its apex) where the elastic trial is not confined or its mean stress is beyond the cut-off;
// `correction` is g - g_loc from the grid, 1/s. A material without the fluidity gives update(), bit
// for bit.
MaterialState update_with_fluidity(const MohrCoulomb& model, double density, const MaterialState& state,
                                   const Sym3& d_eps, double dt, double correction);

// The material as a step sees it at the fraction I / (I0 + I): its initial and residual tan(phi)
// raised by friction_rise times that fraction, the rest unchanged.
MohrCoulomb at_inertial_fraction(const MohrCoulomb& model, double fraction);

// t actually applied at eps_p: min(tension_cutoff, c cot(phi)), or tension_cutoff when phi = 0.
double effective_tension_cutoff(const MohrCoulomb& model, double eps_p);

// The plastic volume change the cone's flow took in a return, from `before` under the strain
// increment d_eps to `after`, where `after` lies on the tension cut-off: the sum of the cone's
// multipliers times tr(n) = 2 sin(psi) (>= 0); 0 where no principal stress is at the cut-off, where
// all three are (the apex, reached through the cut-off planes alone), and at psi = 0. The sum is
// unique even at the corner points, where the multipliers are not: the principal stresses below t
// take only the cone's flows, D n = (A, B, C) at (major, middle, minor), so their excess over the
// returned values is that sum times B + C (one value at t) or C (two at t). The rest of the step's
// plastic volume change is the cut-off's: the opening (material.hpp; docs/theory.md, "Opening and
// closing").
double cone_dilation(const MohrCoulomb& model, const MaterialState& before, const Sym3& d_eps,
                     const MaterialState& after);

// Where the return mapping put the stress (docs/theory.md has the table). Principal stresses
// sigma_1 >= sigma_2 >= sigma_3, t the effective cut-off, s* = ((1 + sin phi) t - 2 c cos phi) /
// (1 - sin phi) the sigma_3 at which the Mohr-Coulomb plane meets sigma_1 = t.
enum class ReturnRegion : std::uint8_t {
  elastic,                    // the trial stress was admissible
  main_plane,                 // on the Mohr-Coulomb plane, sigma_1 > sigma_2 > sigma_3
  edge_triaxial_compression,  // Mohr-Coulomb edge sigma_1 = sigma_2 > sigma_3
  edge_triaxial_extension,    // Mohr-Coulomb edge sigma_1 > sigma_2 = sigma_3
  tension_plane,              // sigma_1 = t, strictly inside the Mohr-Coulomb cone
  tension_edge,               // sigma_1 = sigma_2 = t > sigma_3 > s*
  tension_main_corner,        // the line sigma_1 = t, sigma_3 = s* (cut-off meets the main plane)
  tension_compression_corner, // the point sigma_1 = sigma_2 = t, sigma_3 = s*
  tension_extension_corner,   // the point sigma_1 = t, sigma_2 = sigma_3 = s*
  apex,                       // the hydrostatic point sigma_1 = sigma_2 = sigma_3 = t
};
inline constexpr int n_return_regions = 10;
const char* to_string(ReturnRegion region);

// The stress update: elastic trial C : d_eps from the (already rotated) state, then the return.
// Pure, no allocation, no exception. d_eps carries tensor shear (eps_xz).
MaterialState update(const MohrCoulomb& model, const MaterialState& state, const Sym3& d_eps);

// The same update with the consistent (algorithmic) tangent d sigma_new / d d_eps as a 4x4
// matrix in the order (xx, zz, xz, yy), acting on tensor shear, and the region of the return.
struct UpdateWithTangent {
  MaterialState state;
  Eigen::Matrix4d tangent;
  ReturnRegion region;
};
UpdateWithTangent update_with_tangent(const MohrCoulomb& model, const MaterialState& state,
                                      const Sym3& d_eps);

// max(Mohr-Coulomb f, sigma_1 - t) at the state's own strength, Pa; <= 0 is admissible.
double yield_function(const MohrCoulomb& model, const MaterialState& state);

double bulk_modulus(const MohrCoulomb& model);
double shear_modulus(const MohrCoulomb& model);

}  // namespace runout
