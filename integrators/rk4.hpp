// Classic fixed-step 4th-order Runge-Kutta. A system is any callable
// f(t, x, dxdt) (Boost.Odeint style); the workspace is preallocated so that a
// step allocates nothing.
#pragma once

#include <cmath>
#include <type_traits>
#include <utility>

#include "core/types.hpp"
#include "integrators/integrator.hpp"

namespace usv {

template <class Vec = StateVec>
struct Rk4Workspace {
  Vec k2, k3, k4, tmp;
  Rk4Workspace() = default;
  explicit Rk4Workspace(int n) { resize(n); }
  void resize(int n) {
    for (Vec* v : {&k2, &k3, &k4, &tmp}) v->setZero(n);
  }
};

namespace detail {

// The vector updates of a step, over the n entries of contiguous arrays. One
// plain loop for every length: GCC vectorises it (two doubles per SSE2
// packet at -O2 and above, unrolled by 4 packets) with the trip count known
// only at run time, so a closed loop of any size takes the same code. The
// operations per entry are those of the Eigen expressions x + c k and
// x + (h/6) (((k1 + 2 k2) + 2 k3) + k4), so the result is the same bit for bit
// as evaluating them (tests/rk4_test.cpp, every length up to kMaxStateSize).
// A16: the arrays are 16-byte aligned (a StateVec's storage is a fixed-capacity
// array that Eigen aligns), so the packets are read as memory operands.
template <bool A16, class T>
T* assume_aligned16(T* p) {
  if constexpr (A16) return static_cast<T*>(__builtin_assume_aligned(p, 16));
  return p;
}
template <bool A16>
void rk4_stage_state(int n, double c, const double* __restrict x, const double* __restrict k,
                     double* __restrict out) {
  x = assume_aligned16<A16>(x);
  k = assume_aligned16<A16>(k);
  out = assume_aligned16<A16>(out);
#pragma GCC unroll 4
  for (int i = 0; i < n; ++i) out[i] = x[i] + c * k[i];
}
// out may be x (rk4_step): each entry reads only its own x[i].
template <bool A16>
void rk4_combine(int n, double h6, const double* x, const double* __restrict k1, const double* __restrict k2,
                 const double* __restrict k3, const double* __restrict k4, double* out) {
  x = assume_aligned16<A16>(x);
  k1 = assume_aligned16<A16>(k1);
  k2 = assume_aligned16<A16>(k2);
  k3 = assume_aligned16<A16>(k3);
  k4 = assume_aligned16<A16>(k4);
  out = assume_aligned16<A16>(out);
#pragma GCC unroll 4
  for (int i = 0; i < n; ++i) out[i] = x[i] + h6 * (((k1[i] + 2.0 * k2[i]) + 2.0 * k3[i]) + k4[i]);
}

// A StateVec's entries start at its own address, at Eigen's alignment.
static_assert(alignof(StateVec) >= 16, "StateVec storage is not 16-byte aligned");

}  // namespace detail

// Advances x from t to t + h given k1 = f(t, x) (the caller evaluates the first
// stage itself, so that it can record outputs from it), writing the result
// into `out` (which may be x itself; it, k1 and the workspace have x's
// length). The last stage is evaluated at t_end, the time of the node the step
// ends at: t + h up to the rounding of the caller's grid (a grid n dt gives
// t_end = (n + 1) dt, which need not equal n dt + dt in the last bit), so that
// the next step's first stage is at the same time and time-only inputs can be
// reused. Vec: any vector with contiguous storage (data(), size()).
template <class F, class Vec>
void rk4_step_to(F&& f, double t, double h, double t_end, const Vec& x, const Vec& k1, Rk4Workspace<Vec>& w,
                 Vec& out) {
  const int n = static_cast<int>(x.size());
  eigen_assert(k1.size() == n && w.tmp.size() == n && w.k2.size() == n && w.k3.size() == n && w.k4.size() == n &&
               out.size() == n);
  constexpr bool a16 = std::is_same_v<Vec, StateVec>;
  const double h2 = 0.5 * h;
  const double tm = t + h2;
  detail::rk4_stage_state<a16>(n, h2, x.data(), k1.data(), w.tmp.data());
  f(tm, w.tmp, w.k2);
  detail::rk4_stage_state<a16>(n, h2, x.data(), w.k2.data(), w.tmp.data());
  f(tm, w.tmp, w.k3);
  detail::rk4_stage_state<a16>(n, h, x.data(), w.k3.data(), w.tmp.data());
  f(t_end, w.tmp, w.k4);
  detail::rk4_combine<a16>(n, h / 6.0, x.data(), k1.data(), w.k2.data(), w.k3.data(), w.k4.data(), out.data());
}

template <class F, class Vec>
void rk4_step_to(F&& f, double t, double h, const Vec& x, const Vec& k1, Rk4Workspace<Vec>& w, Vec& out) {
  rk4_step_to(f, t, h, t + h, x, k1, w, out);
}

template <class F, class Vec>
void rk4_step(F&& f, double t, double h, Vec& x, const Vec& k1, Rk4Workspace<Vec>& w) {
  rk4_step_to(f, t, h, x, k1, w, x);
}

// simulation.integrator = "rk4": fixed steps dt on the grid t_n = t0 + n dt up to
// t_N, N = round(t_final / dt) (validated to be a whole multiple). Dense output
// gives the grid node nearest the requested instant (outputs lie on the grid).
class Rk4Stepper final : public Stepper {
 public:
  explicit Rk4Stepper(const IntegratorSettings& s) : dt_(s.dt), n_end_(std::lround(s.t_final / s.dt)) {}
  // cur_ and prev_ point into this object's own buffers.
  Rk4Stepper(const Rk4Stepper&) = delete;
  Rk4Stepper& operator=(const Rk4Stepper&) = delete;
  void initialise(const OdeSystem& f, double t0, const StateVec& x0) override {
    f_ = &f;
    t0_ = t0;
    n_ = 0;
    cur_ = &x_[0];
    prev_ = &x_[1];
    x_[0] = x0;
    x_[1] = x0;
    ws_.resize(static_cast<int>(x0.size()));
  }
  StepResult step(const StateVec& f0) override {
    const Interval i = step_on(*f_, f0);
    return StepResult{true, i.t0, i.t1, {}};
  }
  // The interval [t0, t1] of a step (an RK4 step always succeeds).
  struct Interval {
    double t0, t1;
  };
  // step() with the system given to initialise() passed in with its static
  // type: for a final class its derivative calls are direct, not virtual
  // (experiments/sim/simulation.cpp, RK4 on the continuous loop), and no
  // StepResult (with its error string) is built.
  template <class System>
  Interval step_on(const System& f, const StateVec& f0) {
    const double t = time(n_), t1 = time(n_ + 1);
    // Inlined into each stage (GCC's size heuristics would otherwise keep a
    // call per stage).
    auto rhs = [&f](double ts, const StateVec& y, StateVec& dy) __attribute__((always_inline)) {
      f.derivative(ts, y, dy);
    };
    // Into the other buffer: the step's start stays available without a copy.
    rk4_step_to(rhs, t, dt_, t1, *cur_, f0, ws_, *prev_);
    std::swap(cur_, prev_);
    ++n_;
    return Interval{t, t1};  // t1 = time(n_)
  }
  double t() const override { return time(n_); }
  const StateVec& x() const override { return *cur_; }
  bool finished() const override { return n_ >= n_end_; }
  double grid() const override { return dt_; }
  double dense_output(double t, StateVec& x) const override {
    const bool at_start = n_ > 0 && std::fabs(t - time(n_ - 1)) < std::fabs(t - time(n_));
    x = at_start ? *prev_ : *cur_;
    return at_start ? time(n_ - 1) : time(n_);
  }

 private:
  double time(long n) const { return t0_ + n * dt_; }
  double dt_;
  long n_end_;
  const OdeSystem* f_ = nullptr;
  double t0_ = 0;
  long n_ = 0;
  StateVec x_[2];
  // The current node and the previous one, in x_ (swapped by each step: no
  // copy, and no index arithmetic per access).
  StateVec* cur_ = &x_[0];
  StateVec* prev_ = &x_[1];
  Rk4Workspace<StateVec> ws_;
};

}  // namespace usv
