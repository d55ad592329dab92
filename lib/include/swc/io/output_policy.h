// swc/io/output_policy.h — process-wide rules for the files swc writes: which process writes,
// and what every CSV records about the run that made it.
//
//   io::discard_outputs(true);                        // an MPI rank other than 0
//   io::set_run_provenance({"run: 2 processes ..."});   // lines in every CSV's comment block
//
// With discard_outputs(true), io::AtomicFile (and so io::CsvWriter and io::write_text_atomic)
// still checks its path exactly as before (the same errors on every process), but writes to
// nothing and commit() creates no file: the processes of a distributed run compute the same
// results and only rank 0's files appear. Set both before any output is opened.
#pragma once

#include <string>
#include <vector>

namespace swc::io {

void discard_outputs(bool discard);
bool outputs_discarded();

/// Comment lines every io::CsvWriter writes after its version line (default: none).
void set_run_provenance(std::vector<std::string> lines);
const std::vector<std::string>& run_provenance();

}  // namespace swc::io
