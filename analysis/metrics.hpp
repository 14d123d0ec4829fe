// Per-run metrics of SPEC section 9, accumulated while the run streams (O(1)
// memory in the run length). Integrals use the trapezoidal rule over the
// output samples, so every number can be recomputed from trajectory.csv.
#pragma once

#include <limits>
#include <optional>

#include "analysis/metric_schema.hpp"
#include "core/params.hpp"
#include "experiments/simulation.hpp"

namespace usv {

class MetricsAccumulator final : public SampleSink {
 public:
  MetricsAccumulator(double settling_band, double steady_start, double velocity_band = 0.1)
      : band_(settling_band), steady_start_(steady_start), vband_(velocity_band) {}
  void on_sample(const Sample& s) override;
  // The metrics so far; the step counts, divergence and wall time come from `st`.
  RunMetrics result(const RunStatus& st) const;

 private:
  double band_, steady_start_, vband_;
  bool have_prev_ = false;
  double t0_ = 0;
  Sample prev_;
  double prev_ep_ = 0;
  double iae_ = 0, ise_ = 0, itae_ = 0, iae_ue_ = 0, iae_ve_ = 0, final_ep_ = 0, duration_ = 0;
  Vec3 effort_ = Vec3::Zero(), peak_tau_ = Vec3::Zero(), chattering_ = Vec3::Zero();
  long samples_ = 0;
  double ise_steady_ = 0, steady_duration_ = 0;
  double sat_time_ = 0;
  Vec3 dist_se_ = Vec3::Zero(), dist_sq_ = Vec3::Zero();
  bool vel_settled_ = false;
  double vel_settle_time_ = 0;
  bool settled_candidate_valid_ = false;
  double settle_time_ = 0, peak_since_ = 0;
};

// metrics.json: divergence, the bands, then every metric of the schema by name
// (null where NaN); and back.
json metrics_json(const RunMetrics& m, const RunStatus& st, const Scenario& s);
RunMetrics metrics_from_json(const json& j);

}  // namespace usv
