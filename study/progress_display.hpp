// Progress of a running study: a bar redrawn in place on a terminal, plain lines every few
// seconds otherwise (a log file, CI).
#pragma once

#include <chrono>
#include <ostream>

namespace bridgemc::study {

class ProgressDisplay {
 public:
  // total: samples this run has to make; tty: draw a bar (else plain lines).
  ProgressDisplay(std::ostream& out, long total, bool tty);
  // done: samples made so far in this run. Prints when it is time to.
  void Update(long done);
  // Final state of the bar / line.
  void Finish(long done);
  double rate() const;  // samples per second so far

 private:
  void Print(long done, bool final);
  std::ostream& out_;
  long total_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_print_;
  long done_ = 0;
};

}  // namespace bridgemc::study
