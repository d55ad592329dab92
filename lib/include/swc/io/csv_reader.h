// swc/io/csv_reader.h — the one reader of CSV tables (swc's own outputs and the user's input
// files: batch --x0-csv, floquet --from, continue --start).
//
// What a file may contain, line by line ('\n' ends a line; a '\r' before it is dropped, so CRLF
// files read the same; the last line may or may not end in a newline; a UTF-8 byte-order mark at
// the start is skipped):
//   - comment lines: the first non-blank character is '#' (swc's provenance lines), anywhere;
//   - blank lines (only spaces and tabs), anywhere: skipped;
//   - one header row, the first other line: column names separated by ',', blanks around a name
//     dropped; names must be non-empty and distinct;
//   - data rows: as many ',' separated cells as the header, blanks around a cell dropped (a cell
//     may be empty).
// Not supported, refused with the line number: quoted cells (a '"' anywhere; swc never writes
// them), a row with another number of cells than the header, a NUL byte.
// An empty file, or one with only comments, has no header: refused. A header without data rows
// is a table with no rows (the caller decides whether that is an error).
// Cells are text; number() reads one through io::parse_number (io/number.h), so "nan" and "inf"
// cells are refused where a number is needed and allowed elsewhere (the lambda columns of a
// fixed-point file).
//
// Every error is a swc::InvalidArgument that starts with the source (e.g. "--x0-csv
// 'states.csv'") and names the line.
//
//   const io::CsvTable t = io::read_csv("states.csv", "--x0-csv 'states.csv'");
//   const int q1 = t.require_column("q1");
//   for (std::size_t r = 0; r < t.rows.size(); ++r) double v = t.number(r, q1);
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace swc::io {

struct CsvTable {
  struct Row {
    long line = 0;                   ///< 1-based line number in the file
    std::vector<std::string> cells;  ///< header.size() cells
  };
  std::string source;               ///< names the file in messages
  long header_line = 0;             ///< 1-based line number of the header
  std::vector<std::string> header;  ///< column names
  std::vector<Row> rows;            ///< data rows, in file order

  /// The index of the column called name, or -1.
  int column(std::string_view name) const;
  /// The index of the column called name; throws naming the source, the header and `expected`
  /// (e.g. "a swc fixed-point CSV with columns q1,q2,qd1,qd2") when there is none.
  int require_column(std::string_view name, std::string_view expected) const;
  /// rows[r].cells[c] as a finite double; throws "<source> line <n>: <column> = '<cell>' is
  /// invalid: expected a finite number".
  double number(std::size_t r, int c) const;
  /// Throws "<source> has no data rows" when rows is empty.
  void require_rows() const;
};

/// The table in text; source names it in messages.
CsvTable parse_csv(std::string_view text, std::string source);

/// The table in the file at path (read in binary: CRLF stays visible to parse_csv); throws
/// swc::InvalidArgument when it cannot be read.
CsvTable read_csv(const std::string& path, std::string source);

}  // namespace swc::io
