#pragma once
// Tick marks for plot axes: round steps of 1, 2 or 5 times a power of ten, labelled with just
// the decimals the step needs.
#include <string>
#include <vector>

namespace runout::io {

// The smallest step of the form {1, 2, 5} x 10^k for which span / step <= max_intervals.
// span > 0, max_intervals >= 1.
double nice_step(double span, int max_intervals);

// The multiples of nice_step(high - low, max_intervals) that lie in [low, high] (allowing for
// rounding), ascending. Empty when high <= low.
std::vector<double> nice_ticks(double low, double high, int max_intervals);

// value printed with as many decimals as step needs (step 0.05 -> 2, step 20 -> 0), without a
// minus sign on zero; independent of the locale.
std::string tick_label(double value, double step);

}  // namespace runout::io
