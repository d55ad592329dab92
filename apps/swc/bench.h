// apps/swc/bench.h — `swc bench ARGS...`: the throughput benchmark, which is an executable of its
// own, swc-bench (bench/harness/bench_command.h: the workloads, options and output). swc bench
// execs the swc-bench in the directory of the running swc (/proc/self/exe: build/bin/ in a
// build tree, <prefix>/bin/ when installed) with ARGS unchanged, so its output and exit code are
// swc-bench's. When there is no swc-bench there (or it cannot be run), exit 2 with one
// "swc: error: " line naming the path looked at.
#pragma once

#include <CLI/CLI.hpp>

#include "common.h"

namespace swc::cli {

/// Adds the `bench` subcommand to app: every argument after `bench` goes to swc-bench (its
/// --help too). ctx and exit_code are not used: on success the process is swc-bench's.
void add_bench_command(CLI::App& app, const Context& ctx, int* exit_code);

}  // namespace swc::cli
