// Per-run metrics of docs/mathematics.md section 9, accumulated while the run
// streams (O(1) memory in the run length) at every accepted integration node
// (SampleSink::on_step: RK4 steps, accepted DP5 steps, control samples in
// sampled-data mode), never at the output samples: no metric depends on
// simulation.output_interval. Integrals use the trapezoidal rule over the nodes.
#pragma once

#include "analysis/metric_schema.hpp"
#include "core/params.hpp"
#include "core/sample.hpp"

namespace usv {

class MetricsAccumulator final : public SampleSink {
 public:
  // steady_start: where the window of rms_ep_steady begins ((1 - steady_fraction) t_final).
  MetricsAccumulator(double settling_band, double steady_start, double velocity_band = 0.1)
      : band_(settling_band), steady_start_(steady_start), vband_(velocity_band) {}
  void on_step(const StepInfo& s) override;
  // The metrics so far; the step counts, divergence and wall time come from `st`.
  RunMetrics result(const RunStatus& st) const;

 private:
  double band_, steady_start_, vband_;
  bool have_prev_ = false;
  double t0_ = 0;
  StepInfo prev_;
  double iae_ = 0, ise_ = 0, itae_ = 0, iae_ue_ = 0, iae_ve_ = 0, final_ep_ = 0, duration_ = 0;
  Vec3 effort_ = Vec3::Zero(), peak_tau_ = Vec3::Zero(), chattering_ = Vec3::Zero();
  double ise_steady_ = 0, steady_duration_ = 0;
  double sat_time_ = 0;
  Vec3 dist_se_ = Vec3::Zero(), dist_se_ext_ = Vec3::Zero(), dist_sq_ = Vec3::Zero();
  bool vel_settled_ = false;
  double vel_settle_time_ = 0;
  bool settled_candidate_valid_ = false;
  double settle_time_ = 0, peak_since_ = 0;
};

// metrics.json: divergence, the bands, then every metric of the schema by name
// (null where NaN); and back.
json metrics_json(const RunMetrics& m, const RunStatus& st, double settling_band, double velocity_band);
RunMetrics metrics_from_json(const json& j);

}  // namespace usv
