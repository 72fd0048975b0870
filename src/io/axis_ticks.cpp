#include "io/axis_ticks.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace runout::io {

double nice_step(double span, int max_intervals) {
  const double raw = span / std::max(1, max_intervals);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double multiple : {1.0, 2.0, 5.0}) {
    // The tolerance keeps a raw step of exactly 2 x 10^k from rounding up to 5 x 10^k.
    if (multiple * magnitude >= raw * (1.0 - 1e-12)) {
      return multiple * magnitude;
    }
  }
  return 10.0 * magnitude;
}

std::vector<double> nice_ticks(double low, double high, int max_intervals) {
  std::vector<double> ticks;
  if (!(high > low) || !std::isfinite(low) || !std::isfinite(high)) {
    return ticks;
  }
  const double step = nice_step(high - low, max_intervals);
  const double slack = 1e-9 * step;
  const auto first = static_cast<long long>(std::ceil((low - slack) / step));
  const auto last = static_cast<long long>(std::floor((high + slack) / step));
  for (long long k = first; k <= last; ++k) {
    ticks.push_back(static_cast<double>(k) * step);  // k * step, not a running sum: no drift
  }
  return ticks;
}

std::string tick_label(double value, double step) {
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  if (std::abs(value) < 0.5 * step) {
    value = 0.0;  // prints "0", not "-0" or "1e-17"
  }
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, decimals);
  return std::string(buffer, result.ptr);
}

}  // namespace runout::io
