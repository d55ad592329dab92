#include "swc/io/csv_reader.h"

#include <fstream>
#include <set>
#include <sstream>

#include "swc/core/error.h"
#include "swc/io/number.h"

namespace swc::io {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::vector<std::string> split_cells(std::string_view line) {
  std::vector<std::string> cells;
  for (;;) {
    const auto comma = line.find(',');
    cells.emplace_back(trim(line.substr(0, comma)));
    if (comma == std::string_view::npos) return cells;
    line.remove_prefix(comma + 1);
  }
}

}  // namespace

int CsvTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

int CsvTable::require_column(std::string_view name, std::string_view expected) const {
  const int c = column(name);
  if (c >= 0) return c;
  std::string names;
  for (const auto& h : header) names += (names.empty() ? "" : ",") + h;
  throw InvalidArgument(source + " line " + std::to_string(header_line) + ": the header '" + names +
                        "' has no column " + std::string(name) + ": expected " +
                        std::string(expected));
}

double CsvTable::number(std::size_t r, int c) const {
  const Row& row = rows.at(r);
  return parse_number(
      row.cells.at(static_cast<std::size_t>(c)),
      source + " line " + std::to_string(row.line) + ": " + header.at(static_cast<std::size_t>(c)));
}

void CsvTable::require_rows() const {
  if (rows.empty())
    throw InvalidArgument(source + " has no data rows: expected at least one row after the header");
}

CsvTable parse_csv(std::string_view text, std::string source) {
  CsvTable t;
  t.source = std::move(source);
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  long line_no = 0;
  while (!text.empty()) {
    const auto nl = text.find('\n');
    std::string_view line = text.substr(0, nl);
    text.remove_prefix(nl == std::string_view::npos ? text.size() : nl + 1);
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string where = t.source + " line " + std::to_string(line_no);
    if (line.find('\0') != std::string_view::npos)
      throw InvalidArgument(where + " contains a NUL byte: expected a text file");
    const std::string_view s = trim(line);
    if (s.empty() || s.front() == '#') continue;
    if (s.find('"') != std::string_view::npos)
      throw InvalidArgument(where +
                            " contains '\"': quoted cells are not supported (expected "
                            "plain comma-separated cells)");
    std::vector<std::string> cells = split_cells(s);
    if (t.header.empty()) {
      std::set<std::string> seen;
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (cells[i].empty())
          throw InvalidArgument(where + ": header column " + std::to_string(i + 1) +
                                " has no name: expected non-empty column names");
        if (!seen.insert(cells[i]).second)
          throw InvalidArgument(where + ": column " + cells[i] +
                                " appears twice in the header: expected distinct names");
      }
      t.header = std::move(cells);
      t.header_line = line_no;
      continue;
    }
    if (cells.size() != t.header.size())
      throw InvalidArgument(where + " has " + std::to_string(cells.size()) + " cells: expected " +
                            std::to_string(t.header.size()) + " as in the header (line " +
                            std::to_string(t.header_line) + ")");
    t.rows.push_back({line_no, std::move(cells)});
  }
  if (t.header.empty())
    throw InvalidArgument(t.source + " has no header row: expected a line of column names" +
                          (line_no == 0 ? " (the file is empty)" : ""));
  return t;
}

CsvTable read_csv(const std::string& path, std::string source) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidArgument(source + " cannot be read: expected a readable file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InvalidArgument(source + " cannot be read: expected a readable file");
  return parse_csv(text.str(), std::move(source));
}

}  // namespace swc::io
