#include "disturbances/gauss_markov.hpp"
#include "disturbances/random_sinusoids.hpp"
#include "disturbances/sinusoids.hpp"
#include "disturbances/wave_spectrum.hpp"

namespace usv {

namespace {
// The family's one registry: the built-in types on first use, then those registered from outside.
DisturbanceRegistry& mutable_disturbance_registry() {
  static DisturbanceRegistry reg = [] {
    DisturbanceRegistry r("disturbance");
    r.add("none", "no disturbance", [](const json& j, const std::string& path, const DisturbanceContext&) {
      ParamReader rd(j, path);
      rd.accept("type");
      rd.finish();
      return std::make_unique<NoDisturbance>();
    });
    r.add("sinusoids", "per channel: bias + scale * sum of amplitude sin/cos(omega t + phase) (eq. 49, 50)",
          [](const json& j, const std::string& path, const DisturbanceContext&) {
            return SinusoidsDisturbance::from_json(j, path);
          });
    r.add("random_sinusoids",
          "per channel: bias + sum of K sines, amplitude/omega/phase drawn uniformly from simulation.seed",
          [](const json& j, const std::string& path, const DisturbanceContext& ctx) {
            return RandomSinusoidsDisturbance::from_json(j, path, ctx);
          });
    r.add("gauss_markov",
          "per channel: first-order Gauss-Markov (T, sigma, mu), exact on a grid h, C1 Hermite in between, "
          "from simulation.seed",
          [](const json& j, const std::string& path, const DisturbanceContext& ctx) {
            return GaussMarkovDisturbance::from_json(j, path, ctx);
          });
    r.add("wave_spectrum",
          "JONSWAP/PM sea (hs, tp, gamma, beta), N random-phase waves, GENERIC box Froude-Krylov forces "
          "at a fixed nominal heading, from simulation.seed",
          [](const json& j, const std::string& path, const DisturbanceContext& ctx) {
            return WaveSpectrumDisturbance::from_json(j, path, ctx);
          });
    return r;
  }();
  return reg;
}
}  // namespace

const DisturbanceRegistry& disturbance_registry() { return mutable_disturbance_registry(); }

void register_disturbance(const std::string& name, const std::string& description, DisturbanceRegistry::Factory factory,
                 const std::string& origin) {
  mutable_disturbance_registry().add_external(name, description, std::move(factory), origin);
}

}  // namespace usv
