#include "swc/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <vector>

#include "swc/core/error.h"
#include "swc/io/output_policy.h"

namespace swc::io {
namespace {

[[noreturn]] void fail(const std::string& what, const std::string& path) {
  const int e = errno;
  throw std::system_error(e, std::generic_category(), what + " '" + path + "'");
}

std::string directory_of(const std::string& path) {
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  return dir.empty() ? std::string(".") : dir.string();
}

/// Makes a completed rename durable. Failure here is not fatal: the file is already in place.
void sync_directory(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

bool g_discard = false;
std::vector<std::string> g_run_provenance;

}  // namespace

void discard_outputs(bool discard) {
  g_discard = discard;
}
bool outputs_discarded() {
  return g_discard;
}
void set_run_provenance(std::vector<std::string> lines) {
  g_run_provenance = std::move(lines);
}
const std::vector<std::string>& run_provenance() {
  return g_run_provenance;
}

void require_writable_path(const std::string& path, std::string_view what) {
  const std::string w(what);
  if (path.empty()) throw InvalidArgument(w + ": empty file name");
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw InvalidArgument(w + " '" + path + "' is a directory: expected a file name");
  const std::string dir = directory_of(path);
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw InvalidArgument(w + " '" + path + "': directory '" + dir + "' does not exist");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InvalidArgument(w + " '" + path + "': directory '" + dir + "' is not writable");
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  require_writable_path(path_, "output file");
  if (g_discard) {  // io/output_policy.h: checked as usual, written nowhere (temp_ stays empty)
    file_ = std::fopen("/dev/null", "wb");
    if (file_ == nullptr) fail("cannot open", "/dev/null");
    return;
  }
  temp_ = path_ + ".tmp." + std::to_string(::getpid());
  file_ = std::fopen(temp_.c_str(), "wb");
  if (file_ == nullptr)
    throw InvalidArgument("output file '" + path_ + "' cannot be created: " + std::strerror(errno));
}

AtomicFile::~AtomicFile() {
  if (file_ != nullptr) std::fclose(file_);
  if (!committed_ && !temp_.empty()) std::remove(temp_.c_str());
}

void AtomicFile::write(std::string_view bytes) {
  SWC_CHECK(file_ != nullptr && !committed_, "write after commit: " + path_);
  if (bytes.empty()) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
    fail("cannot write", temp_);
}

void AtomicFile::commit() {
  SWC_CHECK(file_ != nullptr && !committed_, "commit twice: " + path_);
  if (temp_.empty()) {  // discarded output
    std::fclose(file_);
    file_ = nullptr;
    committed_ = true;
    return;
  }
  if (std::fflush(file_) != 0) fail("cannot write", temp_);
  if (::fsync(::fileno(file_)) != 0) fail("cannot fsync", temp_);
  std::FILE* f = file_;
  file_ = nullptr;
  if (std::fclose(f) != 0) fail("cannot close", temp_);
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) fail("cannot rename onto", path_);
  committed_ = true;
  sync_directory(directory_of(path_));
}

void write_text_atomic(const std::string& path, std::string_view content) {
  AtomicFile f(path);
  f.write(content);
  f.commit();
}

}  // namespace swc::io
