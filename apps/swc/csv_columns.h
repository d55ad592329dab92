// apps/swc/csv_columns.h — what `--columns` prints in the subcommands that write CSV files (batch,
// fixed-point, floquet, continue; `swc simulate --columns` prints io::csv_columns_text of its run
// record, io/run_record_columns.h): one line per file the run would write, "<role>: a,b,c", the
// columns being those the file's writer takes its header from.
//
//   return print_csv_columns({{"branch", branch_header(layout)},
//                             {"bifurcations", bifurcations_header(layout)}});
#pragma once

#include <fmt/format.h>

#include <string>
#include <vector>

#include "common.h"

namespace swc::cli {

/// The header of one CSV file of a run, and the role that names the file in --columns' output.
struct CsvColumns {
  std::string role;                  ///< e.g. "table", "orbit", "branch"
  std::vector<std::string> columns;  ///< the header, in file order
};

/// "<role>: a,b,c\n" for each file, in order.
inline std::string csv_columns_text(const std::vector<CsvColumns>& files) {
  std::string s;
  for (const CsvColumns& f : files) s += fmt::format("{}: {}\n", f.role, fmt::join(f.columns, ","));
  return s;
}

/// Prints csv_columns_text(files) on stdout; returns kExitOk.
inline int print_csv_columns(const std::vector<CsvColumns>& files) {
  fmt::print("{}", csv_columns_text(files));
  return kExitOk;
}

}  // namespace swc::cli
