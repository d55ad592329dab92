#include "swc/run/session.h"

#include <fmt/format.h>
#include <sys/stat.h>

#include <algorithm>
#include <map>
#include <optional>
#include <stdexcept>

#include "swc/core/error.h"
#include "swc/run/journal.h"

namespace swc::run {

void LocalTransport::distribute(std::span<const std::uint64_t> todo,
                                const std::function<std::string(std::uint64_t)>& compute,
                                const std::function<void(std::uint64_t, std::string&&)>& done) {
  for (std::uint64_t b : todo) done(b, compute(b));
}

struct Session::Impl {
  bool opened = false;
  std::optional<Journal> journal;
  std::map<std::pair<std::uint32_t, std::uint64_t>, JournalBlock> resumed;
  Progress progress;
  Impl(const SessionOptions& o, bool root)
      : progress(o.label, root ? o.progress : ProgressMode::Off) {}
};

Session::Session(SessionOptions o, Transport* transport) : o_(std::move(o)) {
  if (transport == nullptr) {
    own_ = std::make_unique<LocalTransport>();
    transport = own_.get();
  }
  t_ = transport;
  impl_ = std::make_unique<Impl>(o_, t_->rank() == 0);
}

Session::~Session() = default;

std::uint64_t Session::journal_damaged_bytes() const {
  return impl_->journal ? impl_->journal->damaged_bytes() : 0;
}

void Session::open_journal() {
  impl_->opened = true;
  if (o_.journal.empty()) return;
  // Rank 0 opens or creates the journal; its verdict goes to every process so that a refused
  // journal ends every rank the same way.
  std::string verdict;  // "" ok, "I<message>" invalid argument, "E<message>" other error
  if (is_root()) {
    try {
      struct stat st {};
      const bool exists = ::stat(o_.journal.c_str(), &st) == 0;
      if (o_.resume && exists) {
        std::vector<JournalBlock> blocks;
        impl_->journal = Journal::resume(o_.journal, o_.identity, blocks);
        for (auto& b : blocks) {
          const auto key = std::make_pair(b.map, b.block);
          if (!impl_->resumed.contains(key)) impl_->resumed.emplace(key, std::move(b));
        }
        std::string note = fmt::format("{}: resuming from {}: {} finished blocks", o_.label,
                                       o_.journal, impl_->resumed.size());
        if (impl_->journal->damaged_bytes() > 0)
          note += fmt::format(
              " (a damaged last record, {} bytes, was cut off: its block is "
              "computed again)",
              impl_->journal->damaged_bytes());
        fmt::print(stderr, "{}\n", note);
      } else {
        impl_->journal = Journal::create(o_.journal, o_.identity);
      }
    } catch (const InvalidArgument& e) {
      verdict = std::string("I") + e.what();
    } catch (const std::exception& e) {
      verdict = std::string("E") + e.what();
    }
  }
  if (ranks() > 1) t_->broadcast(verdict);
  if (!verdict.empty()) {
    if (verdict[0] == 'I') throw InvalidArgument(verdict.substr(1));
    throw std::runtime_error(verdict.substr(1));
  }
}

std::vector<std::string> Session::map_blocks(
    std::string_view what, std::uint64_t n_items, std::uint64_t block,
    const std::function<std::string(std::uint64_t, std::uint64_t)>& compute, Results where) {
  if (block < 1) throw std::invalid_argument("map_blocks: block = 0: expected block >= 1");
  if (!impl_->opened) open_journal();
  const std::uint32_t map = maps_++;
  const std::uint64_t n_blocks = (n_items + block - 1) / block;
  const auto items_of = [&](std::uint64_t b) {
    return std::min(n_items, (b + 1) * block) - b * block;
  };
  std::vector<std::string> out(static_cast<std::size_t>(n_blocks));
  std::vector<std::uint64_t> todo;
  std::uint64_t items_done = 0;
  if (is_root()) {
    for (std::uint64_t b = 0; b < n_blocks; ++b) {
      auto it = impl_->resumed.find({map, b});
      // A record of the same map with another cut (a different block size or item count: a
      // library caller that changed them) is computed again, never reused.
      if (it != impl_->resumed.end() && it->second.n_items == n_items &&
          it->second.block_size == block) {
        out[b] = std::move(it->second.bytes);
        impl_->resumed.erase(it);
        items_done += items_of(b);
        ++resumed_;
      } else {
        todo.push_back(b);
      }
    }
    impl_->progress.start(std::string(what), n_items, items_done);
  }
  t_->distribute(
      todo,
      [&](std::uint64_t b) {
        // Maps inside a block (a library function that maps, called by compute) run locally.
        Session local;
        ScopedSession use(local);
        return compute(b * block, b * block + items_of(b));
      },
      [&](std::uint64_t b, std::string&& bytes) {
        if (impl_->journal) impl_->journal->append({map, n_items, block, b, bytes});
        out[b] = std::move(bytes);
        ++computed_;
        impl_->progress.advance(items_of(b));
      });
  if (is_root()) impl_->progress.finish();
  if (ranks() > 1 && where == Results::RootOnly) {
    if (!is_root()) out.clear();
  } else if (ranks() > 1) {
    std::string all;
    if (is_root()) {
      ByteWriter w;
      w.put(out);
      all = std::move(w).str();
    }
    t_->broadcast(all);
    if (!is_root()) {
      ByteReader r(all);
      r.get(out);
      r.expect_end();
      if (out.size() != n_blocks) throw std::runtime_error("map_blocks: broadcast of wrong size");
    }
  }
  return out;
}

void Session::complete() {
  if (impl_->journal && is_root()) impl_->journal->remove();
  impl_->journal.reset();
}

namespace {
thread_local Session* g_current = nullptr;
}

Session& current_session() {
  if (g_current != nullptr) return *g_current;
  thread_local Session fallback;
  return fallback;
}

ScopedSession::ScopedSession(Session& s) : previous_(g_current) {
  g_current = &s;
}
ScopedSession::~ScopedSession() {
  g_current = previous_;
}

}  // namespace swc::run
