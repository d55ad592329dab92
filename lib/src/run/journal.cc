#include "swc/run/journal.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <nlohmann/json.hpp>
#include <system_error>

#include "swc/core/bytes.h"
#include "swc/core/error.h"

namespace swc::run {
namespace {

constexpr std::string_view kMagic = "SWCJ";
constexpr std::size_t kRecordOverhead = 4 + 1 + 8 + 4;  // magic, kind, length, crc
constexpr std::uint64_t kMaxPayload = std::uint64_t(1) << 40;

std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}

[[noreturn]] void fail(const std::string& what, const std::string& path) {
  const int e = errno;
  throw std::system_error(e, std::generic_category(), what + " journal '" + path + "'");
}

/// The first field in which two identities differ, as "field: journal X, this run Y".
std::string identity_difference(const std::string& journal, const std::string& now) {
  const auto a = nlohmann::json::parse(journal, nullptr, false);
  const auto b = nlohmann::json::parse(now, nullptr, false);
  if (a.is_discarded() || !a.is_object() || !b.is_object()) return "its header is not readable";
  for (const auto& [k, v] : b.items()) {
    if (!a.contains(k)) return k + " missing in the journal";
    if (a[k] == v) continue;
    if (v.is_object() && a[k].is_object()) {
      for (const auto& [k2, v2] : v.items())
        if (!a[k].contains(k2) || a[k][k2] != v2)
          return k + " " + k2 + ": journal " + (a[k].contains(k2) ? a[k][k2].dump() : "(unset)") +
                 ", this run " + v2.dump();
      for (const auto& [k2, v2] : a[k].items())
        if (!v.contains(k2)) return k + " " + k2 + ": journal " + v2.dump() + ", this run (unset)";
    }
    return k + ": journal " + a[k].dump() + ", this run " + v.dump();
  }
  for (const auto& [k, v] : a.items())
    if (!b.contains(k)) return k + " only in the journal";
  return "";
}

}  // namespace

std::uint32_t crc32(std::string_view bytes, std::uint32_t crc) {
  static const std::array<std::uint32_t, 256> table = make_crc_table();
  std::uint32_t c = crc ^ 0xFFFFFFFFu;
  for (unsigned char ch : bytes) c = table[(c ^ ch) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t h) {
  for (unsigned char ch : bytes) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  return h;
}

std::string Journal::encode_record(char kind, std::string_view payload) {
  ByteWriter w;
  w.append(kMagic);
  w.put(kind);
  w.put(static_cast<std::uint64_t>(payload.size()));
  w.append(payload);
  const std::uint32_t crc = crc32(std::string_view(w.view()).substr(kMagic.size()));
  w.put(crc);
  return std::move(w).str();
}

Journal Journal::create(const std::string& path, const std::string& identity) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    if (errno == EEXIST)
      throw InvalidArgument("journal '" + path +
                            "' exists (an interrupted run): pass --resume to continue it, or "
                            "delete it to start again");
    fail("cannot create", path);
  }
  Journal j(path, fd);
  j.write_all(encode_record('H', identity));
  return j;
}

Journal Journal::resume(const std::string& path, const std::string& identity,
                        std::vector<JournalBlock>& blocks) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) fail("cannot open", path);
  Journal j(path, fd);
  struct stat st {};
  if (::fstat(fd, &st) != 0) fail("cannot stat", path);
  std::string data(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  while (got < data.size()) {
    const ssize_t n = ::pread(fd, data.data() + got, data.size() - got, static_cast<off_t>(got));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("cannot read", path);
    got += static_cast<std::size_t>(n);
  }
  // Records up to the first damaged one.
  std::size_t pos = 0;
  bool header = true;
  while (pos < data.size()) {
    const std::string_view rest = std::string_view(data).substr(pos);
    if (rest.size() < kRecordOverhead || rest.substr(0, 4) != kMagic) break;
    ByteReader r(rest.substr(4));
    const char kind = r.get<char>();
    const auto len = r.get<std::uint64_t>();
    if (len > kMaxPayload || len > rest.size() - kRecordOverhead) break;
    const std::string_view payload = r.take(static_cast<std::size_t>(len));
    const auto crc = r.get<std::uint32_t>();
    if (crc != crc32(rest.substr(4, 1 + 8 + static_cast<std::size_t>(len)))) break;
    if (header) {
      if (kind != 'H') break;
      if (std::string(payload) != identity) {
        throw InvalidArgument("journal '" + path + "' is from a different run (" +
                              identity_difference(std::string(payload), identity) +
                              "): run without --resume after deleting it, or with the "
                              "arguments and the swc build that wrote it");
      }
      header = false;
    } else {
      if (kind != 'B' || len < 4 + 8 + 8 + 8) break;
      ByteReader p(payload);
      JournalBlock b;
      b.map = p.get<std::uint32_t>();
      b.n_items = p.get<std::uint64_t>();
      b.block_size = p.get<std::uint64_t>();
      b.block = p.get<std::uint64_t>();
      b.bytes = std::string(p.take(p.remaining()));
      blocks.push_back(std::move(b));
    }
    pos += kRecordOverhead + static_cast<std::size_t>(len);
  }
  if (header)
    throw InvalidArgument("journal '" + path +
                          "' has no readable header (not a swc journal, or damaged at its "
                          "start): delete it and run without --resume");
  j.damaged_ = data.size() - pos;
  if (j.damaged_ > 0 && ::ftruncate(fd, static_cast<off_t>(pos)) != 0)
    fail("cannot truncate", path);
  if (::lseek(fd, static_cast<off_t>(pos), SEEK_SET) < 0) fail("cannot seek in", path);
  return j;
}

Journal::Journal(Journal&& o) noexcept
    : path_(std::move(o.path_)), fd_(o.fd_), damaged_(o.damaged_) {
  o.fd_ = -1;
}

Journal& Journal::operator=(Journal&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(o.path_);
    fd_ = o.fd_;
    damaged_ = o.damaged_;
    o.fd_ = -1;
  }
  return *this;
}

Journal::~Journal() {
  if (fd_ >= 0) ::close(fd_);
}

void Journal::write_all(std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail("cannot write", path_);
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
  if (::fdatasync(fd_) != 0) fail("cannot sync", path_);
}

void Journal::append(const JournalBlock& b) {
  ByteWriter p;
  p.put(b.map);
  p.put(b.n_items);
  p.put(b.block_size);
  p.put(b.block);
  p.append(b.bytes);
  write_all(encode_record('B', p.view()));
}

void Journal::remove() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (::unlink(path_.c_str()) != 0 && errno != ENOENT) fail("cannot delete", path_);
}

}  // namespace swc::run
