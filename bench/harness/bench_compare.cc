#include "bench_compare.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "swc/core/error.h"
#include "swc/io/csv_reader.h"
#include "swc/run/journal.h"

extern char** environ;

namespace swc::cli::bench_compare {
namespace {

template <class T>
void put(std::string& b, const T& v) {
  char c[sizeof(T)];
  std::memcpy(c, &v, sizeof(T));
  b.append(c, sizeof(T));
}

std::string tail(const std::string& path, std::size_t max_chars) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str();
  return s.size() <= max_chars ? s : s.substr(s.size() - max_chars);
}

/// A new directory under /tmp, removed with everything in it when this goes out of scope.
class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/swc-bench-XXXXXX";
    if (::mkdtemp(tmpl) == nullptr)
      throw InternalError("--compare-binary: cannot create a directory in /tmp");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace

std::uint64_t digest(const std::vector<HybridRunResult<4>>& runs) {
  std::uint64_t h = run::fnv1a64("");
  std::string b;
  for (const auto& r : runs) {
    b.clear();
    put(b, static_cast<std::int32_t>(r.termination));
    put(b, r.t_final);
    for (double v : r.x_final) put(b, v);
    put(b, r.steps);
    put(b, r.rejected_steps);
    put(b, r.rhs_evaluations);
    put(b, static_cast<std::uint64_t>(r.events.size()));
    for (const auto& e : r.events) {
      put(b, e.t);
      put(b, static_cast<std::int32_t>(e.guard));
      for (double v : e.x_minus) put(b, v);
      for (double v : e.x_plus) put(b, v);
    }
    h = run::fnv1a64(b, h);
  }
  return h;
}

void require_executable(const std::string& path) {
  struct stat st {};
  if (path.empty() || ::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode) ||
      ::access(path.c_str(), X_OK) != 0)
    throw InvalidArgument("--compare-binary = " + path +
                          ": expected an executable swc (e.g. a portable build's "
                          "build-portable/bin/swc)");
}

Other run_other(const std::string& path, const std::vector<std::string>& args) {
  const TempDir tmp;
  const std::string& dir = tmp.path();
  const std::string csv = dir + "/other.csv", txt = dir + "/other.txt";
  std::vector<std::string> argv_s = {path, "bench", "--batched-only"};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  argv_s.push_back("--out");
  argv_s.push_back(csv);
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, txt.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, path.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0)
    throw InternalError("--compare-binary: cannot start " + path + ": " + std::strerror(rc));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw InternalError("--compare-binary: " + path + " bench --batched-only " +
                        (WIFEXITED(status) ? "exited with " + std::to_string(WEXITSTATUS(status))
                                           : std::string("was killed")) +
                        "; the end of its report:\n" + tail(txt, 2000));

  // The child's CSV (figure,method,n,value,unit: run_batched_only in bench_command.cc), read by
  // the one CSV reader. A file it cannot read is this build's failure or the other's, not bad
  // input: InternalError.
  const std::string source = "--compare-binary: the CSV of " + path + " (" + csv + ")";
  try {
    const io::CsvTable t = io::read_csv(csv, source);
    constexpr const char* kLayout = "figure,method,n,value,unit";
    const int c_figure = t.require_column("figure", kLayout);
    const int c_method = t.require_column("method", kLayout);
    const int c_n = t.require_column("n", kLayout);
    const int c_value = t.require_column("value", kLayout);
    const auto row_of = [&](const char* figure) {
      for (std::size_t r = 0; r < t.rows.size(); ++r)
        if (t.rows[r].cells[static_cast<std::size_t>(c_figure)] == figure) return r;
      throw InternalError(source + " has no '" + figure + "' row");
    };
    Other o;
    const std::size_t wall = row_of("wall");
    o.n = static_cast<long>(t.number(wall, c_n));
    o.seconds = t.number(wall, c_value);
    o.cpu_seconds = t.number(row_of("cpu"), c_value);
    o.threads = static_cast<int>(t.number(row_of("threads"), c_value));
    o.width = static_cast<int>(t.number(row_of("width"), c_value));
    const std::string& hex = t.rows[row_of("digest")].cells[static_cast<std::size_t>(c_method)];
    const auto [end, ec] = std::from_chars(hex.data(), hex.data() + hex.size(), o.digest, 16);
    if (ec != std::errc() || end != hex.data() + hex.size() || hex.empty())
      throw InternalError(source + ": digest = '" + hex + "' is not a hexadecimal number");
    return o;
  } catch (const InvalidArgument& e) {
    throw InternalError(e.what());
  }
}

}  // namespace swc::cli::bench_compare
