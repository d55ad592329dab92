// swc/run/journal.h — the append-only record of finished work blocks that lets a killed run
// resume (run/session.h writes it; users see it as "<output>.journal" beside the output).
//
//   Journal j = Journal::create("region.csv.journal", identity);      // a new run
//   j.append({map, n_blocks, block, bytes});                          // after each block
//   ...                                                               // output committed:
//   j.remove();
//
//   std::vector<JournalBlock> done;                                   // after a kill:
//   Journal j = Journal::resume("region.csv.journal", identity, done);
//
// File format (version 1). A sequence of records
//   "SWCJ"  kind (1 byte: 'H' header, 'B' block)  length (u64 LE)  payload  crc (u32 LE)
// where crc is the CRC-32 (IEEE 802.3, zlib's crc32) of kind, length and payload. The first
// record is the header: its payload is the run's identity, a JSON object (swc version, build,
// command and the arguments that determine the results: run/session.h). A block record's payload
// is map (u32), n_items (u64), items per block (u64), block (u64), then the block's encoded
// results.
//
// Durability. Each record is written with one write(2) and then fdatasync(2): after append()
// returns, the record survives a kill of the process (SIGKILL included) and a crash of the
// machine. A kill during a write leaves at most one damaged record at the end; resume() reads
// records up to the first one that is incomplete or fails its CRC, truncates the file there
// (damaged_bytes() tells how much was cut) and appends after it, so that block is computed again.
//
// Errors: create() on an existing file, resume() of a file whose header is damaged or whose
// identity differs from the given one (another swc version or build, other arguments: the
// message names the first field that differs), throw swc::InvalidArgument; I/O failures throw
// std::system_error naming the path.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace swc::run {

/// CRC-32 (IEEE 802.3 polynomial 0xEDB88320 reflected, initial and final xor 0xFFFFFFFF), as
/// zlib's crc32: crc32("123456789") = 0xCBF43926. `crc` continues a previous value.
std::uint32_t crc32(std::string_view bytes, std::uint32_t crc = 0);

/// FNV-1a, 64 bits (offset basis 14695981039346656037, prime 1099511628211).
std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t h = 14695981039346656037ull);

/// One finished block of one map (the n-th map_blocks call of a run: run/session.h).
struct JournalBlock {
  std::uint32_t map = 0;
  std::uint64_t n_items = 0;     ///< items of the map
  std::uint64_t block_size = 0;  ///< items per block
  std::uint64_t block = 0;       ///< this block's index: items [block x block_size, ...)
  std::string bytes;
};

class Journal {
 public:
  /// A new journal at path holding the header record. Throws swc::InvalidArgument if path
  /// exists (a journal of an interrupted run is resumed or deleted, never overwritten).
  static Journal create(const std::string& path, const std::string& identity);
  /// Opens the journal at path for resuming: checks its header against identity, appends its
  /// valid block records to `blocks` (file order) and truncates a damaged tail.
  static Journal resume(const std::string& path, const std::string& identity,
                        std::vector<JournalBlock>& blocks);

  Journal(Journal&& o) noexcept;
  Journal& operator=(Journal&& o) noexcept;
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;
  ~Journal();

  /// Writes one block record and makes it durable (write + fdatasync).
  void append(const JournalBlock& b);
  /// Closes and deletes the file.
  void remove();

  const std::string& path() const { return path_; }
  /// Bytes cut off the end by resume() (0: the journal ended on a complete record).
  std::uint64_t damaged_bytes() const { return damaged_; }

  /// Encodes one record (exposed for tests that damage journals on purpose).
  static std::string encode_record(char kind, std::string_view payload);

 private:
  Journal(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
  void write_all(std::string_view bytes);
  std::string path_;
  int fd_ = -1;
  std::uint64_t damaged_ = 0;
};

}  // namespace swc::run
