#pragma once
// Incremental kinematics of the objective stress update (Crosta et al. 2009, eqs. 6-8):
// the step's deformation gradient DF = I + dt grad(v) is split as DF = DR DU; the stress is turned
// with the material by DR (eq. 6), the strain increment is ln DU turned the same way, DR ln(DU)
// DR^T = ln DV, so that both lie in the frame at the step's end (eq. 7 has DU - I, the same to
// first order; docs/theory.md says why the logarithm and why the turn), and the material model
// takes it from there (eq. 8 on). Plane strain: 2x2 in-plane tensors, yy along for the ride.
#include "material/tensor.hpp"

namespace runout {

struct PolarDecomposition {
  Mat2 rotation;  // DR, proper orthogonal
  Mat2 stretch;   // DU, symmetric positive definite
};

// F = R U in closed form for det F > 0: R is the rotation by the angle theta with
// tan(theta) = (F_zx - F_xz) / (F_xx + F_zz), U = R^T F (docs/theory.md derives it).
PolarDecomposition polar_decompose(const Mat2& F);

// R s R^T of the in-plane block; yy is normal to the plane of rotation and unchanged.
Sym3 rotate(const Sym3& s, const Mat2& R);

// ln U of a symmetric positive definite U, in closed form: tr(ln U) = ln det U exactly.
Mat2 logarithm_of_stretch(const Mat2& U);

struct ObjectiveIncrement {
  Mat2 rotation;  // DR: turn the stress of the last step by it before the update
  Sym3 d_eps;     // ln DV = DR ln(DU) DR^T (Hencky, in the step's end frame), tensor shear, yy = 0
                  // (plane strain): tr = ln det DF
};
ObjectiveIncrement objective_increment(const Mat2& dF);

// F-bar (de Souza Neto, Peric, Dutko and Owen 1996, Int. J. Solids Struct. 33; with the cell
// average of J in the material point method, Coombs et al. 2018, CMAME 333): the volume change of
// dF is replaced by the cell average J_bar and its isochoric part kept. In plane strain (two
// dimensions) dF_bar = (J_bar / det dF)^(1/2) dF, so that det dF_bar = J_bar.
Mat2 fbar(const Mat2& dF, double cell_average_J);

// The point's volume ratio J = V / V0 after a step with increment dF: J det dF (core/simulation.cpp,
// commit_new_state, says why a point keeps J and not the product of its steps' dF).
double next_volume_ratio(double J, const Mat2& dF);

// Holds a point's opening at `limit` (max_opening, docs/theory.md "Opening and closing"): the
// opening beyond it is taken out of the volume ratio (J times exp(-(o - limit))) and the opening
// set to the limit. At or below the limit, J and the opening are left as they are.
void limit_opening(double& J, double& opening, double limit);

}  // namespace runout
