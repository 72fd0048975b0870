#pragma once
// What a constitutive model carries from one step to the next at one material point.
#include "material/tensor.hpp"

namespace runout {

struct MaterialState {
  Sym3 sigma;          // effective stress, Pa, tension positive, with the out-of-plane yy of plane strain
  double eps_p = 0.0;  // equivalent plastic strain (docs/theory.md, "Mohr-Coulomb elastoplasticity")
};

}  // namespace runout
