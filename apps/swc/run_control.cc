#include "run_control.h"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "common.h"
#include "swc/core/cpus.h"
#include "swc/core/error.h"
#include "swc/core/parallel.h"
#include "swc/io/output_policy.h"
#include "swc/run/journal.h"
#include "swc/run/session.h"

namespace swc::cli {
namespace {

run::Transport* g_transport = nullptr;

std::string hex(std::uint64_t h) {
  return fmt::format("{:016x}", h);
}

/// FNV-1a of a file's bytes ("" if it cannot be read).
std::string file_hash(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return "";
  std::uint64_t h = 14695981039346656037ull;
  std::string buf(1 << 16, '\0');
  while (f) {
    f.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    h = run::fnv1a64(std::string_view(buf.data(), static_cast<std::size_t>(f.gcount())), h);
  }
  return hex(h);
}

const std::set<std::string> kNoEffect = {"--threads",  "--width", "--out", "--resume",
                                         "--progress", "--quiet", "--help"};
const std::set<std::string> kInputFiles = {"--model", "--x0-csv"};

}  // namespace

void add_run_control_options(CLI::App& cmd, RunControl& rc) {
  cmd.add_flag("--resume", rc.resume,
               "Continue an interrupted run from its journal <out>.journal (computes only what is "
               "missing; refused if the journal is from other arguments or another swc build)");
  auto* p = cmd.add_flag("--progress", rc.progress,
                         "Show progress on stderr even when it is not a terminal (one line every "
                         "5 s)");
  auto* q = cmd.add_flag("--quiet", rc.quiet, "No progress line (default: shown on a terminal)");
  p->excludes(q);
}

void set_process_transport(run::Transport* t) {
  g_transport = t;
}
run::Transport* process_transport() {
  return g_transport;
}

std::string run_identity(const CLI::App& cmd) {
  nlohmann::ordered_json j;
  j["format"] = 1;
  j["swc_version"] = SWC_VERSION;
  j["build"] = file_hash("/proc/self/exe");
  j["command"] = cmd.get_name();
  nlohmann::ordered_json args = nlohmann::ordered_json::object(), inputs = args;
  for (const CLI::Option* o : cmd.get_options()) {
    const std::string name = o->get_name();
    if (kNoEffect.contains(name) || o->count() == 0) continue;
    args[name] = o->results();
    if (kInputFiles.contains(name))
      for (const auto& v : o->results()) inputs[v] = file_hash(v);
  }
  j["arguments"] = args;
  j["inputs"] = inputs;
  return j.dump();
}

int run_in_session(const CLI::App& cmd, const RunControl& rc, const std::string& out,
                   const std::function<int()>& body) {
  if (rc.resume && out.empty())
    throw InvalidArgument("--resume needs --out: the journal is kept beside the output file");
  run::SessionOptions so;
  so.label = "swc " + cmd.get_name();
  so.progress = rc.quiet      ? run::ProgressMode::Off
                : rc.progress ? run::ProgressMode::On
                              : run::ProgressMode::Auto;
  so.resume = rc.resume;
  if (!out.empty()) {
    so.journal = out + ".journal";
    so.identity = run_identity(cmd);
  }
  run::Transport* t = process_transport();
  if (t != nullptr) {
    int threads = 0;
    if (const CLI::Option* o = cmd.get_option_no_throw("--threads"); o && o->count() > 0)
      threads = o->as<int>();
    io::set_run_provenance(
        {fmt::format("run: {} process{} ({}), {} threads each", t->size(),
                     t->size() == 1 ? "" : "es", t->name(), resolve_threads(threads))});
    // Open MPI binds each rank to one core by default for up to two ranks: threads beyond the
    // binding share that core.
    if (resolve_threads(threads) > usable_cpus())
      fmt::print(stderr,
                 "swc {}: warning: {} threads per process, but the launcher lets this process use "
                 "{} CPU{}: they share it; give mpirun --bind-to none (or --map-by slot:PE={}), "
                 "or use --threads {}\n",
                 cmd.get_name(), resolve_threads(threads), usable_cpus(),
                 usable_cpus() == 1 ? "" : "s", resolve_threads(threads), usable_cpus());
  }
  run::Session s(so, t);
  run::ScopedSession use(s);
  const int code = body();
  if (code == kExitOk || code == kExitNumerical) s.complete();
  return code;
}

}  // namespace swc::cli
