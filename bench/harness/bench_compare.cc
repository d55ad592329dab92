#include "bench_compare.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "swc/core/error.h"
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

  // figure,method,n,value,unit
  std::ifstream in(csv);
  std::map<std::string, std::pair<std::string, std::string>> rows;  // figure -> (method, value)
  std::string line;
  long n = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("figure,", 0) == 0) continue;
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) f.push_back(cell);
    if (f.size() < 4) continue;
    rows[f[0]] = {f[1], f[3]};
    n = std::stol(f[2]);
  }
  const auto get = [&](const char* figure) {
    const auto it = rows.find(figure);
    if (it == rows.end())
      throw InternalError(std::string("--compare-binary: ") + path + " wrote no '" + figure +
                          "' row to its CSV (" + csv + ")");
    return it->second;
  };
  Other o;
  o.n = n;
  o.seconds = std::stod(get("wall").second);
  o.cpu_seconds = std::stod(get("cpu").second);
  o.threads = static_cast<int>(std::stod(get("threads").second));
  o.width = static_cast<int>(std::stod(get("width").second));
  o.digest = std::stoull(get("digest").first, nullptr, 16);
  return o;
}

}  // namespace swc::cli::bench_compare
