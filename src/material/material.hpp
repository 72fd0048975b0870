#pragma once
// The constitutive models the solver can hold, as one value type, and what it asks of them.
// Materials are data indexed by id (std::vector<ConstitutiveModel>); std::visit picks the model,
// once per call, without virtual dispatch. docs/theory.md derives every formula.
#include "material/linear_elastic.hpp"
#include "material/material_state.hpp"
#include "material/mohr_coulomb.hpp"
#include "material/tensor.hpp"

#include <Eigen/Core>

#include <numbers>
#include <variant>

namespace runout {

using ConstitutiveModel = std::variant<LinearElastic, MohrCoulomb>;

// Throws std::invalid_argument if the parameters are out of range.
void validate(const ConstitutiveModel& model);

MaterialState update(const ConstitutiveModel& model, const MaterialState& state, const Sym3& d_eps);

// Linear elasticity in the same form as the Mohr-Coulomb update with tangent (region elastic).
UpdateWithTangent update_with_tangent(const LinearElastic& model, const MaterialState& state, const Sym3& d_eps);
UpdateWithTangent update_with_tangent(const ConstitutiveModel& model, const MaterialState& state,
                                      const Sym3& d_eps);

// A granular material's grains part where it is pulled apart (docs/theory.md, "Opening and
// closing"). Where the return caps the stress at the tension cut-off, the volumetric strain it
// takes beyond the elastic one is the grains moving apart: `opening` (>= 0, a volumetric strain)
// keeps it. A later compression closes the opening first, the contacts unloaded, and loads them
// only once it is closed. Without this the parted volume stays as a permanent plastic dilation,
// and material that came apart in the collapse lands at its expanded volume (the column of
// a = 20 gained 22 % of its volume). Dilation in shear (psi > 0) is not an opening.
//
// A point opened to max_opening, twice the volume it parted from, is separated from the mass: its
// grains are out of contact and flying apart, which a continuum point does not resolve. It
// carries no stress (ARCHITECTURE.md: "points that have separated from the mass carry zero
// stress") until a compression closes some of its opening, and the core holds its volume there
// (limit_opening in core/kinematics.hpp): the opening beyond is taken out of its deformation.
inline constexpr double max_opening = std::numbers::ln2;

struct OpeningUpdate {
  MaterialState state;
  double opening = 0.0;
};
OpeningUpdate update_with_opening(const ConstitutiveModel& model, const MaterialState& state, double opening,
                                  const Sym3& d_eps);

// The same over a step of dt seconds, where a rate-dependent Mohr-Coulomb material (mu(I)) answers at
// the step's inertial number: its shear rate from d_eps / dt, the mean pressure of `state` (before the
// step) and the material's density, kg/m3; and a material with the nonlocal fluidity flows at the
// fluidity g_loc + fluidity_correction (update_with_fluidity; the correction g - g_loc, 1/s, comes from
// the grid). A rate-independent local model gives the update above, bit for bit.
OpeningUpdate update_with_opening(const ConstitutiveModel& model, double density, const MaterialState& state,
                                  double opening, const Sym3& d_eps, double dt, double fluidity_correction = 0.0);

// The largest tensile principal stress the model carries at eps_p, Pa (infinity when none caps it).
double tension_limit(const ConstitutiveModel& model, double eps_p);

double bulk_modulus(const ConstitutiveModel& model);   // K, Pa
double shear_modulus(const ConstitutiveModel& model);  // G, Pa
double p_wave_modulus(const ConstitutiveModel& model); // K + 4 G / 3, Pa: c_p = sqrt(M / rho) for the CFL step

// 0.5 sigma : C^-1 : sigma, J/m3, the elastic energy stored at stress sigma.
double elastic_energy_density(const ConstitutiveModel& model, const Sym3& sigma);

}  // namespace runout
