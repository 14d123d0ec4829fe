#include "controllers/guidance.hpp"

namespace usv {

void VirtualLawParams::validate(const std::string& path) const {
  require_positive(path, "k1", k1);
  require_positive(path, "k2", k2);
  require_positive(path, "D", D);
  require_one_of(path, "eq38_cross_gains", eq38_cross_gains, {"corrected", "paper"});
}

void VirtualLawOverride::validate(const std::string& path) const {
  // The defaults are valid, so any error comes from a given key.
  applied_to(VirtualLawParams{}).validate(path);
}

std::vector<std::string> VirtualLawOverride::keys() const {
  std::vector<std::string> out;
  if (k1) out.emplace_back("k1");
  if (k2) out.emplace_back("k2");
  if (D) out.emplace_back("D");
  if (eq38_cross_gains) out.emplace_back("eq38_cross_gains");
  return out;
}

VirtualLawParams VirtualLawOverride::applied_to(const VirtualLawParams& scenario) const {
  VirtualLawParams p = scenario;
  if (k1) p.k1 = *k1;
  if (k2) p.k2 = *k2;
  if (D) p.D = *D;
  if (eq38_cross_gains) p.eq38_cross_gains = *eq38_cross_gains;
  return p;
}

}  // namespace usv
