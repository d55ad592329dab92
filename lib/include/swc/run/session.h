// swc/run/session.h — long computations as maps over blocks of independent work items: spread
// over processes (MPI), journaled so that a killed run resumes, with a progress line.
//
//   // In a library function: the items' results, in item order, on every process.
//   std::vector<Outcome> r = run::map_items<Outcome>(
//       "states", x0s.size(), 256,
//       [&](std::size_t b, std::size_t e) { return classify(x0s.subspan(b, e - b)); },
//       encode_outcome, decode_outcome);
//
//   // In a program: how maps run (default: here, in order, no journal, no progress).
//   run::Session s(run::SessionOptions{.label = "swc region", .journal = "out.csv.journal"}, &mpi);
//   run::ScopedSession use(s);
//   ... library calls ...;  write the output (rank 0);  s.complete();
//
// The model. A run is a deterministic sequence of maps (the n-th call of map_blocks in a session
// is map n). A map cuts items [0, n_items) into blocks of `block` items (the last may be
// shorter); compute(begin, end) turns one block into bytes (its items' results, encoded with
// core/bytes.h) and must depend on nothing but the block, so any process may compute any block
// and the results cannot depend on which one did, nor on how many there were. Every process of
// the run executes the same program: each map_blocks call is collective, and returns all blocks'
// bytes, in block order, on every process, so later maps (and the output) see the same results
// everywhere. Only rank 0 writes files (io/atomic_file.h: io::discard_outputs).
//
// Work sharing (Transport). LocalTransport computes the blocks in order in the calling thread.
// The MPI transport (run/mpi_transport.h) hands blocks out one at a time to whichever process
// asks next, rank 0 included (dynamic load balancing: a block of falls costs less than a block of
// long walks); each process computes its block with all its threads (compute's own parallelism).
//
// Journal (run/journal.h). With SessionOptions::journal set, rank 0 appends every finished block
// to the journal, created at the run's first map. With resume, blocks already in the journal
// are not computed again: the journal's header must carry this run's identity (swc version and
// build, command, arguments), else the run is refused (swc::InvalidArgument on every rank; exit
// 2). complete() deletes the journal after the output is committed.
//
// Progress (run/progress.h): rank 0 shows items done / total per map, with `what` naming them.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "swc/core/bytes.h"
#include "swc/run/progress.h"

namespace swc::run {

/// How the blocks of a map are shared among the processes of a run. Every method is collective
/// (all processes call it, in the same order, with the same arguments).
class Transport {
 public:
  virtual ~Transport() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  /// For provenance: "local" or "MPI (<library version>)".
  virtual std::string name() const = 0;
  /// Computes each block in `todo` once on some process (compute(b) there) and calls done(b,
  /// bytes) on rank 0, in the calling thread, for each as it finishes (any order). A process
  /// whose compute throws ends the whole run (the MPI transport aborts it with the message).
  virtual void distribute(std::span<const std::uint64_t> todo,
                          const std::function<std::string(std::uint64_t)>& compute,
                          const std::function<void(std::uint64_t, std::string&&)>& done) = 0;
  /// Rank 0's `bytes` on every process.
  virtual void broadcast(std::string& bytes) = 0;
};

/// One process: blocks computed in order in the calling thread; exceptions propagate.
class LocalTransport final : public Transport {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  std::string name() const override { return "local"; }
  void distribute(std::span<const std::uint64_t> todo,
                  const std::function<std::string(std::uint64_t)>& compute,
                  const std::function<void(std::uint64_t, std::string&&)>& done) override;
  void broadcast(std::string&) override {}
};

struct SessionOptions {
  std::string label = "swc";  ///< prefix of the progress line, e.g. "swc region"
  std::string journal;        ///< journal path ("" = none)
  bool resume = false;        ///< continue the journal if it exists (else start it)
  std::string identity;       ///< the journal header: a JSON object (run/journal.h)
  ProgressMode progress = ProgressMode::Off;
};

/// Where a map's results are needed: on every process (later maps or the output depend on them:
/// the default), or on rank 0 only (it alone writes them; the others then get none, and do not
/// hold a copy of every result: memory per process stays that of its own blocks).
enum class Results { Everywhere, RootOnly };

class Session {
 public:
  /// transport: nullptr = a LocalTransport owned by the session. Not owned otherwise.
  explicit Session(SessionOptions o = {}, Transport* transport = nullptr);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  int rank() const { return t_->rank(); }
  int ranks() const { return t_->size(); }
  bool is_root() const { return t_->rank() == 0; }
  const Transport& transport() const { return *t_; }

  /// Computes blocks [0, ceil(n_items / block)) of this map (see the header comment); returns
  /// their bytes in block order on every process (Results::RootOnly: on rank 0; the others get
  /// an empty vector). block >= 1.
  std::vector<std::string> map_blocks(
      std::string_view what, std::uint64_t n_items, std::uint64_t block,
      const std::function<std::string(std::uint64_t begin, std::uint64_t end)>& compute,
      Results where = Results::Everywhere);

  /// The run's outputs are committed: deletes the journal (rank 0). Without this call (an
  /// exception, a kill) the journal stays for --resume.
  void complete();

  /// Blocks taken from the journal instead of computed, and blocks computed, so far.
  std::uint64_t blocks_resumed() const { return resumed_; }
  std::uint64_t blocks_computed() const { return computed_; }
  /// Bytes cut from a damaged journal end when it was resumed.
  std::uint64_t journal_damaged_bytes() const;

 private:
  struct Impl;
  void open_journal();
  SessionOptions o_;
  std::unique_ptr<LocalTransport> own_;
  Transport* t_;
  std::unique_ptr<Impl> impl_;
  std::uint32_t maps_ = 0;
  std::uint64_t resumed_ = 0, computed_ = 0;
};

/// The session library functions map through: the innermost ScopedSession's, else a local one
/// without journal or progress (one per thread).
Session& current_session();

/// Makes `s` the current session of this thread for the object's lifetime.
class ScopedSession {
 public:
  explicit ScopedSession(Session& s);
  ~ScopedSession();
  ScopedSession(const ScopedSession&) = delete;
  ScopedSession& operator=(const ScopedSession&) = delete;

 private:
  Session* previous_;
};

/// Typed map over items [0, n) of the current session: compute(begin, end) returns the block's
/// results (end - begin of them, in order); encode(ByteWriter&, const R&) and
/// decode(ByteReader&) -> R must round-trip every field exactly. Returns all n results in order
/// (Results::RootOnly: on rank 0 of a distributed run; an empty vector on the others).
template <class R, class Compute, class Encode, class Decode>
std::vector<R> map_items(std::string_view what, std::size_t n, std::size_t block, Compute&& compute,
                         Encode&& encode, Decode&& decode, Results where = Results::Everywhere) {
  const std::vector<std::string> blocks = current_session().map_blocks(
      what, n, block,
      [&](std::uint64_t b, std::uint64_t e) {
        const std::vector<R> r = compute(static_cast<std::size_t>(b), static_cast<std::size_t>(e));
        ByteWriter w;
        w.put(static_cast<std::uint64_t>(r.size()));
        for (const R& x : r) encode(w, x);
        return std::move(w).str();
      },
      where);
  std::vector<R> out;
  if (where == Results::RootOnly && !current_session().is_root()) return out;
  out.reserve(n);
  for (const std::string& s : blocks) {
    ByteReader rd(s);
    const auto k = rd.get<std::uint64_t>();
    for (std::uint64_t i = 0; i < k; ++i) out.push_back(decode(rd));
    rd.expect_end();
  }
  if (out.size() != n) throw std::logic_error("map_items: a block returned the wrong count");
  return out;
}

}  // namespace swc::run
