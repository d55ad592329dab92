// swc/core/parallel.h — run independent tasks on all cores.
//
//   swc::parallel_for(n_tasks, n_threads, [&](std::size_t task, int thread) { ... });
//
// Tasks 0..n_tasks-1 are handed out dynamically (an atomic counter) to n_threads workers; the
// calling thread is one of them. n_threads <= 0 means every CPU the process may use. Each
// task must write only its own outputs: results then do not depend on the number of threads or on
// which thread ran which task. The first exception thrown by a task is rethrown in the caller
// after all workers have stopped; remaining tasks are skipped.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

namespace swc {

/// The largest thread count swc accepts: min(1024, 64 x std::thread::hardware_concurrency()).
/// More workers cannot run faster, and each one costs a stack.
int max_threads();

/// "" when 0 <= n <= max_threads() (0 = all cores), else "<what> = n is invalid: expected ...".
std::string threads_invalid_reason(int n, std::string_view what = "threads");

/// Throws swc::InvalidArgument with threads_invalid_reason(n, what) unless it is "".
void require_threads(int n, std::string_view what = "threads");

/// Number of worker threads that parallel_for uses for n_threads (n_threads <= 0: the CPUs this
/// process may use, core/cpus.h).
int resolve_threads(int n_threads);

void parallel_for(std::size_t n_tasks, int n_threads,
                  const std::function<void(std::size_t task, int thread)>& fn);

}  // namespace swc
