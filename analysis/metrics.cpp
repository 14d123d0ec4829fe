#include "analysis/metrics.hpp"
#include "analysis/numbers.hpp"

#include <cmath>

namespace usv {

namespace {
double sq(double v) { return v * v; }
}  // namespace

// The integrands at one node, in the order of MetricsAccumulator::Integral.
inline void MetricsAccumulator::integrands(const StepInfo& s, Integrands& g) {
  g[kIae] = s.ep;
  g[kIse] = s.ep * s.ep;
  g[kItae] = s.t * s.ep;
  g[kIaeUe] = std::fabs(s.ue);
  g[kIaeVe] = std::fabs(s.ve);
  g[kEffortU] = sq(s.tau[0]);
  g[kEffortR] = sq(s.tau[2]);
  g[kSaturated] = s.saturated ? 1.0 : 0.0;
  g[kRateSaturated] = s.rate_saturated ? 1.0 : 0.0;
  const int err[3] = {kDistErrU, kDistErrV, kDistErrR};
  const int ext[3] = {kDistErrExtU, kDistErrExtV, kDistErrExtR};
  const int lumped[3] = {kDistSqU, kDistSqV, kDistSqR};
  for (int i = 0; i < 3; ++i) {
    g[err[i]] = sq(s.tau_d_hat[i] - s.tau_d_lumped[i]);
    g[ext[i]] = sq(s.tau_d_hat[i] - s.tau_d[i]);
    g[lumped[i]] = sq(s.tau_d_lumped[i]);
  }
}

inline void MetricsAccumulator::integrate(const StepInfo& s, double hh, bool first) {
  Integrands g;
  integrands(s, g);
  if (!first)
    for (int k = 0; k < kIntegrals; ++k) integral_[k] += hh * (g_prev_[k] + g[k]);
  g_prev_ = g;
}

void MetricsAccumulator::on_step(const StepInfo& s) {
  const double ep = s.ep;
  const double e2 = ep * ep;
  if (!have_prev_) {
    t0_ = s.t;
    have_prev_ = true;
    peak_tau_u_ = std::fabs(s.tau[0]);
    peak_tau_r_ = std::fabs(s.tau[2]);
    integrate(s, 0.0, true);
  } else {
    const double h = s.t - t_prev_, hh = 0.5 * h;
    const double e2_prev = g_prev_[kIse];
    integrate(s, hh, false);
    chattering_u_ += std::fabs(s.tau[0] - tau_prev_u_);
    chattering_r_ += std::fabs(s.tau[2] - tau_prev_r_);
    // The steady window [steady_start, end]: an interval straddling its start
    // contributes the part after it, with e_p^2 interpolated linearly there.
    if (s.t > steady_start_) {
      double ta = t_prev_, e2a = e2_prev;
      if (ta < steady_start_) {
        e2a += (e2 - e2a) * (steady_start_ - ta) / h;
        ta = steady_start_;
      }
      ise_steady_ += 0.5 * (s.t - ta) * (e2a + e2);
      steady_duration_ += s.t - ta;
    }
  }
  peak_tau_u_ = std::max(peak_tau_u_, std::fabs(s.tau[0]));
  peak_tau_r_ = std::max(peak_tau_r_, std::fabs(s.tau[2]));
  // Settling: the latest node outside the band resets the candidate.
  if (ep >= band_) {
    settled_candidate_valid_ = false;
  } else if (!settled_candidate_valid_) {
    settled_candidate_valid_ = true;
    settle_time_ = s.t;
    peak_since_ = ep;
  } else {
    peak_since_ = std::max(peak_since_, ep);
  }
  if (s.ue * s.ue + s.ve * s.ve >= vband2_) {
    vel_settled_ = false;
  } else if (!vel_settled_) {
    vel_settled_ = true;
    vel_settle_time_ = s.t;
  }
  final_ep_ = ep;
  t_prev_ = s.t;
  tau_prev_u_ = s.tau[0];
  tau_prev_r_ = s.tau[2];
}

RunMetrics MetricsAccumulator::result(const RunStatus& st) const {
  RunMetrics r;
  using M = Metric;
  const double T = have_prev_ ? t_prev_ - t0_ : 0.0;  // the latest node's t - the first's
  r.diverged = st.diverged;
  r.diverged_time = st.diverged ? st.diverged_time : std::nan("");
  r[M::t_end] = st.t_end;
  const auto& I = integral_;
  r[M::iae] = I[kIae];
  r[M::ise] = I[kIse];
  r[M::itae] = I[kItae];
  if (velocity_errors_) {
    r[M::iae_ue] = I[kIaeUe];
    r[M::iae_ve] = I[kIaeVe];
  }
  r[M::final_ep] = final_ep_;
  r[M::effort_tau_u] = I[kEffortU];
  r[M::effort_tau_r] = I[kEffortR];
  r[M::peak_tau_u] = peak_tau_u_;
  r[M::peak_tau_r] = peak_tau_r_;
  if (T > 0) {
    r[M::rms_ep] = std::sqrt(I[kIse] / T);
    r[M::chattering_tau_u] = chattering_u_ / T;
    r[M::chattering_tau_r] = chattering_r_ / T;
    r[M::saturated_fraction] = I[kSaturated] / T;
    r[M::rate_saturated_fraction] = I[kRateSaturated] / T;
    const M err[3] = {M::dist_rms_error_u, M::dist_rms_error_v, M::dist_rms_error_r};
    const M ext[3] = {M::dist_rms_error_ext_u, M::dist_rms_error_ext_v, M::dist_rms_error_ext_r};
    const M rms[3] = {M::dist_rms_u, M::dist_rms_v, M::dist_rms_r};
    const int i_err[3] = {kDistErrU, kDistErrV, kDistErrR};
    const int i_ext[3] = {kDistErrExtU, kDistErrExtV, kDistErrExtR};
    const int i_rms[3] = {kDistSqU, kDistSqV, kDistSqR};
    for (int i = 0; i < 3; ++i) {
      r[err[i]] = std::sqrt(I[i_err[i]] / T);
      r[ext[i]] = std::sqrt(I[i_ext[i]] / T);
      r[rms[i]] = std::sqrt(I[i_rms[i]] / T);
    }
  }
  // Null when the run ended (diverged) before the steady window began.
  if (steady_duration_ > 0) r[M::rms_ep_steady] = std::sqrt(ise_steady_ / steady_duration_);
  if (vel_settled_ && velocity_errors_) r[M::settling_time_velocity] = vel_settle_time_;
  if (settled_candidate_valid_) {
    r[M::settling_time] = settle_time_;
    r[M::peak_ep_after_settling] = peak_since_;
  }
  r[M::b_guarded_steps] = static_cast<double>(st.b_guarded_steps);
  r[M::steps] = static_cast<double>(st.steps);
  r[M::rejected_steps] = static_cast<double>(st.rejected_steps);
  r[M::wall_seconds] = st.wall_seconds;
  return r;
}

json metrics_json(const RunMetrics& m, const RunStatus& st, double settling_band, double velocity_band) {
  json j;
  j["diverged"] = st.diverged;
  j["diverged_time"] = st.diverged ? json(st.diverged_time) : json(nullptr);
  if (st.diverged) j["diverged_reason"] = st.diverged_reason;
  j["settling_band"] = settling_band;
  j["velocity_band"] = velocity_band;
  for (const auto& d : metric_schema()) {
    const double v = m[d.id];
    // Counts stay integers in the JSON.
    if (std::string(d.unit) == "1" && d.better == Better::none && std::isfinite(v) && v == std::floor(v))
      j[d.name] = static_cast<long long>(v);
    else
      j[d.name] = finite_or_null(v);
  }
  j["samples"] = st.samples;
  j["wall_seconds_per_simulated_second"] = st.t_end > 0 ? st.wall_seconds / st.t_end : 0.0;
  return j;
}

RunMetrics metrics_from_json(const json& j) {
  RunMetrics r;
  r.diverged = j.value("diverged", false);
  if (r.diverged && j.contains("diverged_time") && j["diverged_time"].is_number())
    r.diverged_time = j["diverged_time"].get<double>();
  for (const auto& d : metric_schema())
    if (auto it = j.find(d.name); it != j.end() && it->is_number()) r[d.id] = it->get<double>();
  return r;
}

}  // namespace usv
