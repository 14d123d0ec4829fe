// Random sum of sinusoids per channel; equations and defaults in random_sinusoids.hpp.
#include "disturbances/random_sinusoids.hpp"

#include <cmath>

#include "core/random.hpp"

namespace usv {

namespace {

void require_range(const std::string& path, const char* key, const std::vector<double>& r) {
  if (r.size() != 2) fail_key(path, key, "must be [min, max] (2 numbers, got " + std::to_string(r.size()) + ")");
  for (double x : r) require_finite(path, key, x);
  if (!(r[0] >= 0)) fail_key(path, key, "min must be >= 0 (got " + format_number(r[0]) + ")");
  if (!(r[0] <= r[1]))
    fail_key(path, key, "min must not exceed max (got [" + format_number(r[0]) + ", " + format_number(r[1]) + "])");
}
}  // namespace

void RandomSinusoidChannelParams::validate(const std::string& path) const {
  if (count < 0) fail_key(path, "count", "must be >= 0 (got " + std::to_string(count) + ")");
  if (count > 10000) fail_key(path, "count", "must be <= 10000 (got " + std::to_string(count) + ")");
  require_range(path, "amplitude", amplitude);
  require_range(path, "omega", omega);
  require_finite(path, "bias", bias);
}

RandomSinusoidsParams::RandomSinusoidsParams() {
  channel[0].amplitude = {0.5e5, 1.5e5};
  channel[0].omega = {0.1, 0.6};
  channel[1].amplitude = {0.5e4, 1.5e4};
  channel[1].omega = {0.05, 0.5};
  channel[2].amplitude = {0.5e6, 1.5e6};
  channel[2].omega = {0.2, 0.6};
}

RandomSinusoidsDisturbance::RandomSinusoidsDisturbance(const RandomSinusoidsParams& p, std::uint64_t seed) : p_(p) {
  for (int c = 0; c < 3; ++c) {
    const auto& cp = p_.channel[c];
    rng::Rng gen(seed, "random_sinusoids", static_cast<std::uint64_t>(c));
    ch_[c].scale = 1.0;
    ch_[c].bias = cp.bias;
    ch_[c].terms.reserve(static_cast<std::size_t>(cp.count));
    for (int k = 0; k < cp.count; ++k) {
      SinusoidTerm term;
      term.amplitude = gen.uniform(cp.amplitude[0], cp.amplitude[1]);
      term.omega = gen.uniform(cp.omega[0], cp.omega[1]);
      term.phase = gen.uniform(0.0, rng::kTwoPi);
      term.cosine = false;
      ch_[c].terms.push_back(term);
    }
  }
}

std::unique_ptr<Disturbance> RandomSinusoidsDisturbance::from_json(const json& j, const std::string& path,
                                                                   const DisturbanceContext& ctx) {
  if (!j.is_object()) throw InputError(path + ": must be a JSON object");
  RandomSinusoidsParams p;
  ParamReader top(j, path);
  top.accept("type");
  for (int c = 0; c < 3; ++c) {
    const json* cj = top.find(kSinusoidChannels[c]);
    if (!cj) continue;
    const std::string cpath = top.key_path(kSinusoidChannels[c]);
    if (!cj->is_object()) throw InputError(cpath + ": must be an object {count, amplitude, omega, bias}");
    // Missing keys keep this channel's defaults.
    RandomSinusoidChannelParams cp = p.channel[c];
    ParamReader r(*cj, cpath);
    RandomSinusoidChannelParams::visit(cp, r);
    r.finish();
    cp.validate(cpath);
    p.channel[c] = cp;
  }
  top.finish();
  return std::make_unique<RandomSinusoidsDisturbance>(p, ctx.seed);
}

Vec3 RandomSinusoidsDisturbance::eval(double t) const {
  return {ch_[0].eval(t), ch_[1].eval(t), ch_[2].eval(t)};
}

Vec3 RandomSinusoidsDisturbance::rate(double t) const {
  return {ch_[0].rate(t), ch_[1].rate(t), ch_[2].rate(t)};
}

json RandomSinusoidsDisturbance::to_json() const {
  json j;
  j["type"] = "random_sinusoids";
  for (int c = 0; c < 3; ++c) j[kSinusoidChannels[c]] = write_params(p_.channel[c]);
  return j;
}

}  // namespace usv
