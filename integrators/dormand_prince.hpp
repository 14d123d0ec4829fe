// Adaptive Dormand-Prince 5(4) (the method of MATLAB's ode45), with the
// standard error-per-step control on a mixed rtol/atol RMS norm
// (Hairer, Norsett & Wanner, Solving ODEs I, sec. II.4). The 5th-order
// solution is propagated (local extrapolation).
#pragma once

#include <algorithm>
#include <cmath>

#include <cstdio>
#include <limits>
#include <string>

#include "core/types.hpp"
#include "integrators/integrator.hpp"

namespace usv {

struct Dp5Options {
  double rtol = 1e-6;
  double atol = 1e-8;
  double h_min = 1e-12;
  double safety = 0.9;
  double fac_min = 0.2, fac_max = 5.0;
};

template <class Vec = StateVec>
struct Dp5Workspace {
  Vec k2, k3, k4, k5, k6, k7, tmp, x5;
  Dp5Workspace() = default;
  explicit Dp5Workspace(int n) { resize(n); }
  void resize(int n) {
    for (Vec* v : {&k2, &k3, &k4, &k5, &k6, &k7, &tmp, &x5}) v->setZero(n);
  }
};

// One attempted step of size h from (t, x) with k1 = f(t, x). On acceptance x
// is advanced and true is returned; h_next is the proposed next step either way.
template <class F, class Vec>
bool dp5_step(F&& f, double t, double h, Vec& x, const Vec& k1, Dp5Workspace<Vec>& w,
              const Dp5Options& o, double& h_next) {
  constexpr double a21 = 1.0 / 5;
  constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
  constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                   a65 = -5103.0 / 18656;
  constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
  // e = b - b*, the difference of the 5th- and 4th-order weights.
  constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                   e6 = 22.0 / 525, e7 = -1.0 / 40;

  w.tmp = x + h * a21 * k1;
  f(t + h / 5, w.tmp, w.k2);
  w.tmp = x + h * (a31 * k1 + a32 * w.k2);
  f(t + 3 * h / 10, w.tmp, w.k3);
  w.tmp = x + h * (a41 * k1 + a42 * w.k2 + a43 * w.k3);
  f(t + 4 * h / 5, w.tmp, w.k4);
  w.tmp = x + h * (a51 * k1 + a52 * w.k2 + a53 * w.k3 + a54 * w.k4);
  f(t + 8 * h / 9, w.tmp, w.k5);
  w.tmp = x + h * (a61 * k1 + a62 * w.k2 + a63 * w.k3 + a64 * w.k4 + a65 * w.k5);
  f(t + h, w.tmp, w.k6);
  w.x5 = x + h * (b1 * k1 + b3 * w.k3 + b4 * w.k4 + b5 * w.k5 + b6 * w.k6);
  f(t + h, w.x5, w.k7);
  w.tmp = h * (e1 * k1 + e3 * w.k3 + e4 * w.k4 + e5 * w.k5 + e6 * w.k6 + e7 * w.k7);

  double err2 = 0.0;
  const int n = static_cast<int>(x.size());
  for (int i = 0; i < n; ++i) {
    const double sc = o.atol + o.rtol * std::max(std::fabs(x[i]), std::fabs(w.x5[i]));
    const double r = w.tmp[i] / sc;
    err2 += r * r;
  }
  const double err = n > 0 ? std::sqrt(err2 / n) : 0.0;
  if (!std::isfinite(err)) {
    h_next = h * o.fac_min;
    return false;
  }
  const double fac = err == 0.0 ? o.fac_max : std::clamp(o.safety * std::pow(err, -0.2), o.fac_min, o.fac_max);
  if (err <= 1.0) {
    x = w.x5;
    h_next = h * fac;
    return true;
  }
  h_next = h * std::min(1.0, fac);
  return false;
}

// The continuous extension of DOPRI5 (Hairer, Norsett & Wanner, Solving ODEs I,
// sec. II.6; Shampine 1986), 4th order, from an accepted step x0 -> x1 of size h
// with stages k1, k3 ... k7 (k7 = f(t0 + h, x1)); theta = (t - t0) / h:
//   x(t) = x0 + theta (r2 + (1 - theta) (r3 + theta (r4 + (1 - theta) r5)))
//   r2 = x1 - x0, r3 = h k1 - r2, r4 = r2 - h k7 - r3, r5 = h sum_i d_i k_i.
template <class Vec>
void dp5_dense_output(double theta, double h, const Vec& x0, const Vec& x1, const Vec& k1,
                      const Dp5Workspace<Vec>& w, Vec& out) {
  constexpr double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                   d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                   d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;
  const double th1 = 1.0 - theta;
  const int n = static_cast<int>(x0.size());
  out.resize(n);
  for (int i = 0; i < n; ++i) {
    const double r2 = x1[i] - x0[i];
    const double r3 = h * k1[i] - r2;
    const double r4 = r2 - h * w.k7[i] - r3;
    const double r5 = h * (d1 * k1[i] + d3 * w.k3[i] + d4 * w.k4[i] + d5 * w.k5[i] + d6 * w.k6[i] + d7 * w.k7[i]);
    out[i] = x0[i] + theta * (r2 + th1 * (r3 + theta * (r4 + th1 * r5)));
  }
}

// simulation.integrator = "dp5": adaptive steps (first min(dt, max_step), none
// longer than max_step, the last one ending exactly at t_final); outputs from
// the continuous extension, so the step sequence does not depend on where
// outputs are wanted. A step below max(h_min, 16 eps |t|) after a rejection, or
// more than max_attempts attempts, stops with an error.
class Dp5Stepper final : public Stepper {
 public:
  explicit Dp5Stepper(const IntegratorSettings& s) : s_(s) {
    o_.rtol = s.rtol;
    o_.atol = s.atol;
    o_.h_min = s.h_min;
  }
  void initialise(const OdeSystem& f, double t0, const StateVec& x0) override {
    f_ = &f;
    t_ = t_prev_ = t0;
    h_ = std::min(s_.dt, s_.max_step);
    h_last_ = 0;
    x_ = x_prev_ = x0;
    k1_ = StateVec::Zero(x0.size());
    ws_.resize(static_cast<int>(x0.size()));
    rejected_ = attempts_ = 0;
  }
  StepResult step(const StateVec& f0) override {
    const OdeSystem& f = *f_;
    auto rhs = [&f](double ts, const StateVec& y, StateVec& dy) { f.derivative(ts, y, dy); };
    const double eps = 1e-12 * std::max(1.0, std::fabs(s_.t_final));
    x_prev_ = x_;
    k1_ = f0;
    for (;;) {
      if (++attempts_ > s_.max_attempts)
        return fail("dp5: more than " + std::to_string(s_.max_attempts) + " step attempts (t = " + num(t_) +
                    "); loosen simulation.rtol/atol");
      const double h_try = std::min({h_, s_.max_step, s_.t_final - t_});
      double h_next = h_try;
      if (dp5_step(rhs, t_, h_try, x_, f0, ws_, o_, h_next)) {
        t_prev_ = t_;
        h_last_ = h_try;
        t_ = (s_.t_final - (t_ + h_try) <= eps) ? s_.t_final : t_ + h_try;
        h_ = std::min(h_next, s_.max_step);
        return StepResult{true, t_prev_, t_, {}};
      }
      ++rejected_;
      h_ = std::min(h_next, s_.max_step);
      const double h_floor = std::max(o_.h_min, 16 * std::numeric_limits<double>::epsilon() * std::fabs(t_));
      if (!(h_ >= h_floor))
        return fail("dp5 step size underflow at t = " + num(t_) + " (h = " + num(h_) + " < " + num(h_floor) + ")");
    }
  }
  double t() const override { return t_; }
  const StateVec& x() const override { return x_; }
  bool finished() const override { return t_ >= s_.t_final; }
  double dense_output(double t, StateVec& x) const override {
    const double theta = h_last_ > 0 ? std::clamp((t - t_prev_) / h_last_, 0.0, 1.0) : 1.0;
    dp5_dense_output(theta, h_last_, x_prev_, x_, k1_, ws_, x);
    return t;
  }
  long rejected_steps() const override { return rejected_; }

 private:
  static std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
  }
  StepResult fail(std::string why) const { return StepResult{false, t_, t_, std::move(why)}; }
  IntegratorSettings s_;
  Dp5Options o_;
  const OdeSystem* f_ = nullptr;
  double t_ = 0, t_prev_ = 0, h_ = 0, h_last_ = 0;
  StateVec x_, x_prev_, k1_;
  Dp5Workspace<StateVec> ws_;
  long rejected_ = 0, attempts_ = 0;
};

}  // namespace usv
