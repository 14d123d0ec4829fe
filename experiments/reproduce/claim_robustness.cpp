#include "experiments/reproduce/claim_robustness.hpp"

#include <map>
#include <set>

#include "analysis/report.hpp"
#include "experiments/sim/scenario.hpp"

namespace usv {

const std::vector<std::string>& robustness_claim_ids() {
  static const std::vector<std::string> ids = {"C4", "C5", "C6"};
  return ids;
}

std::vector<IntegratorVariant> robustness_variants(double dt) {
  return {{"RK4 dt/2", {"simulation.dt=" + format_number(dt / 2)}},
          {"DP5 rtol = atol = 1e-6", {"simulation.integrator=\"dp5\"", "simulation.rtol=1e-6", "simulation.atol=1e-6"}}};
}

namespace {

bool is_sign_smc(const json& spec) {
  const json& c = spec["controller"];
  return c.value("type", std::string()) == "smc" && c.value("switching", std::string("sign")) == "sign";
}

std::string key_of(const ReproductionRun& r) { return r.scenario + "/" + r.config; }

}  // namespace

std::vector<VariantRun> robustness_plan(const std::vector<ReproductionRun>& plan) {
  static const std::set<std::string> scenarios = {"straight", "circle", "straight_limited", "circle_limited"};
  static const std::set<std::string> configs = {"binn_ntsm", "smc", "nftsm", "ntsm"};
  std::vector<VariantRun> out;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    if (!scenarios.count(plan[i].scenario) || !configs.count(plan[i].config)) continue;
    const double dt = plan[i].spec["simulation"].value("dt", 1e-3);
    const auto variants = robustness_variants(dt);
    for (std::size_t v = 0; v < variants.size(); ++v) {
      VariantRun r;
      r.plan_index = i;
      r.variant = v;
      r.spec = plan[i].spec;
      apply_overrides(r.spec, variants[v].overrides);
      if (v == 1 && is_sign_smc(r.spec))
        r.skipped = "smc with sign switching has a discontinuous right-hand side (DP5's step size collapses)";
      out.push_back(std::move(r));
    }
  }
  return out;
}

void assess_robustness(std::vector<ClaimResult>& claims, const std::vector<ReproductionRun>& plan,
                       const RunMetricsMap& base, const std::vector<VariantRun>& variants,
                       const std::vector<RunMetrics>& variant_metrics) {
  const auto names = robustness_variants(1e-3);
  // One metrics map per variant: the base runs with the re-computed ones in place.
  std::vector<RunMetricsMap> maps(names.size(), base);
  std::vector<std::set<std::string>> skipped(names.size());
  for (std::size_t k = 0; k < variants.size(); ++k) {
    const std::string key = key_of(plan[variants[k].plan_index]);
    if (!variants[k].skipped.empty()) {
      skipped[variants[k].variant].insert(key);
      maps[variants[k].variant].erase(key);  // the claims on this run are then "not testable" in that variant
    } else {
      maps[variants[k].variant][key] = variant_metrics[k];
    }
  }
  std::vector<std::vector<ClaimResult>> redone;
  for (const auto& m : maps) redone.push_back(evaluate_claims(m));
  for (auto& c : claims) {
    bool checked = false;
    for (const auto& id : robustness_claim_ids()) checked = checked || id == c.id;
    if (!checked) continue;
    bool robust = true;
    std::string detail;
    for (std::size_t v = 0; v < names.size(); ++v) {
      for (const auto& r : redone[v]) {
        if (r.id != c.id) continue;
        std::string line = names[v].name + ": " + r.verdict;
        if (r.verdict == "not testable" && !skipped[v].empty()) {
          line += " (not re-run: " + *skipped[v].begin() + " and others with sign switching)";
        } else if (r.verdict != c.verdict) {
          robust = false;
          line += " (" + r.numbers + ")";
        }
        detail += (detail.empty() ? "" : "; ") + line;
      }
    }
    c.robustness = (robust ? "robust: " : "NOT ROBUST: ") + detail;
  }
}

}  // namespace usv
