#include "experiments/io/progress.hpp"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <unistd.h>

#include "core/params.hpp"

namespace usv {

namespace {
std::atomic<int> g_mode{static_cast<int>(ProgressMode::automatic)};

std::string seconds(double s) {
  char buf[32];
  if (s < 100) std::snprintf(buf, sizeof buf, "%.1fs", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  else std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s) / 3600, (static_cast<int>(s) / 60) % 60);
  return buf;
}
}  // namespace

ProgressMode parse_progress_mode(const std::string& s) {
  if (s == "auto") return ProgressMode::automatic;
  if (s == "always") return ProgressMode::always;
  if (s == "never") return ProgressMode::never;
  throw InputError("--progress: must be auto, always or never (got \"" + s + "\")");
}

void set_progress_mode(ProgressMode m) { g_mode = static_cast<int>(m); }
ProgressMode progress_mode() { return static_cast<ProgressMode>(g_mode.load()); }
bool progress_wanted() { return progress_mode() != ProgressMode::never; }

std::string progress_text(const std::string& label, double done, double total, double elapsed, bool bar,
                          const std::string& note) {
  const double frac = total > 0 ? std::min(1.0, std::max(0.0, done / total)) : 0.0;
  const int pct = static_cast<int>(100.0 * frac);
  std::string eta = "ETA --";
  if (done > 0 && elapsed > 0) eta = "ETA " + seconds(std::max(0.0, elapsed * (total - done) / done));
  if (done >= total && total > 0) eta = "done";
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  char buf[256];
  std::string out = label;
  if (bar) {
    const int width = 30, fill = pct * width / 100;
    out += " [" + std::string(fill, '#') + std::string(width - fill, ' ') + "]";
  }
  std::snprintf(buf, sizeof buf, " %3d%%  %.6g/%.6g  %.3g/s  %s elapsed, %s", pct, done, total, rate,
                seconds(elapsed).c_str(), eta.c_str());
  return out + buf + (note.empty() ? "" : "  " + note);
}

ProgressBar::ProgressBar(std::string label, bool enabled, double status_seconds)
    : label_(std::move(label)),
      enabled_(enabled),
      status_seconds_(status_seconds < 0 ? kProgressStatusSeconds : status_seconds),
      start_(std::chrono::steady_clock::now()) {
  const ProgressMode m = progress_mode();
  if (m == ProgressMode::never) enabled_ = false;
  as_bar_ = m == ProgressMode::always || (::isatty(STDERR_FILENO) && std::getenv("CI") == nullptr);
}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(double done, double total, const std::string& note) {
  if (!enabled_ || finished_ || total <= 0) return;
  last_done_ = done;
  last_total_ = total;
  last_note_ = note;
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (as_bar_) {
    // Redraw when the percentage moves, and at least once a second so that the ETA stays current.
    const int pct = static_cast<int>(100.0 * done / total);
    if (pct == last_percent_ && el - last_print_ < 1.0) return;
    last_percent_ = pct;
    last_print_ = el;
    std::fprintf(stderr, "\r%s ", progress_text(label_, done, total, el, true, note).c_str());
  } else {
    if (el - last_print_ < status_seconds_ && printed_) return;
    if (!printed_ && el < status_seconds_) return;  // short runs stay silent
    last_print_ = el;
    std::fprintf(stderr, "%s\n", progress_text(label_, done, total, el, false, note).c_str());
  }
  printed_ = true;
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (finished_) return;
  finished_ = true;
  if (!enabled_ || !printed_) return;
  if (as_bar_) {
    std::fputc('\n', stderr);
  } else {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::fprintf(stderr, "%s\n", progress_text(label_, last_done_, last_total_, el, false, last_note_).c_str());
  }
  std::fflush(stderr);
}

}  // namespace usv
