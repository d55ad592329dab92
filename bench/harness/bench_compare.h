// bench/harness/bench_compare.h — the compass workload's batched all-core run by another swc
// build (a portable one, -DSWC_NATIVE=OFF), in the same `swc bench` run, and whether it gives
// the same bits.
//
// `swc bench --compare-binary PATH` starts `PATH bench --batched-only ...` (the same workload,
// tolerances and n; PATH is a swc, whose `bench` runs the swc-bench beside it) right after its
// own batched all-core run, reads the child's CSV (its wall and CPU time, thread count, lane
// width and a digest of every result: io/csv_reader.h) and puts the child's row into the method
// table. The digest is FNV-1a over each run's termination, final time and state,
// step counts and events (time, guard, states before and after), in workload order: two builds
// whose digests agree gave bit-identical results.
//
//   const std::uint64_t d = bench_compare::digest(runs);
//   const bench_compare::Other o = bench_compare::run_other(path, {"--n", "10000", ...});
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "swc/integrate/hybrid_run.h"

namespace swc::cli::bench_compare {

/// FNV-1a digest of the runs (see the top).
std::uint64_t digest(const std::vector<HybridRunResult<4>>& runs);

/// What the other build reported.
struct Other {
  long n = 0;
  int threads = 0, width = 0;
  double seconds = 0, cpu_seconds = 0;  ///< wall and process CPU time of its batched run
  std::uint64_t digest = 0;
};

/// Throws InvalidArgument naming --compare-binary unless path is an executable file.
void require_executable(const std::string& path);

/// Runs `path bench --batched-only <args> --out DIR/other.csv` (its report to DIR/other.txt, DIR
/// a new directory under /tmp, removed afterwards), waits and parses its CSV. Throws
/// InternalError when the child fails (its exit code and the end of its report in the message)
/// or its CSV lacks a figure.
Other run_other(const std::string& path, const std::vector<std::string>& args);

}  // namespace swc::cli::bench_compare
