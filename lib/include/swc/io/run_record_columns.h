// swc/io/run_record_columns.h — the columns of the two CSV files of a run record
// (io/run_record.h), exactly as its writers write them: the trajectory's header (t, the leading
// columns, the state components written, the kind's columns) and the events' header (t, guard,
// the states before and after when written, the kind's columns). The writers take their headers
// from these functions, so what they return is what a file of that run has; `swc simulate
// --columns` prints them.
#pragma once

#include <string>
#include <vector>

#include "swc/io/run_record.h"

namespace swc::io {

std::vector<std::string> trajectory_csv_columns(const RunRecord& r);
std::vector<std::string> events_csv_columns(const RunRecord& r);
/// The two as text, one line each: "trajectory: t,...\nevents: t,guard,...\n".
std::string csv_columns_text(const RunRecord& r);

}  // namespace swc::io
