#pragma once
// sin, cos and tan of a material's own angles, remembered per thread. A run has a handful of
// materials whose angles come round at every call, and the trigonometry is a large part of a point
// update otherwise. The values are exactly std::sin, std::cos and std::tan, so results do not
// depend on the memo. Each use keeps its own thread_local memo, so that angles that vary from point
// to point in one use (inside a softening range) do not evict another use's.
#include <array>
#include <cmath>
#include <limits>

namespace runout::detail {

struct AngleFunctions {
  double sine;
  double cosine;
  double tangent;
};

class AngleMemo {
 public:
  AngleMemo() {
    for (Entry& entry : entries_) entry.angle = std::numeric_limits<double>::quiet_NaN();  // matches nothing
  }

  AngleFunctions operator()(double angle) {
    for (const Entry& entry : entries_) {
      if (entry.angle == angle) return entry.value;
    }
    const AngleFunctions value{std::sin(angle), std::cos(angle), std::tan(angle)};
    entries_[next_] = {angle, value};
    next_ = (next_ + 1) % n_entries;
    return value;
  }

 private:
  static constexpr int n_entries = 8;
  struct Entry {
    double angle;
    AngleFunctions value;
  };
  std::array<Entry, n_entries> entries_{};
  int next_ = 0;
};

}  // namespace runout::detail
