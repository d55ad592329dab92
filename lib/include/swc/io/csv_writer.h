// swc/io/csv_writer.h — CSV tables with the swc conventions.
//
// Layout:
//   # swc 0.1.0                                  provenance: swc version (SWC_VERSION),
//   # command: swc simulate --model fig5.json    the full command line,
//   # model: {"m1":5,"m2":1.2,...}               the model as JSON,
//   # controller: swc-pd                         then any lines the caller adds;
//   t,q1,q2,...                                  one header row;
//   0,0.20000000000000001,...                    data rows.
// Numbers are written with 17 significant digits (printf "%.17g", so every double round-trips);
// non-finite values are spelled "nan", "inf", "-inf". Strings are written as is and must not
// contain ',', '"' or a line break (checked). Every row must have as many cells as the header.
//
// The file is written atomically (io/atomic_file.h): nothing appears at `path` until commit(),
// and a writer destroyed without commit() leaves nothing behind.
//
//   io::CsvWriter w("out.csv", {cmdline, io::to_json(model), {"controller: swc-pd"}});
//   w.header({"t", "kind"});
//   w.row({0.5, "touchdown"});
//   w.commit();
#pragma once

#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "swc/io/atomic_file.h"

namespace swc::io {

/// What every swc output file records about how it was made.
struct Provenance {
  std::string command_line;        ///< the full command line, shell-quoted
  std::string model_json;          ///< io::to_json(model); omitted when empty
  std::vector<std::string> extra;  ///< further comment lines, e.g. "controller: swc-pd"
};

/// One CSV cell: a number (double or integer) or a string (not copied; must outlive row()).
class CsvCell {
 public:
  CsvCell(double v) : kind_(Kind::Double), d_(v) {}
  CsvCell(int v) : kind_(Kind::Integer), i_(v) {}
  CsvCell(long v) : kind_(Kind::Integer), i_(v) {}
  CsvCell(long long v) : kind_(Kind::Integer), i_(v) {}
  CsvCell(std::string_view s) : kind_(Kind::String), s_(s) {}
  CsvCell(const char* s) : kind_(Kind::String), s_(s) {}
  CsvCell(const std::string& s) : kind_(Kind::String), s_(s) {}

  /// Appends the cell's text to out.
  void append_to(std::string& out) const;

 private:
  enum class Kind { Double, Integer, String };
  Kind kind_;
  double d_ = 0.0;
  long long i_ = 0;
  std::string_view s_;
};

/// The CSV spelling of a double: 17 significant digits, "nan", "inf", "-inf".
std::string format_csv_number(double v);

class CsvWriter {
 public:
  /// Opens the temporary file and writes the provenance comments. Throws swc::InvalidArgument
  /// when the file cannot be created (see AtomicFile).
  CsvWriter(const std::string& path, const Provenance& provenance);

  /// A further "# " comment line; only before header(). Line breaks start new comment lines.
  void comment(std::string_view line);
  /// The header row; exactly once, before any row.
  void header(std::span<const std::string> columns);
  void header(std::initializer_list<std::string> columns);
  /// One data row with as many cells as the header.
  void row(std::span<const CsvCell> cells);
  void row(std::initializer_list<CsvCell> cells);
  /// Flushes, fsyncs and renames the file into place.
  void commit();

  const std::string& path() const { return file_.path(); }
  long rows() const { return rows_; }

 private:
  void flush_buffer(bool force);

  AtomicFile file_;
  std::string buf_;
  std::size_t columns_ = 0;
  long rows_ = 0;
};

}  // namespace swc::io
