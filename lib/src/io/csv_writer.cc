#include "swc/io/csv_writer.h"

#include <charconv>
#include <cmath>

#include "swc/core/error.h"
#include "swc/io/output_policy.h"

namespace swc::io {
namespace {

void append_number(std::string& out, double v) {
  if (std::isnan(v)) {
    out += "nan";
    return;
  }
  if (std::isinf(v)) {
    out += v > 0 ? "inf" : "-inf";
    return;
  }
  char buf[32];
  // Same text as printf("%.17g", v) in the C locale.
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  SWC_CHECK(r.ec == std::errc(), "to_chars failed");
  out.append(buf, r.ptr);
}

void check_plain(std::string_view s) {
  SWC_CHECK(s.find_first_of(",\"\r\n") == std::string_view::npos,
            "CSV string cell contains a separator, quote or line break: " + std::string(s));
}

constexpr std::size_t kFlushBytes = 1 << 16;

}  // namespace

void CsvCell::append_to(std::string& out) const {
  switch (kind_) {
    case Kind::Double: append_number(out, d_); break;
    case Kind::Integer: out += std::to_string(i_); break;
    case Kind::String:
      check_plain(s_);
      out += s_;
      break;
  }
}

std::string format_csv_number(double v) {
  std::string s;
  append_number(s, v);
  return s;
}

CsvWriter::CsvWriter(const std::string& path, const Provenance& provenance) : file_(path) {
  comment(std::string("swc ") + SWC_VERSION);
  for (const auto& line : run_provenance()) comment(line);
  if (!provenance.command_line.empty()) comment("command: " + provenance.command_line);
  if (!provenance.model_json.empty()) comment("model: " + provenance.model_json);
  for (const auto& line : provenance.extra) comment(line);
}

void CsvWriter::comment(std::string_view line) {
  SWC_CHECK(columns_ == 0, "CSV comment after the header: " + path());
  std::size_t start = 0;
  while (true) {
    const std::size_t nl = line.find('\n', start);
    buf_ += "# ";
    buf_ += line.substr(start, nl == std::string_view::npos ? std::string_view::npos : nl - start);
    buf_ += '\n';
    if (nl == std::string_view::npos) break;
    start = nl + 1;
  }
}

void CsvWriter::header(std::span<const std::string> columns) {
  SWC_CHECK(columns_ == 0, "CSV header written twice: " + path());
  SWC_CHECK(!columns.empty(), "CSV header without columns: " + path());
  for (std::size_t i = 0; i < columns.size(); ++i) {
    SWC_CHECK(!columns[i].empty(), "empty CSV column name: " + path());
    check_plain(columns[i]);
    if (i > 0) buf_ += ',';
    buf_ += columns[i];
  }
  buf_ += '\n';
  columns_ = columns.size();
}

void CsvWriter::header(std::initializer_list<std::string> columns) {
  header(std::span<const std::string>(columns.begin(), columns.size()));
}

void CsvWriter::row(std::span<const CsvCell> cells) {
  SWC_CHECK(columns_ > 0, "CSV row before the header: " + path());
  SWC_CHECK(cells.size() == columns_, "CSV row has " + std::to_string(cells.size()) +
                                          " cells, header has " + std::to_string(columns_));
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i > 0) buf_ += ',';
    cells[i].append_to(buf_);
  }
  buf_ += '\n';
  ++rows_;
  flush_buffer(false);
}

void CsvWriter::row(std::initializer_list<CsvCell> cells) {
  row(std::span<const CsvCell>(cells.begin(), cells.size()));
}

void CsvWriter::flush_buffer(bool force) {
  if (!force && buf_.size() < kFlushBytes) return;
  file_.write(buf_);
  buf_.clear();
}

void CsvWriter::commit() {
  SWC_CHECK(columns_ > 0, "CSV file without a header: " + path());
  flush_buffer(true);
  file_.commit();
}

}  // namespace swc::io
