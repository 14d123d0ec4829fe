// SIGINT and SIGTERM while usvbench's C++ runs inside the Python interpreter.
// The one interrupt mechanism of core/interrupt.hpp stays: for as long as a
// HostSignals lives, usvbench's handlers (flag, forced exit after
// kInterruptGraceSeconds) replace Python's, so Ctrl-C stops the run loop at its
// next check and the unwinding removes the temporaries. Afterwards Python's
// handlers come back and the signal is handed to Python: raised again, so that
// Python's own handler acts on it (KeyboardInterrupt for SIGINT; the default
// action, termination, for SIGTERM).
#pragma once

namespace usv::python {

class HostSignals {
 public:
  HostSignals();   // saves Python's SIGINT, SIGTERM, SIGALRM handlers, installs usvbench's
  ~HostSignals();  // restores them (if finish() did not) and clears the flag
  HostSignals(const HostSignals&) = delete;
  HostSignals& operator=(const HostSignals&) = delete;

  // Restores Python's handlers and clears usvbench's flag; returns the signal
  // that arrived meanwhile, 0 if none. Several HostSignals may live at once (a
  // call on each of several Python threads): the first saves, the last restores.
  int finish();

  // finish(), then, when a signal arrived, hands it to Python and throws
  // pybind11::error_already_set (KeyboardInterrupt for SIGINT, whatever
  // Python's handler raises otherwise). Needs the GIL.
  void finish_and_raise();

 private:
  bool active_ = true;
};

}  // namespace usv::python
