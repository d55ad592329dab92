// apps/swc/bench_util.h — what every `swc bench` workload shares: clocks (wall and process CPU
// time), the machine's description and load, peak RSS, and the deterministic subsets on which the
// one-at-a-time peers run.
#pragma once

#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <fstream>
#include <string>
#include <vector>

namespace swc::cli::bench_util {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// CPU time of the whole process (all threads) [s]: robust to other load on the machine,
/// unlike the wall time.
inline double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// m indices spread evenly over 0..n-1 (deterministic; distinct when m <= n).
inline std::vector<std::size_t> spread(long n, long m) {
  m = std::min(m, n);
  std::vector<std::size_t> idx(static_cast<std::size_t>(m));
  for (long k = 0; k < m; ++k)
    idx[static_cast<std::size_t>(k)] =
        m == 1 ? 0 : static_cast<std::size_t>((k * (n - 1)) / (m - 1));
  return idx;
}

inline long peak_rss_kib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;  // KiB on Linux
}

inline std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto c = line.find(':');
      if (c != std::string::npos) return line.substr(line.find_first_not_of(' ', c + 1));
    }
  return "unknown";
}

/// The 1-, 5- and 15-minute load averages of /proc/loadavg.
inline std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

}  // namespace swc::cli::bench_util
