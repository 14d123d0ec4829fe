// The base of every controller on the virtual law of section 3.1 (smc, nftsm,
// binn_ntsm and its ntsm registration): its parameter section, the nominal
// model it is designed on with the yaw-channel constants of eq. 40-42, the
// guidance it tracks (the scenario's, with the section's own k1, k2, D,
// eq38_cross_gains), and the Controller queries that follow from them. A new
// controller on the same virtual law derives from it and writes its law.
#pragma once

#include <string>
#include <vector>

#include "controllers/controller.hpp"
#include "controllers/virtual_control.hpp"
#include "controllers/yaw_channel.hpp"

namespace usv {

// Params: the controller's parameter section, with a `guidance` member (VirtualLawOverride).
template <class Params>
class VirtualLawController : public Controller {
 public:
  const VirtualLawGains& virtual_law_gains() const override { return law_; }
  std::vector<std::string> guidance_overrides() const override { return p_.guidance.keys(); }
  const Params& params() const { return p_; }

 protected:
  VirtualLawController(const Params& p, const ControllerContext& ctx)
      : p_(p), model_(ctx.nominal), law_(p.guidance.applied_to(ctx.guidance)), yaw_k_(ctx.nominal) {}

  Params p_;
  VesselParams model_;   // the nominal model (ControllerContext::nominal)
  VirtualLawGains law_;  // eq. 8-11, 38 as this controller evaluates them
  YawConstants yaw_k_;   // the model products of eq. 42 and the reciprocals of m11, m22
};

}  // namespace usv
