#include "swc/core/parallel.h"

#include <sched.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "swc/core/cpus.h"
#include "swc/core/error.h"

namespace swc {

int max_threads() {
  const unsigned hc = std::thread::hardware_concurrency();
  return static_cast<int>(std::min<unsigned>(1024u, 64u * std::max(hc, 1u)));
}

std::string threads_invalid_reason(int n, std::string_view what) {
  if (n >= 0 && n <= max_threads()) return {};
  return std::string(what) + " = " + std::to_string(n) +
         " is invalid: expected 0 <= " + std::string(what) +
         " <= " + std::to_string(max_threads()) + " (0 = all cores; at most min(1024, 64 x the " +
         std::to_string(std::max(std::thread::hardware_concurrency(), 1u)) + " hardware threads))";
}

void require_threads(int n, std::string_view what) {
  if (const std::string r = threads_invalid_reason(n, what); !r.empty()) throw InvalidArgument(r);
}

int usable_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof(set), &set) == 0) {
    const int n = CPU_COUNT(&set);
    if (n > 0) return n;
  }
  const unsigned hc = std::thread::hardware_concurrency();
  return hc == 0 ? 1 : static_cast<int>(hc);
}

int resolve_threads(int n_threads) {
  if (n_threads > 0) return n_threads;
  return usable_cpus();
}

void parallel_for(std::size_t n_tasks, int n_threads,
                  const std::function<void(std::size_t, int)>& fn) {
  if (n_tasks == 0) return;
  const int nt = static_cast<int>(
      std::min<std::size_t>(static_cast<std::size_t>(resolve_threads(n_threads)), n_tasks));
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&](int thread) {
    for (;;) {
      if (failed.load(std::memory_order_relaxed)) return;
      const std::size_t task = next.fetch_add(1, std::memory_order_relaxed);
      if (task >= n_tasks) return;
      try {
        fn(task, thread);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed.store(true, std::memory_order_relaxed);
        return;
      }
    }
  };
  std::vector<std::jthread> pool;
  pool.reserve(static_cast<std::size_t>(nt - 1));
  for (int t = 1; t < nt; ++t) pool.emplace_back(worker, t);
  worker(0);
  pool.clear();  // joins
  if (error) std::rethrow_exception(error);
}

}  // namespace swc
