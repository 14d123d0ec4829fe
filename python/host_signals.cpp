#include "python/host_signals.hpp"

#include <pybind11/pybind11.h>

#include <csignal>
#include <mutex>

#include <signal.h>

#include "core/interrupt.hpp"

namespace usv::python {

namespace {
std::mutex g_mutex;
int g_depth = 0;
int g_seen = 0;  // the signal of the current outermost span, kept until the last finish()
struct sigaction g_saved[3];
constexpr int kSignals[3] = {SIGINT, SIGTERM, SIGALRM};
}  // namespace

HostSignals::HostSignals() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_depth++ == 0) {
    for (int i = 0; i < 3; ++i) ::sigaction(kSignals[i], nullptr, &g_saved[i]);
    usv::clear_interrupt();
    g_seen = 0;
    usv::install_interrupt_handlers();
  }
}

int HostSignals::finish() {
  if (!active_) return 0;
  active_ = false;
  std::lock_guard<std::mutex> lock(g_mutex);
  if (const int s = usv::interrupt_signal()) g_seen = s;
  const int sig = g_seen;
  if (--g_depth == 0) {
    // The pending forced exit is cancelled (clear_interrupt stops the alarm)
    // before SIGALRM gets Python's handler back.
    usv::clear_interrupt();
    for (int i = 0; i < 3; ++i) ::sigaction(kSignals[i], &g_saved[i], nullptr);
  }
  return sig;
}

HostSignals::~HostSignals() { finish(); }

void HostSignals::finish_and_raise() {
  const int sig = finish();
  if (!sig) return;
  std::raise(sig);  // Python's C handler records it (or the default action takes place)
  if (PyErr_CheckSignals() != 0) throw pybind11::error_already_set();
  // Python's handler ignored it, or this is not the main thread (where Python
  // runs its handlers): the run stopped all the same, so say so.
  PyErr_SetString(sig == SIGINT ? PyExc_KeyboardInterrupt : PyExc_RuntimeError,
                  sig == SIGINT ? "interrupted by SIGINT" : "interrupted by SIGTERM");
  throw pybind11::error_already_set();
}

}  // namespace usv::python
