// SIGINT / SIGTERM: the handler only records the signal (async-signal-safe);
// long loops call interrupted() / throw_if_interrupted() between steps and
// unwind with Interrupted, whose destructors remove the temporaries; the CLI
// then exits 128 + signal (130 for SIGINT, 143 for SIGTERM).
//
// Code that never checks the flag still stops: kInterruptGraceSeconds after the
// first signal, or at once on a second request, the handler removes every
// registered temporary (unlink(2), then rmdir(2) of registered folders, which
// removes only empty ones), says so on stderr and calls _exit(128 + signal).
// The same signal again within 1 s of the first is not a second request: GNU
// timeout delivers its SIGTERM to the process and then to its process group.
#pragma once

#include <stdexcept>
#include <string>

namespace usv {

constexpr unsigned kInterruptGraceSeconds = 2;

class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int sig);
  int signal_number() const { return sig_; }
  int exit_code() const { return 128 + sig_; }

 private:
  int sig_;
};

// Installs the handlers for SIGINT and SIGTERM (idempotent).
void install_interrupt_handlers();
// True once SIGINT or SIGTERM arrived.
bool interrupted();
// The signal number, 0 if none.
int interrupt_signal();
// Throws Interrupted if a signal arrived.
void throw_if_interrupted();
// Clears the flag and cancels the pending forced exit: for a host process that
// goes on after an interrupted run (the Python module, python/host_signals.cpp).
void clear_interrupt();

// Files (and empty folders) the forced exit removes. register_temporary returns a slot (or -1 when
// the fixed table is full; the normal unwinding still removes the file).
int register_temporary(const std::string& path);
void unregister_temporary(int slot);
// Removes every registered temporary now, as the forced exit does: for an exit
// that skips the destructors (MPI_Abort ends the job without unwinding).
void remove_registered_temporaries();

namespace test_hooks {
// Clears the flag (tests only).
void reset_interrupt();
}  // namespace test_hooks

}  // namespace usv
