#include "analysis/claims.hpp"
#include "analysis/numbers.hpp"

#include <cmath>
#include <limits>

#include "analysis/report.hpp"

namespace usv {

namespace {

const char* kPrimary[] = {"straight", "circle"};
const char* kChannel[] = {"u", "v", "r"};
const Metric kDistError[] = {Metric::dist_rms_error_u, Metric::dist_rms_error_v, Metric::dist_rms_error_r};
const Metric kDistRms[] = {Metric::dist_rms_u, Metric::dist_rms_v, Metric::dist_rms_r};

const RunMetrics* find_run(const RunMetricsMap& runs, const std::string& key) {
  auto it = runs.find(key);
  return it == runs.end() ? nullptr : &it->second;
}

// A metric; a diverged run or a missing value (never settled) reads as +inf.
double metric(const RunMetrics& m, Metric id) {
  if (m.diverged || !m.has(id)) return kInf;
  return m[id];
}

std::string unit_of(Metric id) {
  const std::string u = metric_def(id).unit;
  return u == "1" ? "" : " " + u;
}

std::string show(double v, Metric id) {
  if (!std::isfinite(v)) return "never/diverged";
  return fmt(v) + unit_of(id);
}

// 1 holds, 0 does not, -1 not testable (run missing).
std::string combine(const std::vector<int>& outcomes) {
  int yes = 0, no = 0;
  for (int o : outcomes) {
    if (o == 1) ++yes;
    if (o == 0) ++no;
  }
  if (yes == 0 && no == 0) return "not testable";
  if (no == 0) return "holds";
  if (yes == 0) return "does not hold";
  return "partly";
}

// "config a has a smaller `path` than config b" on each scenario; appends one
// outcome per scenario and the numbers behind it.
void compare(const RunMetricsMap& runs, const std::vector<std::string>& scenarios, const std::string& a,
             const std::string& b, Metric id, std::vector<int>& out,
             std::string& numbers) {
  for (const auto& sc : scenarios) {
    const RunMetrics* ma = find_run(runs, sc + "/" + a);
    const RunMetrics* mb = find_run(runs, sc + "/" + b);
    if (!ma || !mb) {
      out.push_back(-1);
      continue;
    }
    const double va = metric(*ma, id), vb = metric(*mb, id);
    // Neither achieving it (both never settle) does not show the claim.
    out.push_back(std::isfinite(va) && va < vb ? 1 : 0);
    numbers += std::string(numbers.empty() ? "" : "; ") + sc + " " + metric_name(id) + ": " + a + " " +
               show(va, id) + " vs " + b + " " + show(vb, id);
  }
}

ClaimResult comparison(const RunMetricsMap& runs, std::string id, std::string claim, std::string measurement,
                       const std::vector<std::string>& scenarios, const std::string& a, const std::string& b,
                       const std::vector<Metric>& metrics) {
  ClaimResult c{std::move(id), std::move(claim), std::move(measurement), "", "", ""};
  std::vector<int> out;
  for (Metric id : metrics) compare(runs, scenarios, a, b, id, out, c.numbers);
  c.verdict = combine(out);
  return c;
}

}  // namespace

std::vector<ClaimResult> evaluate_claims(const RunMetricsMap& runs) {
  std::vector<ClaimResult> out;
  const std::vector<std::string> primary(std::begin(kPrimary), std::end(kPrimary));
  out.push_back(comparison(runs, "C1", "Tracks faster than the original SMC (sec. 4.1, Fig. 3a/4; sec. 4.2, Fig. 7)",
                           "settling time of e_p into the 1 m band (smaller is faster)", primary, "binn_ntsm", "smc",
                           {Metric::settling_time}));
  out.push_back(comparison(runs, "C2", "Higher tracking accuracy than SMC (abstract, conclusion 3)",
                           "RMS of e_p over the last 25 % of the run", primary, "binn_ntsm", "smc",
                           {Metric::rms_ep_steady}));
  out.push_back(comparison(runs, "C3", "Velocity errors converge to zero faster than SMC (Fig. 3c, 4b, 7b)",
                           "settling time of |(ue, ve)| into the 0.1 m/s band", primary, "binn_ntsm", "smc",
                           {Metric::settling_time_velocity}));
  out.push_back(comparison(runs, "C4", "Suppresses input saturation compared with ref. [45] (sec. 4.1, Fig. 3d)",
                           "fraction of time the command exceeds the actuator limits (limited scenarios; nftsm is "
                           "our reconstruction of [45])",
                           {"straight_limited", "circle_limited"}, "binn_ntsm", "nftsm",
                           {Metric::saturated_fraction}));
  out.push_back(comparison(runs, "C5", "The BINN reduces the input values of the initial state (abstract)",
                           "peak |tau_u| and peak |tau_r|: BINN derivatives vs exact derivatives (ntsm ablation)",
                           primary, "binn_ntsm", "ntsm", {Metric::peak_tau_u, Metric::peak_tau_r}));
  out.push_back(comparison(runs, "C6", "Smooth inputs, chattering effectively solved by sat() (sec. 4.1, Fig. 3d)",
                           "chattering index (total variation per second) of tau_u and tau_r vs SMC with sign()",
                           primary, "binn_ntsm", "smc", {Metric::chattering_tau_u, Metric::chattering_tau_r}));
  {
    // Normalised RMS estimation error per channel; "accurate" = below 20 % of the disturbance's RMS.
    ClaimResult c{"C7", "NESO estimates the disturbances accurately and quickly (Fig. 5, 8)",
                  "RMS(tau_d^ - tau_d) / RMS(tau_d) per channel, binn_ntsm + neso; accurate if < 0.2", "", "", ""};
    std::vector<int> o;
    for (const auto& sc : primary) {
      const RunMetrics* m = find_run(runs, sc + "/binn_ntsm");
      if (!m) continue;
      std::string nums;
      for (int i = 0; i < 3; ++i) {
        const char* ch = kChannel[i];
        const double e = metric(*m, kDistError[i]);
        const double d = metric(*m, kDistRms[i]);
        const double n = d > 0 ? e / d : kInf;
        o.push_back(n < 0.2 ? 1 : 0);
        nums += std::string(nums.empty() ? "" : ", ") + ch + " " + fmt(n, 3);
      }
      c.numbers += (c.numbers.empty() ? "" : "; ") + sc + ": " + nums;
    }
    c.verdict = combine(o);
    out.push_back(c);
  }
  {
    ClaimResult c{"C8", "NESO is faster than the NDOB, which lags (sec. 4.1, Fig. 5c)",
                  "RMS disturbance-estimate error per channel, neso vs ndob (same controller)", "", "", ""};
    std::vector<int> o;
    for (const auto& sc : primary) {
      const RunMetrics* a = find_run(runs, sc + "/binn_ntsm");
      const RunMetrics* b = find_run(runs, sc + "/binn_ntsm-ndob");
      if (!a || !b) continue;
      std::string nums;
      for (int i = 0; i < 3; ++i) {
        const char* ch = kChannel[i];
        const double ea = metric(*a, kDistError[i]);
        const double eb = metric(*b, kDistError[i]);
        o.push_back(ea < eb ? 1 : 0);
        nums += std::string(nums.empty() ? "" : ", ") + ch + " " + fmt(ea, 3) + " vs " + fmt(eb, 3);
      }
      c.numbers += (c.numbers.empty() ? "" : "; ") + sc + ": " + nums;
    }
    c.verdict = combine(o);
    out.push_back(c);
  }
  {
    ClaimResult c{"C9", "Position and velocity errors converge (to a bound) in finite time (sec. 3.4, conclusion 3)",
                  "binn_ntsm + neso: final e_p below the 1 m band and final |(ue, ve)| below 0.1 m/s, no divergence",
                  "", "", ""};
    std::vector<int> o;
    for (const auto& sc : primary) {
      const RunMetrics* m = find_run(runs, sc + "/binn_ntsm");
      if (!m) continue;
      // Settled (into the band to the end) implies the final e_p lies in the band.
      const double ts = metric(*m, Metric::settling_time);
      const double ep = metric(*m, Metric::final_ep);
      const double tv = metric(*m, Metric::settling_time_velocity);
      o.push_back(std::isfinite(ts) && std::isfinite(tv) ? 1 : 0);
      c.numbers += (c.numbers.empty() ? "" : "; ") + sc + ": final e_p " + show(ep, Metric::final_ep) +
                   ", velocity settled " + (std::isfinite(tv) ? "at " + fmt(tv) + " s" : "never");
    }
    c.verdict = combine(o);
    out.push_back(c);
  }
  return out;
}

json claims_json(const std::vector<ClaimResult>& claims) {
  json a = json::array();
  for (const auto& c : claims)
    a.push_back({{"id", c.id}, {"claim", c.claim}, {"measurement", c.measurement}, {"verdict", c.verdict},
                 {"numbers", c.numbers}, {"robustness", c.robustness.empty() ? json(nullptr) : json(c.robustness)}});
  return a;
}

}  // namespace usv
