// swc/run/progress.h — one line on stderr that tells how far a long run is.
//
//   Progress p("swc region", ProgressMode::Auto);
//   p.start("states", 100000);          // a phase of a run: its items, total
//   p.advance(256);                     // after each finished block
//   p.finish();                         // ends the phase's line
//
// What is shown: "swc region: states 25600/100000 (25.6 %), 2130/s, elapsed 12 s, left 35 s"
// (items already done when the phase started, e.g. recovered from a journal, count as done but
// not in the rate). On a terminal the line is rewritten in place (carriage return and
// erase-line) at most 5 times a second; with ProgressMode::On on something that is not a
// terminal (a log file, a batch job's stderr) a new line is written every `log_interval`
// seconds and at the end of each phase. ProgressMode::Auto shows it only when the stream is a
// terminal; Off never. Nothing goes to stdout.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace swc::run {

enum class ProgressMode { Auto, On, Off };

class Progress {
 public:
  /// fd: the stream written (2 = stderr). log_interval: seconds between lines when not a terminal.
  Progress(std::string label, ProgressMode mode, int fd = 2, double log_interval = 5.0);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  bool enabled() const { return enabled_; }
  void start(std::string what, std::uint64_t total, std::uint64_t already_done = 0);
  void advance(std::uint64_t items);
  void finish();

  /// The text of the line for the given state (no control characters; exposed for tests).
  static std::string format_line(const std::string& label, const std::string& what,
                                 std::uint64_t done, std::uint64_t total, double rate,
                                 double elapsed);

 private:
  void show(bool final);
  using Clock = std::chrono::steady_clock;
  std::string label_, what_;
  int fd_;
  bool enabled_, tty_;
  double interval_;
  std::uint64_t total_ = 0, done_ = 0, base_ = 0;
  Clock::time_point t0_{}, last_{};
  bool open_ = false;
};

}  // namespace swc::run
