// The one progress reporter of the long commands (simulate, reproduce,
// montecarlo, tune, benchmark), chosen by the same
// --progress auto|always|never on each of them:
//   auto    a bar redrawn in place when stderr is a terminal (and CI is unset);
//           otherwise (pipes, log files, batch jobs) one status line every
//           kProgressStatusSeconds seconds, and a last line at the end;
//   always  the bar, even when stderr is not a terminal;
//   never   nothing.
// The ETA is elapsed * (total - done) / done as soon as done > 0 ("ETA --" before).
#pragma once

#include <chrono>
#include <string>

namespace usv {

enum class ProgressMode { automatic, always, never };
constexpr double kProgressStatusSeconds = 30.0;

// "auto", "always", "never"; anything else is an InputError naming --progress.
ProgressMode parse_progress_mode(const std::string& s);
// Set once by the CLI; ProgressBars created afterwards follow it (default automatic).
void set_progress_mode(ProgressMode m);
ProgressMode progress_mode();
// Whether long runs should report progress at all (mode != never).
bool progress_wanted();

// One progress report: "label [####      ]  40%  4/10  2.00/s  2.0s elapsed, ETA 3.0s",
// then "  <note>" when a note is given (tune: the best objective so far).
// `bar` false gives the status-line form without the bar.
std::string progress_text(const std::string& label, double done, double total, double elapsed, bool bar,
                          const std::string& note = "");

class ProgressBar {
 public:
  // status_seconds < 0: kProgressStatusSeconds.
  ProgressBar(std::string label, bool enabled, double status_seconds = -1);
  ~ProgressBar();
  void update(double done, double total, const std::string& note = "");  // one writer at a time (callers serialise)
  void finish();

 private:
  std::string label_;
  bool enabled_;
  bool as_bar_;
  double status_seconds_;
  bool finished_ = false;
  bool printed_ = false;
  int last_percent_ = -1;
  double last_print_ = -1e300;
  double last_done_ = 0, last_total_ = 0;
  std::string last_note_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace usv
