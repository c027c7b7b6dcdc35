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
  // done: samples made so far in this run; spared: samples of the total that the stopping rule
  // is expected not to need (an estimate: what is shown counts against the rest, "~" before it).
  // Prints when it is time to.
  void Update(long done, long spared = 0);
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
  long expected_;  // total less what the stopping rule is expected to spare
};

}  // namespace bridgemc::study
