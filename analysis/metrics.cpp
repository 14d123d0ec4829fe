#include "analysis/metrics.hpp"

#include <cmath>

namespace usv {

namespace {
double sq(double v) { return v * v; }
}  // namespace

void MetricsAccumulator::on_step(const StepInfo& s) {
  const double ep = s.ep;
  if (!have_prev_) {
    t0_ = s.t;
    have_prev_ = true;
    peak_tau_ = s.tau.cwiseAbs();
  } else {
    const StepInfo& a = prev_;
    const double h = s.t - a.t;
    iae_ += 0.5 * h * (a.ep + ep);
    ise_ += 0.5 * h * (sq(a.ep) + sq(ep));
    itae_ += 0.5 * h * (a.t * a.ep + s.t * ep);
    iae_ue_ += 0.5 * h * (std::fabs(a.ue) + std::fabs(s.ue));
    iae_ve_ += 0.5 * h * (std::fabs(a.ve) + std::fabs(s.ve));
    for (int i = 0; i < 3; ++i) {
      effort_[i] += 0.5 * h * (sq(a.tau[i]) + sq(s.tau[i]));
      chattering_[i] += std::fabs(s.tau[i] - a.tau[i]);
      dist_se_[i] += 0.5 * h * (sq(a.tau_d_hat[i] - a.tau_d_lumped[i]) + sq(s.tau_d_hat[i] - s.tau_d_lumped[i]));
      dist_se_ext_[i] += 0.5 * h * (sq(a.tau_d_hat[i] - a.tau_d[i]) + sq(s.tau_d_hat[i] - s.tau_d[i]));
      dist_sq_[i] += 0.5 * h * (sq(a.tau_d_lumped[i]) + sq(s.tau_d_lumped[i]));
    }
    // The steady window [steady_start, end]: an interval straddling its start
    // contributes the part after it, with e_p^2 interpolated linearly there.
    if (s.t > steady_start_) {
      double ta = a.t, e2a = sq(a.ep);
      if (ta < steady_start_) {
        e2a += (sq(ep) - e2a) * (steady_start_ - ta) / h;
        ta = steady_start_;
      }
      ise_steady_ += 0.5 * (s.t - ta) * (e2a + sq(ep));
      steady_duration_ += s.t - ta;
    }
    sat_time_ += 0.5 * h * (double(a.saturated) + double(s.saturated));
    duration_ = s.t - t0_;
  }
  peak_tau_ = peak_tau_.cwiseMax(s.tau.cwiseAbs());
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
  const double ev = std::hypot(s.ue, s.ve);
  if (ev >= vband_) {
    vel_settled_ = false;
  } else if (!vel_settled_) {
    vel_settled_ = true;
    vel_settle_time_ = s.t;
  }
  final_ep_ = ep;
  prev_ = s;
}

RunMetrics MetricsAccumulator::result(const RunStatus& st) const {
  RunMetrics r;
  using M = Metric;
  const double T = duration_;
  r.diverged = st.diverged;
  r.diverged_time = st.diverged ? st.diverged_time : std::nan("");
  r[M::t_end] = st.t_end;
  r[M::iae] = iae_;
  r[M::ise] = ise_;
  r[M::itae] = itae_;
  r[M::iae_ue] = iae_ue_;
  r[M::iae_ve] = iae_ve_;
  r[M::final_ep] = final_ep_;
  r[M::effort_tau_u] = effort_[0];
  r[M::effort_tau_r] = effort_[2];
  r[M::peak_tau_u] = peak_tau_[0];
  r[M::peak_tau_r] = peak_tau_[2];
  if (T > 0) {
    r[M::rms_ep] = std::sqrt(ise_ / T);
    r[M::chattering_tau_u] = chattering_[0] / T;
    r[M::chattering_tau_r] = chattering_[2] / T;
    r[M::saturated_fraction] = sat_time_ / T;
    const M err[3] = {M::dist_rms_error_u, M::dist_rms_error_v, M::dist_rms_error_r};
    const M ext[3] = {M::dist_rms_error_ext_u, M::dist_rms_error_ext_v, M::dist_rms_error_ext_r};
    const M rms[3] = {M::dist_rms_u, M::dist_rms_v, M::dist_rms_r};
    for (int i = 0; i < 3; ++i) {
      r[err[i]] = std::sqrt(dist_se_[i] / T);
      r[ext[i]] = std::sqrt(dist_se_ext_[i] / T);
      r[rms[i]] = std::sqrt(dist_sq_[i] / T);
    }
  }
  // Null when the run ended (diverged) before the steady window began.
  if (steady_duration_ > 0) r[M::rms_ep_steady] = std::sqrt(ise_steady_ / steady_duration_);
  if (vel_settled_) r[M::settling_time_velocity] = vel_settle_time_;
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

namespace {
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
}  // namespace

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
      j[d.name] = num(v);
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
