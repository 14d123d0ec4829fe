// The base of every controller on the virtual law of section 3.1 (smc, nftsm,
// binn_ntsm and its ntsm registration): its parameter section, the nominal
// model it is designed on with the yaw-channel constants of eq. 40-42, the
// guidance it tracks (the scenario's, with the section's own k1, k2, D,
// eq38_cross_gains), and the Controller queries that follow from them. A new
// controller on the same virtual law derives from it and writes its law.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "controllers/controller.hpp"
#include "controllers/virtual_control.hpp"
#include "controllers/yaw_channel.hpp"

namespace usv {

// The queries of a controller on the virtual law (eq. 8-11, 38).
class VirtualLawQueries {
 public:
  virtual ~VirtualLawQueries() = default;
  // The virtual law the controller tracks: the scenario's guidance, with the
  // keys of guidance_overrides() taken from its own section.
  virtual const VirtualLawGains& virtual_law_gains() const = 0;
  // Keys of the controller section that override the scenario's guidance
  // (k1, k2, D, eq38_cross_gains); empty when it follows the scenario's.
  virtual std::vector<std::string> guidance_overrides() const = 0;
  bool overrides_guidance() const { return !guidance_overrides().empty(); }
};

// The virtual-law queries of c; nullptr for a controller that is not on the virtual law.
inline const VirtualLawQueries* virtual_law_of(const Controller& c) {
  return dynamic_cast<const VirtualLawQueries*>(&c);
}

// Params: the controller's parameter section, with a `guidance` member (VirtualLawOverride).
template <class Params>
class VirtualLawController : public Controller, public VirtualLawQueries {
 public:
  const VirtualLawGains& virtual_law_gains() const override { return law_; }
  std::vector<std::string> guidance_overrides() const override { return p_.guidance.keys(); }
  // The virtual law's channels (VirtualLawChannel), then own_channels().
  std::vector<std::string> diagnostic_channels() const override {
    std::vector<std::string> c(kVirtualLawChannelNames, kVirtualLawChannelNames + kVirtualLawChannels);
    for (auto& n : own_channels()) c.push_back(std::move(n));
    return c;
  }
  // The sliding surfaces diverge first when a gain makes the law overflow.
  std::vector<std::string> divergence_quantities() const override { return {"s1", "s2"}; }
  const Params& params() const { return p_; }

 protected:
  // The controller's own channels, written from diag[kVirtualLawChannels] on.
  virtual std::vector<std::string> own_channels() const { return {}; }
  VirtualLawController(const Params& p, const ControllerContext& ctx)
      : p_(p), model_(ctx.nominal), law_(p.guidance.applied_to(ctx.guidance)), yaw_k_(ctx.nominal) {}

  Params p_;
  VesselParams model_;   // the nominal model (ControllerContext::nominal)
  VirtualLawGains law_;  // eq. 8-11, 38 as this controller evaluates them
  YawConstants yaw_k_;   // the model products of eq. 42 and the reciprocals of m11, m22
};

}  // namespace usv
