#pragma once
// CPU time of this process so far (user + system, every thread), s: beside the wall time, the cost
// of a run on a machine that other work shares.
#include <sys/resource.h>

namespace runout::app {

inline double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

}  // namespace runout::app
