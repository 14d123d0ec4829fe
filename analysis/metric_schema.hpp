// The one definition of every per-run metric (docs/mathematics.md section 9):
// its name, unit, direction and meaning. Every metric accumulates at the
// accepted integration steps (analysis/metrics.cpp), not at output samples. metrics.json, runs.csv, the
// reproduction and Monte Carlo summaries, the claims, the reports and the
// tuning objective all take names, units and directions from this table; no
// metric name is spelled anywhere else in the C++ code.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>

namespace usv {

// How "better" orders a metric: lower (errors, effort), or not a figure of merit.
enum class Better { lower, none };

// How a missing value (NaN in RunMetrics, null in JSON) reads in rank statistics:
//   censored: the event never happened (never settled): +infinity, worse than any value;
//   absent:   not defined for this run (e.g. the steady window was never reached).
enum class Missing { censored, absent };

// X(name, unit, better, missing, in_summary, deterministic, meaning)
//   in_summary:    summarised per configuration in sweeps and compared in pairs;
//   deterministic: a pure function of the scenario (not wall time), so it may
//                  enter files that must be byte-identical at any thread count.
#define USV_METRICS(X)                                                                                               \
  X(t_end, "s", none, absent, false, true, "last time reached with a finite state")                                \
  X(iae, "m s", lower, absent, true, true, "integral of e_p dt (e_p = distance to the reference point)")            \
  X(ise, "m^2 s", lower, absent, false, true, "integral of e_p^2 dt")                                               \
  X(itae, "m s^2", lower, absent, false, true, "integral of t e_p dt")                                              \
  X(rms_ep, "m", lower, absent, true, true, "RMS of e_p over the run")                                               \
  X(rms_ep_steady, "m", lower, absent, true, true,                                                                   \
    "RMS of e_p over the last metrics.steady_fraction of the horizon (null if the run ended before it)")            \
  X(settling_time, "s", lower, censored, true, true,                                                                 \
    "first time after which e_p stays below metrics.settling_band to the end (null: never)")                         \
  X(peak_ep_after_settling, "m", lower, censored, false, true, "largest e_p after the settling time")               \
  X(final_ep, "m", lower, absent, true, true, "e_p at the last time reached")                                        \
  X(settling_time_velocity, "s", lower, censored, true, true,                                                        \
    "first time after which |(ue, ve)| stays below metrics.velocity_band to the end (null: never)")                  \
  X(iae_ue, "m", lower, absent, false, true, "integral of |ue| dt (surge velocity error, eq. 10)")                   \
  X(iae_ve, "m", lower, absent, false, true, "integral of |ve| dt (sway velocity error, eq. 10)")                    \
  X(effort_tau_u, "N^2 s", lower, absent, true, true, "integral of tau_u^2 dt (applied)")                           \
  X(effort_tau_r, "N^2 m^2 s", lower, absent, true, true, "integral of tau_r^2 dt (applied)")                        \
  X(peak_tau_u, "N", lower, absent, true, true, "max |tau_u| (applied)")                                            \
  X(peak_tau_r, "N m", lower, absent, true, true, "max |tau_r| (applied)")                                          \
  X(chattering_tau_u, "N/s", lower, absent, true, true, "total variation of tau_u per second (applied)")            \
  X(chattering_tau_r, "N m/s", lower, absent, true, true, "total variation of tau_r per second (applied)")          \
  X(saturated_fraction, "1", lower, absent, true, true, "fraction of time the command exceeded an actuator limit") \
  X(rate_saturated_fraction, "1", lower, absent, false, true,                                                       \
    "fraction of time an actuator rate limit was active (vessel.tau_u_rate_max, tau_r_rate_max)")                   \
  X(dist_rms_error_u, "N", lower, absent, true, true,                                                                \
    "RMS of tau_du^ minus the lumped surge disturbance the observer estimates (external + model error)")            \
  X(dist_rms_error_v, "N", lower, absent, true, true, "RMS of tau_dv^ minus the lumped sway disturbance")           \
  X(dist_rms_error_r, "N m", lower, absent, true, true, "RMS of tau_dr^ minus the lumped yaw disturbance")          \
  X(dist_rms_error_ext_u, "N", lower, absent, false, true, "RMS of tau_du^ minus the external tau_du alone")        \
  X(dist_rms_error_ext_v, "N", lower, absent, false, true, "RMS of tau_dv^ minus the external tau_dv alone")        \
  X(dist_rms_error_ext_r, "N m", lower, absent, false, true, "RMS of tau_dr^ minus the external tau_dr alone")      \
  X(dist_rms_u, "N", none, absent, false, true, "RMS of the lumped surge disturbance (scale of the error)")         \
  X(dist_rms_v, "N", none, absent, false, true, "RMS of the lumped sway disturbance")                               \
  X(dist_rms_r, "N m", none, absent, false, true, "RMS of the lumped yaw disturbance")                              \
  X(b_guarded_steps, "1", none, absent, false, true, "accepted steps whose control evaluation at the step's start hit the |b| >= b_min guard")     \
  X(steps, "1", none, absent, false, true, "accepted integration steps (control samples in sampled-data mode)")     \
  X(rejected_steps, "1", none, absent, false, true, "rejected dp5 steps")                                           \
  X(wall_seconds, "s", none, absent, false, false, "wall time of the simulation alone (no file writing)")

enum class Metric : int {
#define USV_METRIC_ENUM(name, unit, better, missing, summary, det, meaning) name,
  USV_METRICS(USV_METRIC_ENUM)
#undef USV_METRIC_ENUM
};

constexpr std::size_t kMetricCount = 0
#define USV_METRIC_COUNT(name, unit, better, missing, summary, det, meaning) +1
    USV_METRICS(USV_METRIC_COUNT)
#undef USV_METRIC_COUNT
    ;

// How many metrics have in_summary set.
constexpr std::size_t kSummaryMetricCount = 0
#define USV_METRIC_SUMMARY_COUNT(name, unit, better, missing, summary, det, meaning) +((summary) ? 1 : 0)
    USV_METRICS(USV_METRIC_SUMMARY_COUNT)
#undef USV_METRIC_SUMMARY_COUNT
    ;

struct MetricDef {
  Metric id;
  const char* name;
  const char* unit;
  Better better;
  Missing missing;
  bool in_summary;
  bool deterministic;
  const char* meaning;
};

const std::array<MetricDef, kMetricCount>& metric_schema();
inline const MetricDef& metric_def(Metric m) { return metric_schema()[static_cast<std::size_t>(m)]; }
inline const char* metric_name(Metric m) { return metric_def(m).name; }
// The metric of that name, if any (for names read from user files: tune objectives, ...).
std::optional<Metric> metric_from_name(const std::string& name);
// All names, comma-separated (for error messages).
std::string metric_names_joined();

// The metrics of one run, typed: NaN is "null" (never reached or not defined).
struct RunMetrics {
  std::array<double, kMetricCount> v;
  bool diverged = false;
  double diverged_time = std::nan("");  // NaN unless diverged
  RunMetrics() { v.fill(std::nan("")); }
  double& operator[](Metric m) { return v[static_cast<std::size_t>(m)]; }
  double operator[](Metric m) const { return v[static_cast<std::size_t>(m)]; }
  bool has(Metric m) const { return !std::isnan((*this)[m]); }
};

}  // namespace usv
