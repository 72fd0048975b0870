#pragma once
// The check every material model makes of its parameters: a condition, else std::invalid_argument
// naming the model, the rule broken and the value given ("Mohr-Coulomb: friction angle must ...,
// got 1.7").
#include <stdexcept>
#include <string>

namespace runout {

inline void require_parameter(bool condition, const char* model, const char* what, double value) {
  if (!condition) throw std::invalid_argument(std::string(model) + ": " + what + ", got " + std::to_string(value));
}

}  // namespace runout
