// Per-run metrics of docs/mathematics.md section 9, accumulated while the run
// streams (O(1) memory in the run length) at every accepted integration node
// (SampleSink::on_step: RK4 steps, accepted DP5 steps, control samples in
// sampled-data mode), never at the output samples: no metric depends on
// simulation.output_interval. Integrals use the trapezoidal rule over the nodes.
#pragma once

#include <array>

#include "analysis/metric_schema.hpp"
#include "core/params.hpp"
#include "core/sample.hpp"

namespace usv {

class MetricsAccumulator final : public SampleSink {
 public:
  // steady_start: where the window of rms_ep_steady begins ((1 - steady_fraction) t_final).
  // velocity_errors: the controller reports ue and ve (its "ue", "ve" channels);
  // without them iae_ue, iae_ve and settling_time_velocity are null.
  MetricsAccumulator(double settling_band, double steady_start, double velocity_band = 0.1,
                     bool velocity_errors = true)
      : band_(settling_band), steady_start_(steady_start), vband2_(velocity_band * velocity_band),
        velocity_errors_(velocity_errors) {}
  void on_step(const StepInfo& s) override;
  // The metrics so far; the step counts, divergence and wall time come from `st`.
  RunMetrics result(const RunStatus& st) const;

 private:
  // Trapezoidal integrals over the nodes: the integrand values at the previous
  // node are kept, so each node computes its integrands once. A new integral
  // metric is one entry here, its integrand in integrands() and its value in
  // result() (analysis/metrics.cpp).
  enum Integral : int {
    kIae, kIse, kItae,                       // e_p, e_p^2, t e_p
    kIaeUe, kIaeVe,                          // |u_e|, |v_e|
    kEffortU, kEffortR,                      // tau_u^2, tau_r^2
    kSaturated,                              // the saturation indicator
    kRateSaturated,                          // the rate-limit indicator
    kDistErrU, kDistErrV, kDistErrR,         // (tau_d^ - tau_d,lumped)^2 per channel
    kDistErrExtU, kDistErrExtV, kDistErrExtR,  // (tau_d^ - tau_d)^2 per channel
    kDistSqU, kDistSqV, kDistSqR,            // tau_d,lumped^2 per channel
    kIntegrals
  };
  using Integrands = std::array<double, kIntegrals>;
  static void integrands(const StepInfo& s, Integrands& g);
  // integral_ += hh (g_prev_ + g) (unless `first`), then g_prev_ = g, for this
  // node's integrands g.
  void integrate(const StepInfo& s, double hh, bool first);

  double band_, steady_start_, vband2_;  // vband2_: velocity_band^2
  bool have_prev_ = false;
  double t0_ = 0, t_prev_ = 0, final_ep_ = 0;  // the duration is t_prev_ - t0_
  Integrands integral_{};
  Integrands g_prev_{};
  double tau_prev_u_ = 0, tau_prev_r_ = 0;
  double peak_tau_u_ = 0, peak_tau_r_ = 0, chattering_u_ = 0, chattering_r_ = 0;
  double ise_steady_ = 0, steady_duration_ = 0;
  bool vel_settled_ = false;
  bool velocity_errors_;
  double vel_settle_time_ = 0;
  bool settled_candidate_valid_ = false;
  double settle_time_ = 0, peak_since_ = 0;
};

// metrics.json: divergence, the bands, then every metric of the schema by name
// (null where NaN); and back.
json metrics_json(const RunMetrics& m, const RunStatus& st, double settling_band, double velocity_band);
RunMetrics metrics_from_json(const json& j);

}  // namespace usv
