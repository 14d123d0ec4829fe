// JONSWAP / Pierson-Moskowitz sea and generic box Froude-Krylov wave forces;
// equations, sources and defaults in wave_spectrum.hpp.
#include "disturbances/wave_spectrum.hpp"

#include <algorithm>
#include <cmath>

#include "core/random.hpp"

namespace usv {

namespace {

double sinc(double u) { return std::fabs(u) < 1e-6 ? 1.0 - u * u / 6.0 : std::sin(u) / u; }
// d/du sin(u)/u = (u cos u - sin u)/u^2; series -u/3 + u^3/30 near 0.
double sinc_prime(double u) {
  if (std::fabs(u) < 1e-3) return -u / 3.0 + u * u * u / 30.0;
  return (u * std::cos(u) - std::sin(u)) / (u * u);
}
// (1 - e^{-x}) / x, x = k T_d >= 0.
double depth_attenuation(double x) { return x < 1e-8 ? 1.0 - 0.5 * x : -std::expm1(-x) / x; }
}  // namespace

double WaveSpectrumParams::omega_p() const { return rng::kTwoPi / tp; }
double WaveSpectrumParams::omega_lo() const { return omega_min ? *omega_min : 0.5 * omega_p(); }
double WaveSpectrumParams::omega_hi() const { return omega_max ? *omega_max : 4.0 * omega_p(); }

double WaveSpectrumParams::density(double w) const {
  if (!(w > 0)) return 0.0;
  const double wp = omega_p();
  const double r = wp / w;
  const double r4 = r * r * r * r;
  const double s_pm = 5.0 / 16.0 * hs * hs * wp * wp * wp * wp / (w * w * w * w * w) * std::exp(-1.25 * r4);
  if (spectrum == "pm") return s_pm;
  const double sig = w <= wp ? 0.07 : 0.09;
  const double d = (w - wp) / (sig * wp);
  const double a_gamma = 1.0 - 0.287 * std::log(gamma);
  return a_gamma * s_pm * std::pow(gamma, std::exp(-0.5 * d * d));
}

void WaveSpectrumParams::validate(const std::string& path) const {
  require_one_of(path, "spectrum", spectrum, {"jonswap", "pm"});
  require_positive(path, "hs", hs);
  require_positive(path, "tp", tp);
  if (!(gamma >= 1.0 && gamma <= 20.0)) fail_key(path, "gamma", "must be in [1, 20] (got " + format_number(gamma) + ")");
  require_nonnegative(path, "speed", speed);
  if (N < 1 || N > 100000) fail_key(path, "N", "must be in [1, 100000] (got " + std::to_string(N) + ")");
  if (omega_min) require_positive(path, "omega_min", *omega_min);
  if (omega_max) require_positive(path, "omega_max", *omega_max);
  if (!(omega_hi() > omega_lo()))
    fail_key(path, omega_max ? "omega_max" : "omega_min",
             "frequency range must have omega_max > omega_min (got [" + format_number(omega_lo()) + ", " +
                 format_number(omega_hi()) + "] rad/s)");
  require_one_of(path, "frequencies", frequencies, {"jittered", "equal"});
  require_positive(path, "rho", rho);
  require_positive(path, "g", g);
  require_positive(path, "length", length);
  require_positive(path, "beam", beam);
  require_positive(path, "draft", draft);
  if (table_step) require_nonnegative(path, "table_step", *table_step);
  if (horizon) require_positive(path, "horizon", *horizon);
}

namespace {
double resolve_horizon(const WaveSpectrumParams& p, double context_horizon) {
  if (p.horizon) return *p.horizon;
  return context_horizon > 0 ? context_horizon : WaveSpectrumDisturbance::kDefaultHorizon;
}
double auto_table_step(double max_we) { return max_we > 0 ? std::min(0.1, 0.2 / max_we) : 0.1; }
}  // namespace

WaveSpectrumDisturbance::WaveSpectrumDisturbance(const WaveSpectrumParams& p, std::uint64_t seed,
                                                 double context_horizon, const std::string& path)
    : p_(p) {
  const double lo = p_.omega_lo(), hi = p_.omega_hi();
  const double dw = (hi - lo) / p_.N;
  const double chi = p_.beta - p_.heading;
  const double cchi = std::cos(chi), schi = std::sin(chi);
  const double L = p_.length, B = p_.beam, Td = p_.draft;
  const double rg = p_.rho * p_.g;
  rng::Rng gen(seed, "wave_spectrum", 0);
  comp_.resize(static_cast<std::size_t>(p_.N));
  for (int i = 0; i < p_.N; ++i) {
    // Two uniforms per component in both frequency modes, so the phases are
    // the same draws for "jittered" and "equal".
    const double u = gen.uniform();
    const double phase = gen.uniform(0.0, rng::kTwoPi);
    WaveComponent& w = comp_[static_cast<std::size_t>(i)];
    w.omega = lo + (i + (p_.frequencies == "equal" ? 0.5 : u)) * dw;
    w.amplitude = std::sqrt(2.0 * p_.density(w.omega) * dw);
    w.phase = phase;
    w.k = w.omega * w.omega / p_.g;
    w.omega_e = w.omega - w.k * p_.speed * cchi;
    const double kx = 0.5 * w.k * L * cchi, ky = 0.5 * w.k * B * schi;
    const double fk = rg * w.amplitude * Td * depth_attenuation(w.k * Td);
    // tau_du, tau_dv ~ sin(theta); tau_dr ~ cos(theta) (see header).
    w.s[0] = -p_.gain[0] * 2.0 * fk * B * sinc(ky) * std::sin(kx);
    w.s[1] = -p_.gain[1] * 2.0 * fk * L * sinc(kx) * std::sin(ky);
    w.c[2] = -p_.gain[2] * fk * (L * L * std::sin(ky) * sinc_prime(kx) - B * B * std::sin(kx) * sinc_prime(ky));
  }
  // Table of exact values and derivatives (see header).
  const double max_we = max_encounter_frequency();
  h_tab_ = p_.table_step ? *p_.table_step : auto_table_step(max_we);
  if (h_tab_ > 0) {
    if (h_tab_ * max_we > 0.5)
      fail_key(path, "table_step",
               "times the largest encounter frequency (" + format_number(max_we) + " rad/s) must be <= 0.5 (got " +
                   format_number(h_tab_) + " s): reduce it, or null for automatic");
    const double H = resolve_horizon(p_, context_horizon);
    const double nodes = std::ceil(H / h_tab_ - 1e-9) + 2.0;  // t_end > H: [0, H] is inside the table
    if (!(nodes <= kMaxTableNodes))
      fail_key(path, p_.horizon ? "horizon" : "table_step",
               "horizon / table_step = " + format_number(H) + " / " + format_number(h_tab_) + " gives " +
                   format_number(nodes) + " table nodes (max " + std::to_string(kMaxTableNodes) + ")");
    const auto n = static_cast<std::size_t>(std::max(2.0, nodes));
    t_tab_end_ = static_cast<double>(n - 1) * h_tab_;
    tab_.resize(6 * n);
    for (std::size_t j = 0; j < n; ++j) {
      const double t = static_cast<double>(j) * h_tab_;
      const Vec3 f = eval_exact(t), df = rate_exact(t);
      for (int c = 0; c < 3; ++c) {
        tab_[6 * j + c] = f[c];
        tab_[6 * j + 3 + c] = df[c];
      }
    }
  }
}

double WaveSpectrumDisturbance::max_encounter_frequency() const {
  double m = 0;
  for (const auto& w : comp_) m = std::max(m, std::fabs(w.omega_e));
  return m;
}

std::unique_ptr<Disturbance> WaveSpectrumDisturbance::from_json(const json& j, const std::string& path,
                                                                const DisturbanceContext& ctx) {
  return std::make_unique<WaveSpectrumDisturbance>(read_params<WaveSpectrumParams>(j, path), ctx.seed, ctx.horizon,
                                                   path);
}

Vec3 WaveSpectrumDisturbance::eval(double t) const {
  if (!(t >= 0 && t < t_tab_end_)) return eval_exact(t);
  const double h = h_tab_;
  auto j = static_cast<std::size_t>(std::floor(t / h));
  if (6 * (j + 2) > tab_.size()) j = tab_.size() / 6 - 2;
  const double s = t / h - static_cast<double>(j);
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  const double* a = &tab_[6 * j];
  const double* b = a + 6;
  return {h00 * a[0] + h01 * b[0] + h * (h10 * a[3] + h11 * b[3]),
          h00 * a[1] + h01 * b[1] + h * (h10 * a[4] + h11 * b[4]),
          h00 * a[2] + h01 * b[2] + h * (h10 * a[5] + h11 * b[5])};
}

Vec3 WaveSpectrumDisturbance::rate(double t) const {
  if (!(t >= 0 && t < t_tab_end_)) return rate_exact(t);
  const double h = h_tab_;
  auto j = static_cast<std::size_t>(std::floor(t / h));
  if (6 * (j + 2) > tab_.size()) j = tab_.size() / 6 - 2;
  const double s = t / h - static_cast<double>(j);
  const double s2 = s * s;
  const double d00 = (6 * s2 - 6 * s) / h, d10 = 3 * s2 - 4 * s + 1, d01 = (-6 * s2 + 6 * s) / h, d11 = 3 * s2 - 2 * s;
  const double* a = &tab_[6 * j];
  const double* b = a + 6;
  return {d00 * a[0] + d01 * b[0] + d10 * a[3] + d11 * b[3],
          d00 * a[1] + d01 * b[1] + d10 * a[4] + d11 * b[4],
          d00 * a[2] + d01 * b[2] + d10 * a[5] + d11 * b[5]};
}

Vec3 WaveSpectrumDisturbance::eval_exact(double t) const {
  double f0 = 0, f1 = 0, f2 = 0;
  for (const auto& w : comp_) {
    const double th = w.omega_e * t + w.phase;
    const double c = std::cos(th), s = std::sin(th);
    f0 += w.c[0] * c + w.s[0] * s;
    f1 += w.c[1] * c + w.s[1] * s;
    f2 += w.c[2] * c + w.s[2] * s;
  }
  return {f0, f1, f2};
}

Vec3 WaveSpectrumDisturbance::rate_exact(double t) const {
  double f0 = 0, f1 = 0, f2 = 0;
  for (const auto& w : comp_) {
    const double th = w.omega_e * t + w.phase;
    const double c = w.omega_e * std::cos(th), s = w.omega_e * std::sin(th);
    f0 += w.s[0] * c - w.c[0] * s;
    f1 += w.s[1] * c - w.c[1] * s;
    f2 += w.s[2] * c - w.c[2] * s;
  }
  return {f0, f1, f2};
}

double WaveSpectrumDisturbance::elevation(double t) const {
  double z = 0;
  for (const auto& w : comp_) z += w.amplitude * std::cos(w.omega * t + w.phase);
  return z;
}

double WaveSpectrumDisturbance::realised_m0() const {
  double m0 = 0;
  for (const auto& w : comp_) m0 += 0.5 * w.amplitude * w.amplitude;
  return m0;
}

Vec3 WaveSpectrumDisturbance::force_rms() const {
  Vec3 v = Vec3::Zero();
  for (const auto& w : comp_)
    for (int c = 0; c < 3; ++c) v[c] += 0.5 * (w.c[c] * w.c[c] + w.s[c] * w.s[c]);
  return v.cwiseSqrt();
}

json WaveSpectrumDisturbance::to_json() const {
  json j = write_params(p_);
  j["type"] = "wave_spectrum";
  return j;
}

}  // namespace usv
