// Sampled-data stepping (simulation.control_period = T > 0, docs/mathematics.md
// section 8.7). One step is one control period [t_k, t_k + T] (the last one ends
// at t_final) on the grid t_n = n dt, T = K dt:
//   - the entries from `n_cont` on are discrete states (controller, observer),
//     advanced by forward Euler with the node derivative f0 the caller evaluated
//     at t_k: xc += (length of the period) f0_c;
//   - the entries before are integrated by RK4 with dt over the period; the
//     system's derivative must hold the sampled input (zero-order hold) and leave
//     the discrete entries' rates at zero. The first RK4 stage reuses f0.
// Dense output: the state at the RK4 grid instant nearest the requested time.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "integrators/integrator.hpp"
#include "integrators/rk4.hpp"

namespace usv {

class SampledDataStepper final : public Stepper {
 public:
  SampledDataStepper(const IntegratorSettings& s, long steps_per_period, int n_cont)
      : dt_(s.dt), n_end_(std::lround(s.t_final / s.dt)), kc_(std::max(1L, steps_per_period)), n_cont_(n_cont) {}
  void initialise(const OdeSystem& f, double, const StateVec& x0) override {
    f_ = &f;
    n_ = n_prev_ = 0;
    x_ = x0;
    const int n = static_cast<int>(x0.size());
    ws_.resize(n);
    k1_ = StateVec::Zero(n);
    states_.assign(static_cast<std::size_t>(kc_) + 1, x0);  // allocated once
  }
  StepResult step(const StateVec& f0) override {
    const OdeSystem& f = *f_;
    auto rhs = [&f](double ts, const StateVec& y, StateVec& dy) { f.derivative(ts, y, dy); };
    const long n0 = n_, n1 = std::min(n_ + kc_, n_end_);
    const int nd = static_cast<int>(x_.size()) - n_cont_;
    states_[0] = x_;
    const double period = static_cast<double>(n1 - n0) * dt_;
    x_.tail(nd) += period * f0.tail(nd);
    k1_ = f0;
    k1_.tail(nd).setZero();
    for (long n = n0; n < n1; ++n) {
      if (n > n0) rhs(time(n), x_, k1_);
      rk4_step(rhs, time(n), dt_, x_, k1_, ws_);
      states_[static_cast<std::size_t>(n + 1 - n0)] = x_;
    }
    n_prev_ = n0;
    n_ = n1;
    return StepResult{true, time(n0), time(n1), {}};
  }
  double t() const override { return time(n_); }
  const StateVec& x() const override { return x_; }
  bool finished() const override { return n_ >= n_end_; }
  double grid() const override { return dt_; }
  double dense_output(double t, StateVec& x) const override {
    const long i = std::clamp(std::lround((t - time(n_prev_)) / dt_), 0L, n_ - n_prev_);
    x = states_[static_cast<std::size_t>(i)];
    return time(n_prev_ + i);
  }

 private:
  double time(long n) const { return n * dt_; }
  double dt_;
  long n_end_, kc_;
  int n_cont_;
  const OdeSystem* f_ = nullptr;
  long n_ = 0, n_prev_ = 0;
  StateVec x_, k1_;
  Rk4Workspace<StateVec> ws_;
  std::vector<StateVec> states_;
};

}  // namespace usv
