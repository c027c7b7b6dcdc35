#include "progress_display.hpp"

#include <algorithm>

#include <cstdio>
#include <string>

namespace bridgemc::study {

namespace {
std::string Duration(double s) {
  if (!(s >= 0) || s > 1e7) return "--:--";
  const long t = static_cast<long>(s + 0.5);
  char buf[32];
  if (t >= 3600) {
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  }
  return buf;
}
}  // namespace

ProgressDisplay::ProgressDisplay(std::ostream& out, long total, bool tty)
    : out_(out),
      total_(total),
      tty_(tty),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_),
      expected_(total) {}

double ProgressDisplay::rate() const {
  const double el =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return el > 0 ? done_ / el : 0.0;
}

void ProgressDisplay::Update(long done, long spared) {
  done_ = done;
  expected_ = std::clamp(total_ - spared, done, total_);
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (since < (tty_ ? 0.2 : 5.0)) return;
  last_print_ = now;
  Print(done, false);
}

void ProgressDisplay::Finish(long done) {
  done_ = done;
  Print(done, true);
}

void ProgressDisplay::Print(long done, bool final) {
  // Against what the stopping rule is expected to need where it spares samples ("~N of the
  // budget's M"), else against the budget; the final line against what was done.
  const long expected = final ? done : expected_;
  const double r = rate();
  const double eta = r > 0 ? (expected - done) / r : -1;
  const double frac = expected > 0 ? static_cast<double>(done) / expected : 1.0;
  char of[32], note[96] = "";
  std::snprintf(of, sizeof of, "%s%ld", expected < total_ && !final ? "~" : "", expected);
  if (expected < total_)
    std::snprintf(note, sizeof note,
                  final ? "; budget %ld" : "; ~ the stopping rule's estimate, budget %ld", total_);
  char line[240];
  if (tty_) {
    const int width = 30, fill = static_cast<int>(frac * width + 0.5);
    std::string bar(fill, '=');
    if (fill < width) bar += '>' + std::string(width - fill - 1, ' ');
    std::snprintf(line, sizeof line, "\r[%s] %5.1f %%  %ld/%s samples  %.0f sims/s  ETA %s  ",
                  bar.c_str(), 100 * frac, done, of, r, Duration(eta).c_str());
    out_ << line;
    if (final) out_ << "\n";
  } else {
    std::snprintf(line, sizeof line, "progress: %ld/%s samples (%.1f %%%s), %.0f sims/s, ETA %s\n",
                  done, of, 100 * frac, note, r, Duration(eta).c_str());
    out_ << line;
  }
  out_.flush();
}

}  // namespace bridgemc::study
