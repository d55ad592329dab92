// swc/io/atomic_file.h — files that appear complete or not at all.
//
// An AtomicFile writes to "<path>.tmp.<pid>" in the same directory as path. commit() flushes,
// fsyncs, closes and renames it onto path (atomic on POSIX file systems), then fsyncs the
// directory. If the object is destroyed without commit() — typically while an exception unwinds —
// the temporary file is removed, so no half-written output is ever left behind.
//
//   io::AtomicFile f("out/summary.json");
//   f.write(text);
//   f.commit();
//
// Errors: a path whose directory does not exist or cannot be written throws swc::InvalidArgument
// (from the constructor, before anything is written); a failed write, fsync or rename throws
// std::system_error naming the path.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace swc::io {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(std::string_view bytes);
  /// Makes the file visible at path(). Further writes are an error.
  void commit();

  const std::string& path() const { return path_; }
  const std::string& temp_path() const { return temp_; }
  bool committed() const { return committed_; }

 private:
  std::string path_;
  std::string temp_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

/// Writes content to path atomically (an AtomicFile written and committed in one call).
void write_text_atomic(const std::string& path, std::string_view content);

/// Throws swc::InvalidArgument naming `what` (e.g. "--out") unless a file can be created at path:
/// path is not empty, its directory exists and is writable, and path is not a directory.
/// Writes nothing.
void require_writable_path(const std::string& path, std::string_view what);

}  // namespace swc::io
