#include "metrics/deposit.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numeric>

namespace runout::metrics {
namespace {

// Half the side of the square a point stands for (its area is its current volume per metre).
double half_size(const core::Points& points, std::size_t p) { return half_side(points.volume(p)); }

}  // namespace

DepositProfile deposit_profile(const core::Points& points, double x_min, double bin_width, int n_bins, double z_base) {
  DepositProfile profile;
  profile.x_min = x_min;
  profile.bin_width = bin_width;
  profile.thickness.assign(static_cast<std::size_t>(n_bins), 0.0);
  profile.surface.assign(static_cast<std::size_t>(n_bins), 0.0);
  for (std::size_t p = 0; p < points.size(); ++p) {
    const int bin = static_cast<int>(std::floor((points.x[p].x() - x_min) / bin_width));
    if (bin < 0 || bin >= n_bins) continue;
    profile.thickness[bin] += points.volume(p) / bin_width;
    profile.surface[bin] = std::max(profile.surface[bin], points.x[p].y() + half_size(points, p) - z_base);
  }
  return profile;
}

Fronts fronts(const core::Points& points, const DepositProfile& profile, double threshold_thickness) {
  Fronts result;
  result.front = profile.x_min;
  result.farthest = -std::numeric_limits<double>::infinity();
  // mass99, the position behind which 99 % of the mass lies: a mass histogram over the profile's
  // bins finds the bin where the mass behind crosses 99 %, and only that bin's points are sorted
  // (sorting a copy of every point's (x, m) at each sample cost 16 bytes a point of peak memory).
  const int n_bins = std::max<int>(1, static_cast<int>(profile.thickness.size()));
  const auto raw_bin = [&](double x) { return static_cast<int>(std::floor((x - profile.x_min) / profile.bin_width)); };
  const auto bin_of = [&](double x) { return std::clamp(raw_bin(x), 0, n_bins - 1); };
  std::vector<double> bin_mass(static_cast<std::size_t>(n_bins), 0.0);
  double total_mass = 0.0;
  for (std::size_t p = 0; p < points.size(); ++p) {
    const double edge = points.x[p].x() + half_size(points, p);
    result.farthest = std::max(result.farthest, edge);
    total_mass += points.mass[p];
    const int bin = raw_bin(points.x[p].x());
    bin_mass[static_cast<std::size_t>(std::clamp(bin, 0, n_bins - 1))] += points.mass[p];
    if (bin >= 0 && bin < static_cast<int>(profile.thickness.size()) && profile.thickness[bin] > threshold_thickness) {
      result.front = std::max(result.front, edge);
    }
  }
  const double target = 0.99 * total_mass;
  double behind = 0.0;
  int crossing = 0;
  while (crossing < n_bins - 1 && behind + bin_mass[static_cast<std::size_t>(crossing)] < target) {
    behind += bin_mass[static_cast<std::size_t>(crossing)];
    ++crossing;
  }
  std::vector<std::pair<double, double>> x_mass;
  for (std::size_t p = 0; p < points.size(); ++p) {
    if (bin_of(points.x[p].x()) == crossing) x_mass.emplace_back(points.x[p].x(), points.mass[p]);
  }
  std::sort(x_mass.begin(), x_mass.end());
  for (const auto& [x, m] : x_mass) {
    behind += m;
    result.mass99 = x;
    if (behind >= target) break;
  }
  return result;
}

double arrest_time(const std::vector<double>& times, const std::vector<double>& front, double advance,
                   double window) {
  const std::size_t n = times.size();
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  // Scan backwards: a sample is still when the front gets less than `advance` ahead of it within
  // `window` after it, the next sample always counted (sampled more sparsely than the window, every
  // sample would otherwise be still for want of a later one in its window, and t_fin the first). The farthest front over that window comes from a deque of the samples in
  // it that no earlier sample of the window outruns: later samples towards the back, each with a
  // larger front than those before it, the farthest at the back. The arrest is the first sample of
  // the final run of still samples: a front that still creeps counts as arrested once it creeps
  // slower than advance / window.
  std::deque<std::size_t> ahead;  // samples in (k, end of k's window], fronts rising to the back
  std::size_t first_still = n;
  std::size_t window_end = n;  // one past the last sample inside the current window
  for (std::size_t k = n; k-- > 0;) {
    while (window_end > k + 2 && times[window_end - 1] - times[k] > window) {
      if (!ahead.empty() && ahead.back() == window_end - 1) ahead.pop_back();
      --window_end;
    }
    const double farthest = ahead.empty() ? front[k] : std::max(front[k], front[ahead.back()]);
    if (farthest - front[k] >= advance) break;
    first_still = k;
    while (!ahead.empty() && front[ahead.front()] <= front[k]) ahead.pop_front();
    ahead.push_front(k);
  }
  if (first_still == n || times.back() - times[first_still] < window) return std::numeric_limits<double>::quiet_NaN();
  return times[first_still];
}

}  // namespace runout::metrics
