// Ocean current: equations and sources in current.hpp.
#include "plants/current.hpp"

#include <algorithm>
#include <cmath>

#include "core/random.hpp"

namespace usv {

void CurrentParams::validate(const std::string& path) const {
  require_one_of(path, "type", type, {"none", "constant", "gauss_markov"});
  if (type != "gauss_markov") return;
  require_nonnegative(path, "speed_std", speed_std);
  require_nonnegative(path, "direction_std", direction_std);
  require_positive(path, "speed_time_constant", speed_time_constant);
  require_positive(path, "direction_time_constant", direction_time_constant);
  require_positive(path, "h", h);
  if (horizon) require_positive(path, "horizon", *horizon);
}

CurrentParams read_current(const json& section, const std::string& path) {
  if (!section.is_object()) throw InputError(path + ": must be a JSON object");
  CurrentParams p;
  ParamReader r(section, path);
  r("type", p.type);
  require_one_of(path, "type", p.type, {"none", "constant", "gauss_markov"});
  CurrentParams::visit(p, r);
  r.finish();
  p.validate(path);
  return p;
}

json write_current(const CurrentParams& p) {
  json j = write_params(p);
  j["type"] = p.type;
  return j;
}

GaussMarkovSignal::GaussMarkovSignal(double mean, double sd, double T, double h, double horizon,
                                     std::uint64_t stream_seed)
    : h_(h) {
  // Grid points up to one step beyond the first one past the horizon, as in
  // disturbances/gauss_markov.cpp: the signal on [0, horizon] does not depend on it.
  const auto n = static_cast<std::size_t>(std::max(2.0, std::ceil(horizon / h - 1e-9) + 2.0));
  t_end_ = static_cast<double>(n - 1) * h;
  rng::Rng gen(stream_seed);
  const double phi = std::exp(-h / T);
  const double q = sd * std::sqrt(-std::expm1(-2.0 * h / T));  // sd sqrt(1 - phi^2)
  x_.resize(n);
  x_[0] = mean + sd * gen.normal();  // stationary start
  for (std::size_t k = 1; k < n; ++k) x_[k] = mean + phi * (x_[k - 1] - mean) + q * gen.normal();
  m_.assign(n, 0.0);
  for (std::size_t k = 1; k + 1 < n; ++k) m_[k] = (x_[k + 1] - x_[k - 1]) / (2.0 * h);
}

// Cubic Hermite on [t_k, t_k + h], s = (t - t_k)/h (the formulas of gauss_markov.cpp).
double GaussMarkovSignal::value(double t) const {
  if (!(t > 0)) return x_.front();
  if (t >= t_end_) return x_.back();
  auto k = static_cast<std::size_t>(std::floor(t / h_));
  if (k + 1 >= x_.size()) k = x_.size() - 2;
  const double s = t / h_ - static_cast<double>(k), s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * x_[k] + h_ * ((s3 - 2 * s2 + s) * m_[k] + (s3 - s2) * m_[k + 1]) +
         (-2 * s3 + 3 * s2) * x_[k + 1];
}

double GaussMarkovSignal::rate(double t) const {
  if (!(t > 0) || t >= t_end_) return 0.0;
  auto k = static_cast<std::size_t>(std::floor(t / h_));
  if (k + 1 >= x_.size()) k = x_.size() - 2;
  const double s = t / h_ - static_cast<double>(k), s2 = s * s;
  return ((6 * s2 - 6 * s) * x_[k] + (-6 * s2 + 6 * s) * x_[k + 1]) / h_ + (3 * s2 - 4 * s + 1) * m_[k] +
         (3 * s2 - 2 * s) * m_[k + 1];
}

Current::Current(const CurrentParams& p, std::uint64_t seed, double horizon, const std::string& path)
    : p_(p), on_(p.type != "none"), varying_(p.type == "gauss_markov") {
  if (p.type == "constant") {
    vx_ = p.speed * std::cos(p.direction);
    vy_ = p.speed * std::sin(p.direction);
  }
  if (!varying_) return;
  const double H = p.horizon ? *p.horizon : (horizon > 0 ? horizon : 3600.0);
  const double n = std::ceil(H / p.h - 1e-9) + 2.0;
  if (!(n <= kMaxGridPoints))
    fail_key(path, p.horizon ? "horizon" : "h",
             "horizon / h = " + format_number(H) + " / " + format_number(p.h) + " gives " + format_number(n) +
                 " grid points (max " + std::to_string(kMaxGridPoints) + "): increase h");
  speed_ = GaussMarkovSignal(p.speed, p.speed_std, p.speed_time_constant, p.h, H, rng::derive_seed(seed, "current", 0));
  direction_ = GaussMarkovSignal(p.direction, p.direction_std, p.direction_time_constant, p.h, H,
                                 rng::derive_seed(seed, "current", 1));
}

void Current::eval(double t, double v[2], double v_dot[2]) const {
  if (!varying_) {
    v[0] = vx_;
    v[1] = vy_;
    v_dot[0] = v_dot[1] = 0.0;
    return;
  }
  const double V = speed_.value(t), beta = direction_.value(t);
  const double V1 = speed_.rate(t), beta1 = direction_.rate(t);
  const double c = std::cos(beta), s = std::sin(beta);
  v[0] = V * c;
  v[1] = V * s;
  v_dot[0] = V1 * c - V * s * beta1;
  v_dot[1] = V1 * s + V * c * beta1;
}

}  // namespace usv
