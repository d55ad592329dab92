#include "bench.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "swc/core/error.h"

namespace swc::cli {
namespace {

/// swc-bench beside the running executable.
std::string bench_path() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw InternalError("swc bench: cannot read /proc/self/exe: " + ec.message());
  return (self.parent_path() / "swc-bench").string();
}

/// Replaces this process with `swc-bench args...`; returns only by throwing.
void exec_bench(const std::vector<std::string>& args) {
  const std::string path = bench_path();
  std::vector<std::string> words{path};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  std::fflush(nullptr);
  ::execv(path.c_str(), argv.data());
  const int e = errno;
  throw InvalidArgument("swc bench runs swc-bench from swc's directory, and " + path +
                        (e == ENOENT ? " does not exist" : ": " + std::string(std::strerror(e))) +
                        ": build it (CMake target swc-bench) or install it beside swc");
}

}  // namespace

void add_bench_command(CLI::App& app, const Context& /*ctx*/, int* /*exit_code*/) {
  CLI::App* cmd = app.add_subcommand(
      "bench",
      "Throughput benchmark: batched SIMD integrator on all cores and on one core, the scalar "
      "DOP853 path and CVODES, side by side at matched accuracy; memory and fraction of peak "
      "(runs swc-bench, beside swc; `swc bench --help` lists its options).");
  // Every argument after `bench`, --help included, is swc-bench's: none is parsed here.
  cmd->prefix_command();
  cmd->set_help_flag();
  cmd->callback([cmd] { exec_bench(cmd->remaining()); });
}

}  // namespace swc::cli
