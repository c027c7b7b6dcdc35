#include "progress_display.hpp"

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
      last_print_(start_) {}

double ProgressDisplay::rate() const {
  const double el =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return el > 0 ? done_ / el : 0.0;
}

void ProgressDisplay::Update(long done) {
  done_ = done;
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
  const double r = rate();
  const double eta = r > 0 ? (total_ - done) / r : -1;
  const double frac = total_ > 0 ? static_cast<double>(done) / total_ : 1.0;
  char line[160];
  if (tty_) {
    const int width = 30, fill = static_cast<int>(frac * width + 0.5);
    std::string bar(fill, '=');
    if (fill < width) bar += '>' + std::string(width - fill - 1, ' ');
    std::snprintf(line, sizeof line, "\r[%s] %5.1f %%  %ld/%ld samples  %.0f sims/s  ETA %s  ",
                  bar.c_str(), 100 * frac, done, total_, r, Duration(eta).c_str());
    out_ << line;
    if (final) out_ << "\n";
  } else {
    std::snprintf(line, sizeof line, "progress: %ld/%ld samples (%.1f %%), %.0f sims/s, ETA %s\n",
                  done, total_, 100 * frac, r, Duration(eta).c_str());
    out_ << line;
  }
  out_.flush();
}

}  // namespace bridgemc::study
