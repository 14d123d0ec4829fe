#include "core/interrupt.hpp"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>

#include <signal.h>
#include <time.h>
#include <unistd.h>

namespace usv {

namespace {

std::atomic<int> g_signal{0};

constexpr int kSlots = 128;
constexpr std::size_t kPathMax = 4096;
// state: 0 free, 1 being written, 2 registered.
std::atomic<int> g_state[kSlots];
char g_path[kSlots][kPathMax];

// Files first, then the folders among the registrations (an output folder this
// process created): rmdir removes only an empty folder, so results stay.
void remove_temporaries_signal_safe() {
  for (int i = 0; i < kSlots; ++i)
    if (g_state[i].load(std::memory_order_acquire) == 2) ::unlink(g_path[i]);
  for (int i = 0; i < kSlots; ++i)
    if (g_state[i].load(std::memory_order_acquire) == 2) ::rmdir(g_path[i]);
}

template <std::size_t N>
void say_signal_safe(const char (&msg)[N]) {  // a literal: its length without strlen
  const ssize_t n = ::write(STDERR_FILENO, msg, N - 1);
  (void)n;
}

// The time of the first signal: a repeat within kRepeatWindowNs is the same
// request delivered twice (GNU timeout signals its child and then the child's
// process group), not a second request to stop at once.
constexpr long long kRepeatWindowNs = 1000000000LL;
std::atomic<long long> g_first_ns{0};  // 0: the first signal's handler has not stored it yet
static_assert(std::atomic<long long>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "the signal handlers need lock-free atomics");
long long monotonic_ns() {
  struct timespec ts;
  ::clock_gettime(CLOCK_MONOTONIC, &ts);  // async-signal-safe (POSIX)
  return static_cast<long long>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

extern "C" void on_alarm(int) {
  const int sig = g_signal.load();
  remove_temporaries_signal_safe();
  say_signal_safe("usvbench: interrupted and not stopping by itself: stopped at once; temporaries removed\n");
  ::_exit(128 + (sig > 0 ? sig : SIGINT));
}

extern "C" void on_signal(int sig) {
  const int saved_errno = errno;
  const long long now = monotonic_ns();  // before the flag: a repeat on another thread may arrive at once
  int expected = 0;
  if (!g_signal.compare_exchange_strong(expected, sig)) {
    // The same signal again within the window, or before the first handler
    // stored its time (another thread of this process took it meanwhile).
    const long long first = g_first_ns.load();
    if (expected == sig && (first == 0 || now - first < kRepeatWindowNs)) {
      errno = saved_errno;
      return;
    }
    // A second request: stop now.
    remove_temporaries_signal_safe();
    say_signal_safe("usvbench: second signal: stopped at once; temporaries removed\n");
    ::_exit(128 + expected);
  }
  g_first_ns.store(now);
  ::alarm(kInterruptGraceSeconds);  // and stop anyway if nobody checks the flag
  errno = saved_errno;
}

}  // namespace

Interrupted::Interrupted(int sig)
    : std::runtime_error(std::string("interrupted by ") + (sig == SIGTERM ? "SIGTERM" : sig == SIGINT ? "SIGINT"
                                                                                                     : "a signal")),
      sig_(sig) {}

void install_interrupt_handlers() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sigemptyset(&sa.sa_mask);
  sa.sa_handler = on_signal;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
  struct sigaction al;
  std::memset(&al, 0, sizeof al);
  sigemptyset(&al.sa_mask);
  al.sa_handler = on_alarm;
  ::sigaction(SIGALRM, &al, nullptr);
}

bool interrupted() { return g_signal.load(std::memory_order_relaxed) != 0; }
int interrupt_signal() { return g_signal.load(); }

void throw_if_interrupted() {
  if (const int s = g_signal.load(std::memory_order_relaxed)) throw Interrupted(s);
}

int register_temporary(const std::string& path) {
  if (path.size() >= kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (g_state[i].compare_exchange_strong(expected, 1)) {
      std::memcpy(g_path[i], path.c_str(), path.size() + 1);
      g_state[i].store(2, std::memory_order_release);
      return i;
    }
  }
  return -1;
}

void unregister_temporary(int slot) {
  if (slot >= 0 && slot < kSlots) g_state[slot].store(0, std::memory_order_release);
}

void remove_registered_temporaries() { remove_temporaries_signal_safe(); }

void clear_interrupt() {
  ::alarm(0);
  g_first_ns.store(0);
  g_signal.store(0);
}

namespace test_hooks {
void reset_interrupt() { clear_interrupt(); }
}  // namespace test_hooks

}  // namespace usv
