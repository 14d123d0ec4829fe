#include "controllers/binn_ntsm.hpp"
#include "controllers/nftsm.hpp"
#include "controllers/smc.hpp"

namespace usv {

namespace {
// "ntsm" = binn_ntsm with derivatives "exact" (the ablation without BINN, docs/mathematics.md
// section 6): same keys as binn_ntsm; `derivatives` defaults to "exact" and any
// other value is rejected (its resolved JSON carries "derivatives": "exact", so
// it round-trips). The BINN keys (A1 ... D2, binn_init) and T_f are accepted
// but have no effect on the control in exact mode.
std::unique_ptr<Controller> make_ntsm(const json& j, const std::string& path, const ControllerContext& ctx) {
  if (!j.is_object()) throw InputError(path + ": must be a JSON object");
  json k = j;
  if (auto it = k.find("derivatives"); it == k.end()) {
    k["derivatives"] = "exact";
  } else if (it->is_string() && it->get<std::string>() != "exact") {
    fail_key(path, "derivatives",
             "must be \"exact\" for ntsm, the proposed law without BINN (got \"" + it->get<std::string>() +
                 "\"; use type binn_ntsm for \"binn\" or \"filtered\")");
  }
  auto p = read_params<BinnNtsmParams>(k, path);
  return std::make_unique<BinnNtsm>(p, ctx, "ntsm");
}
}  // namespace

namespace {
// The family's one registry: the built-in types on first use, then those registered from outside.
ControllerRegistry& mutable_controller_registry() {
  static ControllerRegistry reg = [] {
    ControllerRegistry r("controller");
    r.add("binn_ntsm", "proposed BINN-NTSM controller (eq. 27-43); derivatives binn|exact|filtered",
          [](const json& j, const std::string& path, const ControllerContext& ctx) {
            auto p = read_params<BinnNtsmParams>(j, path);
            return std::make_unique<BinnNtsm>(p, ctx);
          });
    r.add("ntsm", "proposed NTSM law without BINN: binn_ntsm with exact derivatives (ablation)", make_ntsm);
    r.add("smc", "original SMC baseline: linear surfaces, sign|sat switching, exact derivatives",
          [](const json& j, const std::string& path, const ControllerContext& ctx) {
            return std::make_unique<Smc>(read_params<SmcParams>(j, path), ctx);
          });
    r.add("nftsm", "non-singular fast terminal SMC, reconstructed after ref. [45] (equations not available)",
          [](const json& j, const std::string& path, const ControllerContext& ctx) {
            return std::make_unique<Nftsm>(read_params<NftsmParams>(j, path), ctx);
          });
    return r;
  }();
  return reg;
}
}  // namespace

const ControllerRegistry& controller_registry() { return mutable_controller_registry(); }

void register_controller(const std::string& name, const std::string& description, ControllerRegistry::Factory factory,
                 const std::string& origin) {
  if (name == kReservedControllerType)
    throw InputError("controller type \"" + name + "\" (from " + origin +
                     "): the name is reserved for controllers written in Python (docs/python.md)");
  mutable_controller_registry().add_external(name, description, std::move(factory), origin);
}

bool unregister_controller(const std::string& name) { return mutable_controller_registry().remove_external(name); }

}  // namespace usv
