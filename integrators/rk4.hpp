// Classic fixed-step 4th-order Runge-Kutta. A system is any callable
// f(t, x, dxdt) (Boost.Odeint style); the workspace is preallocated so that a
// step allocates nothing.
#pragma once

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core/fresh_load.hpp"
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

// The step of rk4_step_to below for any vector type, its length known at run time.
template <class F, class Vec>
void rk4_step_dynamic(F&& f, double t, double h, double t_end, const Vec& x, const Vec& k1, Rk4Workspace<Vec>& w,
                      Vec& out) {
  const double h2 = 0.5 * h;
  const double tm = t + h2;
  w.tmp = x + h2 * k1;
  f(tm, w.tmp, w.k2);
  w.tmp = x + h2 * w.k2;
  f(tm, w.tmp, w.k3);
  w.tmp = x + h * w.k3;
  f(t_end, w.tmp, w.k4);
  out = x + (h / 6.0) * (k1 + 2.0 * w.k2 + 2.0 * w.k3 + w.k4);
}

// A StateVec's entries start at its own address, which Eigen aligns to 16
// bytes (its storage is a fixed-capacity array of 48 doubles), so fixed-size
// views of it may be declared aligned.
static_assert(alignof(StateVec) >= 16, "StateVec storage is not 16-byte aligned");

// The same step for a StateVec of length N (even), the vector updates in SSE2
// packets: the same expressions, element by element in the same operation
// order (bit-identical, tests/hot_path_test.cpp), without the run-time length
// checks and loop counters of the dynamic-size form (the closed loop's 16 and
// 18 entries are 8 and 9 packets). x and the workspace's stage state are read
// as aligned packets (a StateVec is 16-byte aligned, see above; they were
// written long before, or as packets); the stage derivative the update needs
// next (k1 from the node, k2, k3, k4), written entry by entry, in halves
// (fresh_load_pair, core/fresh_load.hpp; fifth hot-path round).
template <int N, class F>
void rk4_step_fixed(F&& f, double t, double h, double t_end, const StateVec& x, const StateVec& k1,
                    Rk4Workspace<StateVec>& w, StateVec& out) {
  static_assert(N % 2 == 0, "rk4_step_fixed: N must be even (SSE2 packets)");
  const double h2 = 0.5 * h;
  const double tm = t + h2;
#if defined(__SSE2__)
  const double* xs = x.data();
  double* tmp = w.tmp.data();
  const double *a = k1.data(), *b = w.k2.data(), *c = w.k3.data(), *d = w.k4.data();
  const auto stage = [&](double coef, const double* k) {  // tmp = x + coef k
    const __m128d cv = _mm_set1_pd(coef);
    for (int i = 0; i < N; i += 2)
      _mm_store_pd(tmp + i, _mm_add_pd(_mm_load_pd(xs + i), _mm_mul_pd(cv, fresh_load_pair(k + i))));
  };
  stage(h2, a);
  f(tm, w.tmp, w.k2);
  stage(h2, b);
  f(tm, w.tmp, w.k3);
  stage(h, c);
  f(t_end, w.tmp, w.k4);
  // out = x + (h/6) (((k1 + 2 k2) + 2 k3) + k4), Eigen's order of the former expression.
  const __m128d h6 = _mm_set1_pd(h / 6.0), two = _mm_set1_pd(2.0);
  double* o = out.data();
  for (int i = 0; i < N; i += 2) {
    const __m128d sum = _mm_add_pd(
        _mm_add_pd(_mm_add_pd(_mm_load_pd(a + i), _mm_mul_pd(two, _mm_load_pd(b + i))), _mm_mul_pd(two, _mm_load_pd(c + i))),
        fresh_load_pair(d + i));
    _mm_store_pd(o + i, _mm_add_pd(_mm_load_pd(xs + i), _mm_mul_pd(h6, sum)));
  }
#else
  using V = Eigen::Matrix<double, N, 1>;
  using In = Eigen::Map<const V, Eigen::Aligned16>;
  using Out = Eigen::Map<V, Eigen::Aligned16>;
  const In xs(x.data());
  Out tmp(w.tmp.data());
  tmp = xs + h2 * In(k1.data());
  f(tm, w.tmp, w.k2);
  tmp = xs + h2 * In(w.k2.data());
  f(tm, w.tmp, w.k3);
  tmp = xs + h * In(w.k3.data());
  f(t_end, w.tmp, w.k4);
  Out(out.data()) = xs + (h / 6.0) * (In(k1.data()) + 2.0 * In(w.k2.data()) + 2.0 * In(w.k3.data()) + In(w.k4.data()));
#endif
}

}  // namespace detail

// Advances x from t to t + h given k1 = f(t, x) (the caller evaluates the first
// stage itself, so that it can record outputs from it).
// The same step written into `out` (which may be x itself; it and the
// workspace have x's length). The last stage is
// evaluated at t_end, the time of the node the step ends at: t + h up to the
// rounding of the caller's grid (a grid n dt gives t_end = (n + 1) dt, which
// need not equal n dt + dt in the last bit), so that the next step's first
// stage is at the same time and time-only inputs can be reused.
template <class F, class Vec>
void rk4_step_to(F&& f, double t, double h, double t_end, const Vec& x, const Vec& k1, Rk4Workspace<Vec>& w,
                 Vec& out) {
  if constexpr (std::is_same_v<Vec, StateVec>) {
    // The closed-loop lengths of the shipped plug-ins: 6 + 3 + 9 (binn_ntsm, ntsm
    // with neso or leso) and 6 + 1 + 9 (smc, nftsm with neso or leso).
    const auto n = x.size();
    const bool sized = out.size() == n && k1.size() == n && w.tmp.size() == n && w.k2.size() == n &&
                       w.k3.size() == n && w.k4.size() == n;
    if (sized && n == 18) return detail::rk4_step_fixed<18>(f, t, h, t_end, x, k1, w, out);
    if (sized && n == 16) return detail::rk4_step_fixed<16>(f, t, h, t_end, x, k1, w, out);
  }
  detail::rk4_step_dynamic(f, t, h, t_end, x, k1, w, out);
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
    fixed_ = x0.size() == 18 || x0.size() == 16 ? static_cast<int>(x0.size()) : 0;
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
    // Inlined into each stage (the fifth round's packet loads left GCC's size
    // heuristics one call per stage short of it).
    auto rhs = [&f](double ts, const StateVec& y, StateVec& dy) __attribute__((always_inline)) {
      f.derivative(ts, y, dy);
    };
    // Into the other buffer: the step's start stays available without a copy.
    // The state buffers and the workspace have the length fixed_ since
    // initialise(), so only f0's length is checked here.
    const StateVec& x = *cur_;
    StateVec& out = *prev_;
    if (fixed_ == 18 && f0.size() == 18)
      detail::rk4_step_fixed<18>(rhs, t, dt_, t1, x, f0, ws_, out);
    else if (fixed_ == 16 && f0.size() == 16)
      detail::rk4_step_fixed<16>(rhs, t, dt_, t1, x, f0, ws_, out);
    else
      rk4_step_to(rhs, t, dt_, t1, x, f0, ws_, out);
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
  int fixed_ = 0;  // the closed-loop length of rk4_step_fixed (16 or 18), or 0
  StateVec x_[2];
  // The current node and the previous one, in x_ (swapped by each step: no
  // copy, and no index arithmetic per access).
  StateVec* cur_ = &x_[0];
  StateVec* prev_ = &x_[1];
  Rk4Workspace<StateVec> ws_;
};

}  // namespace usv
