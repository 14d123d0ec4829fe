// The guidance: the gains of the virtual control law (section 3.1, eq. 8-11)
// and the eq. 38 option. A scenario holds one (section `guidance`), and every
// controller tracks it, so that a comparison isolates the sliding-mode design.
// A controller section may still name some of these keys: an explicit
// per-controller override, which the controller reports (Controller::
// guidance_overrides) and its resolved section keeps; without one the resolved
// controller section holds none of them.
#pragma once

#include <string>
#include <vector>

#include "core/params.hpp"

namespace usv {

struct VirtualLawParams {
  double k1 = 1.3, k2 = 1.3;  // eq. 11, section 4.1
  double D = 5.0;             // Lambda = sqrt(xe^2 + ye^2 + D), section 4.1
  // Which gain multiplies the cross terms of eq. 38: "corrected" (default) or
  // "paper" (as printed; see controllers/virtual_control.hpp).
  std::string eq38_cross_gains = "corrected";

  template <class Self, class V>
  static void visit(Self& self, V& v) {
    v("k1", self.k1); v("k2", self.k2); v("D", self.D);
    v("eq38_cross_gains", self.eq38_cross_gains);
  }
  void validate(const std::string& path) const;
};

// The keys of VirtualLawParams a controller section gives explicitly.
struct VirtualLawOverride {
  OptionalKey<double> k1, k2, D;
  OptionalKey<std::string> eq38_cross_gains;

  template <class Self, class V>
  static void visit(Self& self, V& v) {
    v("k1", self.k1); v("k2", self.k2); v("D", self.D);
    v("eq38_cross_gains", self.eq38_cross_gains);
  }
  // Each given key obeys the rule of the `guidance` section; errors name path.key.
  void validate(const std::string& path) const;
  std::vector<std::string> keys() const;  // the given keys (empty: no override)
  VirtualLawParams applied_to(const VirtualLawParams& scenario) const;
};

}  // namespace usv
