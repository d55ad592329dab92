#include "swc/run/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>

namespace swc::run {
namespace {

std::string duration(double s) {
  if (!std::isfinite(s) || s < 0.0) return "?";
  if (s < 60.0) return fmt::format("{:.0f} s", s);
  if (s < 3600.0)
    return fmt::format("{:.0f} min {:02.0f} s", std::floor(s / 60.0), std::fmod(s, 60.0));
  return fmt::format("{:.0f} h {:02.0f} min", std::floor(s / 3600.0), std::fmod(s, 3600.0) / 60.0);
}

void write_fd(int fd, const std::string& s) {
  std::string_view b = s;
  while (!b.empty()) {
    const ssize_t n = ::write(fd, b.data(), b.size());
    if (n <= 0) return;  // progress is best effort
    b.remove_prefix(static_cast<std::size_t>(n));
  }
}

}  // namespace

Progress::Progress(std::string label, ProgressMode mode, int fd, double log_interval)
    : label_(std::move(label)), fd_(fd), tty_(::isatty(fd) == 1), interval_(log_interval) {
  enabled_ = mode == ProgressMode::On || (mode == ProgressMode::Auto && tty_);
}

Progress::~Progress() {
  finish();
}

std::string Progress::format_line(const std::string& label, const std::string& what,
                                  std::uint64_t done, std::uint64_t total, double rate,
                                  double elapsed) {
  const double pct =
      total > 0 ? 100.0 * static_cast<double>(done) / static_cast<double>(total) : 100.0;
  const double left = rate > 0.0 ? static_cast<double>(total - done) / rate : NAN;
  const std::string r = rate >= 100.0 ? fmt::format("{:.0f}", rate) : fmt::format("{:.3g}", rate);
  return fmt::format("{}: {} {}/{} ({:.1f} %), {}/s, elapsed {}, left {}", label, what, done, total,
                     pct, r, duration(elapsed), done >= total ? "0 s" : duration(left));
}

void Progress::start(std::string what, std::uint64_t total, std::uint64_t already_done) {
  finish();
  what_ = std::move(what);
  total_ = total;
  done_ = base_ = already_done;
  t0_ = last_ = Clock::now();
  open_ = true;
  if (enabled_ && tty_) show(false);
}

void Progress::advance(std::uint64_t items) {
  if (!open_) return;
  done_ += items;
  if (!enabled_) return;
  const double since = std::chrono::duration<double>(Clock::now() - last_).count();
  if (since >= (tty_ ? 0.2 : interval_)) show(false);
}

void Progress::finish() {
  if (!open_) return;
  if (enabled_) show(true);
  open_ = false;
}

void Progress::show(bool final) {
  last_ = Clock::now();
  const double el = std::chrono::duration<double>(last_ - t0_).count();
  const double rate = el > 0.0 ? static_cast<double>(done_ - base_) / el : 0.0;
  const std::string line = format_line(label_, what_, done_, total_, rate, el);
  if (tty_)
    write_fd(fd_, "\r\033[K" + line + (final ? "\n" : ""));
  else
    write_fd(fd_, line + "\n");
}

}  // namespace swc::run
