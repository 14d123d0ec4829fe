// What a simulation run hands out: the full record at each output instant
// (Sample, for the trajectory), the light record at each accepted integration
// node (StepInfo, for the per-run metrics), the sinks that receive them, and the
// run's status. Plain data: analysis/ and experiments/ both use it.
#pragma once

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/types.hpp"

namespace usv {

// Everything recorded at one output instant.
struct Sample {
  double t = 0;
  VesselState x;
  RefPoint ref;
  Vec3 tau = Vec3::Zero();      // applied (after the plant's limits)
  Vec3 tau_cmd = Vec3::Zero();  // commanded by the controller
  Vec3 tau_d = Vec3::Zero();    // true disturbance
  Vec3 tau_d_hat = Vec3::Zero();
  ControlDiagnostics diag;
  bool saturated = false;
  bool has_state_estimate = false;
  Vec3 eta_hat = Vec3::Zero(), nu_hat = Vec3::Zero();
};

// The light record of one accepted integration node (docs/mathematics.md section
// 9.1): the per-step checks and everything the metrics accumulate. Filled by the
// node evaluation that also feeds the integrator, so it costs no extra evaluation.
struct StepInfo {
  double t = 0;
  double ep = 0;                     // distance to the reference point
  double ue = 0, ve = 0;             // velocity errors (eq. 10)
  Vec3 tau = Vec3::Zero();           // applied input
  Vec3 tau_d = Vec3::Zero();         // external disturbance
  Vec3 tau_d_hat = Vec3::Zero();     // the observer's estimate
  Vec3 tau_d_lumped = Vec3::Zero();  // external + model error: what a nominal-model observer can estimate
  bool saturated = false;            // the command exceeded an actuator limit
  bool rate_saturated = false;       // an actuator rate limit was active (plants/actuator.hpp)
  bool b_guarded = false;            // the controller hit its |b| >= b_min guard
  bool command_finite = true;        // the commanded tau (before the limits) is finite
  bool surfaces_finite = true;       // the controller's divergence quantities are finite (s1, s2 on the virtual law)
};

// Receives a run's output samples (every simulation.output_interval) and its
// accepted integration nodes (every step). Both default to doing nothing.
class SampleSink {
 public:
  virtual ~SampleSink() = default;
  virtual void on_sample(const Sample&) {}
  virtual void on_step(const StepInfo&) {}
};

// Sends everything to several sinks.
class SinkFanout final : public SampleSink {
 public:
  explicit SinkFanout(std::vector<SampleSink*> sinks) : sinks_(std::move(sinks)) {}
  void on_sample(const Sample& s) override {
    for (auto* k : sinks_) k->on_sample(s);
  }
  void on_step(const StepInfo& s) override {
    for (auto* k : sinks_) k->on_step(s);
  }

 private:
  std::vector<SampleSink*> sinks_;
};

struct RunStatus {
  bool diverged = false;
  double diverged_time = std::numeric_limits<double>::quiet_NaN();
  std::string diverged_reason;
  double t_end = 0;             // last time reached with a finite state
  long steps = 0;               // accepted integration steps (control periods in sampled-data mode)
  long rejected_steps = 0;      // dp5 only
  long b_guarded_steps = 0;     // accepted steps whose control evaluation at the step's start hit the guard
  long samples = 0;             // output samples
  double wall_seconds = 0;      // the simulation alone: time inside on_sample and progress excluded
};

}  // namespace usv
