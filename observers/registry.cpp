#include "observers/ideal.hpp"
#include "observers/leso.hpp"
#include "observers/ndob.hpp"
#include "observers/neso.hpp"

namespace usv {

namespace {
void no_keys(const json& j, const std::string& path) {
  ParamReader rd(j, path);
  rd.accept("type");
  rd.finish();
}
}  // namespace

namespace {
// The family's one registry: the built-in types on first use, then those registered from outside.
ObserverRegistry& mutable_observer_registry() {
  static ObserverRegistry reg = [] {
    ObserverRegistry r("observer");
    r.add("neso", "nonlinear extended state observer (eq. 16-19)",
          [](const json& j, const std::string& path, const ObserverContext& ctx) {
            return std::make_unique<Neso>(read_params<NesoParams>(j, path), ctx.nominal);
          });
    r.add("leso", "linear extended state observer, bandwidth omega0 (docs/mathematics.md section 7)",
          [](const json& j, const std::string& path, const ObserverContext& ctx) {
            return std::make_unique<Leso>(read_params<LesoParams>(j, path), ctx.nominal);
          });
    r.add("ndob", "nonlinear disturbance observer in the body frame, gain K; tau_d^' = 0 (docs/mathematics.md section 7)",
          [](const json& j, const std::string& path, const ObserverContext& ctx) {
            return std::make_unique<Ndob>(read_params<NdobParams>(j, path), ctx.nominal);
          });
    r.add("ideal", "the true disturbance and its derivative (upper bound)",
          [](const json& j, const std::string& path, const ObserverContext& ctx) {
            no_keys(j, path);
            return std::make_unique<IdealObserver>(ctx.truth);
          });
    r.add("none", "no disturbance compensation (tau_d^ = 0)",
          [](const json& j, const std::string& path, const ObserverContext&) {
            no_keys(j, path);
            return std::make_unique<NoObserver>();
          });
    return r;
  }();
  return reg;
}
}  // namespace

const ObserverRegistry& observer_registry() { return mutable_observer_registry(); }

void register_observer(const std::string& name, const std::string& description, ObserverRegistry::Factory factory,
                 const std::string& origin) {
  mutable_observer_registry().add_external(name, description, std::move(factory), origin);
}

}  // namespace usv
