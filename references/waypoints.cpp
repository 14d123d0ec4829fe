// Waypoint trajectory: septic Hermite segments through the waypoints, timed by
// leg length over leg speed (docs/mathematics.md, section "Figure-eight and
// waypoint references").
#include "references/waypoints.hpp"

#include <algorithm>
#include <cmath>

namespace usv {

namespace {

std::vector<std::array<double, 2>> parse_waypoints(const json& w, const std::string& key) {
  if (!w.is_array()) throw InputError(key + ": must be an array of [x, y] pairs");
  std::vector<std::array<double, 2>> out;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const json& e = w[i];
    if (!e.is_array() || e.size() != 2 || !e[0].is_number() || !e[1].is_number())
      throw InputError(key + "." + std::to_string(i) + ": must be [x, y], two numbers (m)");
    out.push_back({e[0].get<double>(), e[1].get<double>()});
  }
  return out;
}

// Coefficients c4..c7 of q(tau) = sum c_k tau^k on [0, 1] from c0..c3 and the
// end conditions q(1) = P1, q'(1) = V1, q''(1) = A1, q'''(1) = J1: the inverse of
// the 4 x 4 matrix [[1,1,1,1],[4,5,6,7],[12,20,30,42],[24,60,120,210]] applied to
// the residuals of the end conditions after the c0..c3 terms.
void septic_hermite(double P0, double V0, double A0, double J0, double P1, double V1, double A1, double J1,
                    std::array<double, 8>& c) {
  c[0] = P0;
  c[1] = V0;
  c[2] = A0 / 2.0;
  c[3] = J0 / 6.0;
  const double r0 = P1 - (c[0] + c[1] + c[2] + c[3]);
  const double r1 = V1 - (c[1] + 2.0 * c[2] + 3.0 * c[3]);
  const double r2 = A1 - (2.0 * c[2] + 6.0 * c[3]);
  const double r3 = J1 - 6.0 * c[3];
  c[4] = 35.0 * r0 - 15.0 * r1 + 2.5 * r2 - r3 / 6.0;
  c[5] = -84.0 * r0 + 39.0 * r1 - 7.0 * r2 + 0.5 * r3;
  c[6] = 70.0 * r0 - 34.0 * r1 + 6.5 * r2 - 0.5 * r3;
  c[7] = -20.0 * r0 + 10.0 * r1 - 2.0 * r2 + r3 / 6.0;
}

struct Derivs {
  double p, d1, d2, d3;  // q and its tau-derivatives
};

Derivs horner(const std::array<double, 8>& c, double s) {
  Derivs d;
  d.p = ((((((c[7] * s + c[6]) * s + c[5]) * s + c[4]) * s + c[3]) * s + c[2]) * s + c[1]) * s + c[0];
  d.d1 = (((((7 * c[7] * s + 6 * c[6]) * s + 5 * c[5]) * s + 4 * c[4]) * s + 3 * c[3]) * s + 2 * c[2]) * s + c[1];
  d.d2 = ((((42 * c[7] * s + 30 * c[6]) * s + 20 * c[5]) * s + 12 * c[4]) * s + 6 * c[3]) * s + 2 * c[2];
  d.d3 = (((210 * c[7] * s + 120 * c[6]) * s + 60 * c[5]) * s + 24 * c[4]) * s + 6 * c[3];
  return d;
}

}  // namespace

WaypointsParams read_waypoints_params(const json& section, const std::string& path) {
  if (!section.is_object()) throw InputError(path + ": must be a JSON object");
  WaypointsParams p;
  ParamReader r(section, path);
  r.accept("type");
  if (const json* w = r.find("waypoints")) p.waypoints = parse_waypoints(*w, r.key_path("waypoints"));
  WaypointsParams::visit(p, r);
  r.finish();
  p.validate(path);
  return p;
}

void WaypointsParams::validate(const std::string& path) const {
  const std::string wkey = join_path(path, "waypoints");
  if (waypoints.size() < 2)
    throw InputError(wkey + ": needs at least 2 waypoints (got " + std::to_string(waypoints.size()) + ")");
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    for (int k = 0; k < 2; ++k)
      if (!std::isfinite(waypoints[i][k]))
        throw InputError(wkey + "." + std::to_string(i) + "." + std::to_string(k) + ": must be finite");
      else
        require_reference_value(wkey + "." + std::to_string(i), std::to_string(k).c_str(), waypoints[i][k]);
    if (i > 0 && waypoints[i] == waypoints[i - 1])
      throw InputError(wkey + "." + std::to_string(i) + ": equals waypoint " + std::to_string(i - 1) +
                       " (consecutive waypoints must differ)");
  }
  require_positive(path, "speed", speed);
  require_reference_value(path, "speed", speed);
  if (!leg_speeds.empty()) {
    const std::size_t legs = waypoints.size() - 1;
    if (leg_speeds.size() != legs)
      fail_key(path, "leg_speeds", "must have one entry per leg (" + std::to_string(legs) + " legs, got " +
                                       std::to_string(leg_speeds.size()) + "), or be empty");
    for (std::size_t i = 0; i < legs; ++i)
      if (!(leg_speeds[i] > 0) || !std::isfinite(leg_speeds[i]))
        throw InputError(join_path(path, "leg_speeds") + "." + std::to_string(i) + ": must be finite and > 0 (got " +
                         format_number(leg_speeds[i]) + ")");
      else
        require_reference_value(join_path(path, "leg_speeds"), std::to_string(i).c_str(), leg_speeds[i]);
  }
  require_one_of(path, "start", start, {"rest", "cruise"});
  require_one_of(path, "end", end, {"rest", "cruise"});
}

WaypointsReference::WaypointsReference(const WaypointsParams& p) : p_(p) {
  const auto& P = p_.waypoints;
  const std::size_t n = P.size() - 1;  // legs
  // Leg k runs from P_k to P_{k+1}: nominal velocity w_k = V_k d_k, nominal duration tau_k = L_k / V_k.
  std::vector<double> wx(n), wy(n), tau(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double dx = P[k + 1][0] - P[k][0], dy = P[k + 1][1] - P[k][1];
    const double L = std::hypot(dx, dy);
    const double V = p_.leg_speeds.empty() ? p_.speed : p_.leg_speeds[k];
    wx[k] = V * dx / L;
    wy[k] = V * dy / L;
    tau[k] = L / V;
  }
  const bool rest0 = p_.start == "rest", restn = p_.end == "rest";
  // Knot velocity and acceleration: those of the parabola through the nominal
  // leg velocities (exact for uniform motion on a line); the jerk is 0 at every knot.
  std::vector<double> vx(n + 1), vy(n + 1), ax(n + 1, 0.0), ay(n + 1, 0.0);
  vx[0] = rest0 ? 0.0 : wx[0];
  vy[0] = rest0 ? 0.0 : wy[0];
  vx[n] = restn ? 0.0 : wx[n - 1];
  vy[n] = restn ? 0.0 : wy[n - 1];
  for (std::size_t i = 1; i < n; ++i) {
    const double ta = tau[i - 1], tb = tau[i], s = ta + tb;
    vx[i] = (tb * wx[i - 1] + ta * wx[i]) / s;
    vy[i] = (tb * wy[i - 1] + ta * wy[i]) / s;
    ax[i] = 2.0 * (wx[i] - wx[i - 1]) / s;
    ay[i] = 2.0 * (wy[i] - wy[i - 1]) / s;
  }
  // A leg that starts or ends at rest takes one more tau per rest end: on a
  // straight leg from rest to cruise the speed is then the quintic smoothstep
  // from 0 to V, whose mean is V / 2.
  t_.assign(n + 1, 0.0);
  seg_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double h = tau[k] * (1.0 + ((k == 0 && rest0) ? 1.0 : 0.0) + ((k + 1 == n && restn) ? 1.0 : 0.0));
    Segment& g = seg_[k];
    g.h = h;
    g.inv_h = 1.0 / h;
    const double h2 = h * h;
    septic_hermite(P[k][0], vx[k] * h, ax[k] * h2, 0.0, P[k + 1][0], vx[k + 1] * h, ax[k + 1] * h2, 0.0, g.cx);
    septic_hermite(P[k][1], vy[k] * h, ay[k] * h2, 0.0, P[k + 1][1], vy[k + 1] * h, ay[k + 1] * h2, 0.0, g.cy);
    t_[k + 1] = t_[k] + h;
  }
  v0x_ = vx[0];
  v0y_ = vy[0];
  vnx_ = vx[n];
  vny_ = vy[n];
}

RefPoint WaypointsReference::eval(double t) const {
  RefPoint r;
  const auto& P = p_.waypoints;
  if (t < t_.front() || t >= t_.back()) {
    // Outside the waypoints: uniform motion at the end velocity (zero at rest), C3 with the segment.
    const bool before = t < t_.front();
    const std::array<double, 2>& E = before ? P.front() : P.back();
    const double dt = t - (before ? t_.front() : t_.back());
    r.xd1 = before ? v0x_ : vnx_;
    r.yd1 = before ? v0y_ : vny_;
    r.xd = E[0] + r.xd1 * dt;
    r.yd = E[1] + r.yd1 * dt;
    return r;
  }
  // t_0 <= t < t_n here, so k is in [0, n-1]; the min keeps a NaN t (no comparison holds) in range.
  const std::size_t k = std::min(
      static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1, seg_.size() - 1);
  const Segment& g = seg_[k];
  const double s = (t - t_[k]) * g.inv_h;
  const double i1 = g.inv_h, i2 = i1 * i1, i3 = i2 * i1;
  const Derivs x = horner(g.cx, s), y = horner(g.cy, s);
  r.xd = x.p;
  r.yd = y.p;
  r.xd1 = x.d1 * i1;
  r.yd1 = y.d1 * i1;
  r.xd2 = x.d2 * i2;
  r.yd2 = y.d2 * i2;
  r.xd3 = x.d3 * i3;
  r.yd3 = y.d3 * i3;
  return r;
}

json WaypointsReference::to_json() const {
  json j = write_params(p_);
  json w = json::array();
  for (const auto& q : p_.waypoints) w.push_back({q[0], q[1]});
  j["waypoints"] = w;
  j["type"] = "waypoints";
  return j;
}

}  // namespace usv
