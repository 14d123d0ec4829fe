// `usvbench reproduce` on a shortened horizon: every run, the summary, the
// claims table, the figures and both reports are produced from the runs; the
// claims' verdicts follow the numbers (nothing hard-coded).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "analysis/claims.hpp"
#include "experiments/reproduce/claim_robustness.hpp"
#include "experiments/reproduce/reproduce.hpp"
#include "experiments/sim/scenario.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;

using test::slurp;

TEST(Reproduce, ShortHorizonWritesRunsSummaryClaimsFiguresAndReports) {
  const std::string dir = (fs::temp_directory_path() / ("usvbench_reproduce_" + std::to_string(::getpid()))).string();
  fs::remove_all(dir);
  ReproduceOptions o;
  o.out = dir;
  o.t_final = 3.0;
  o.threads = 2;
  reproduce(o);
  const auto plan = reproduction_plan(o);
  EXPECT_EQ(plan.size(), 28u);
  for (const auto& r : plan) {
    const std::string run = dir + "/runs/" + r.scenario + "/" + r.config;
    EXPECT_TRUE(fs::exists(run + "/trajectory.csv")) << run;
    const json m = load_json_file(run + "/metrics.json");
    if (m["diverged"].get<bool>()) {
      // The last finite state lies at most one step (dt of that run) before the divergence.
      const double dt = load_json_file(run + "/scenario.json")["simulation"]["dt"].get<double>();
      const double t_div = m["diverged_time"].get<double>(), t_end = m["t_end"].get<double>();
      EXPECT_LE(t_end, t_div) << run;
      EXPECT_LE(t_div - t_end, dt * (1 + 1e-9)) << run;
      EXPECT_LT(t_div, 3.0) << run;
    } else {
      EXPECT_DOUBLE_EQ(m["t_end"].get<double>(), 3.0) << run;
    }
  }
  const std::string summary = slurp(dir + "/summary.csv");
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), 29);
  const json claims = load_json_file(dir + "/claims.json");
  // C1-C9 from the runs; C10 (a timing of this machine) is `usvbench bench`'s, not the reproduction's.
  ASSERT_EQ(claims.size(), 9u);
  EXPECT_EQ(claims[8]["id"], "C9");
  for (const auto& c : claims) EXPECT_FALSE(c["numbers"].get<std::string>().empty()) << c["id"];
  // C1's verdict from the written runs, by its definition: binn_ntsm settles (into the band)
  // strictly earlier than smc; a run that never settles or diverged counts as never.
  auto settles = [&](const std::string& key) {
    const json mj = load_json_file(dir + "/runs/" + key + "/metrics.json");
    const bool ok = !mj["diverged"].get<bool>() && mj["settling_time"].is_number();
    return ok ? mj["settling_time"].get<double>() : 1e300;
  };
  int wins = 0;
  for (const char* sc : {"straight", "circle"}) {
    const double a = settles(std::string(sc) + "/binn_ntsm"), b = settles(std::string(sc) + "/smc");
    wins += a < 1e300 && a < b;
  }
  EXPECT_EQ(claims[0]["id"], "C1");
  EXPECT_EQ(claims[0]["verdict"], wins == 2 ? "holds" : wins == 1 ? "partly" : "does not hold");
  // The claims on tau carry an integrator-robustness verdict, the others none.
  for (const auto& c : claims) {
    const std::string id = c["id"];
    EXPECT_EQ(c["robustness"].is_string(), id == "C4" || id == "C5" || id == "C6") << id;
  }
  // The claims table quotes the runs' own numbers: C9 quotes the final e_p of straight/binn_ntsm.
  const json m = load_json_file(dir + "/runs/straight/binn_ntsm/metrics.json");
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", m["final_ep"].get<double>());
  EXPECT_NE(claims[8]["numbers"].get<std::string>().find(buf), std::string::npos) << claims[8]["numbers"];
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(dir + "/figures")) pngs += e.path().extension() == ".png";
  EXPECT_GE(pngs, 7);
  const std::string md = slurp(dir + "/report.md"), html = slurp(dir + "/report.html");
  EXPECT_NE(md.find("| C1 |"), std::string::npos);
  // The plan overrides no virtual law, and the report says so.
  EXPECT_NE(md.find("no controller overrides it"), std::string::npos);
  EXPECT_NE(md.find("figures/fig3_straight_tracking.png"), std::string::npos);
  EXPECT_NE(html.find("<table>"), std::string::npos);
  EXPECT_NE(html.find("<img src=\"figures/fig6_circle_tracking.png\""), std::string::npos);
  EXPECT_NE(md.find("shortened horizon"), std::string::npos);
  EXPECT_NE(md.find("`usvbench bench` evaluates it"), std::string::npos);

  // claims.json depends on the scenarios alone: the same bytes with another thread count.
  const std::string again = dir + "_1thread";
  fs::remove_all(again);
  o.out = again;
  o.threads = 1;
  o.figures = false;
  reproduce(o);
  EXPECT_EQ(slurp(again + "/claims.json"), slurp(dir + "/claims.json"));
  fs::remove_all(again);
}

RunMetrics metrics_with(double settling, double rms, double chat_u, double chat_r) {
  RunMetrics m;
  m[Metric::settling_time] = settling;
  m[Metric::rms_ep_steady] = rms;
  m[Metric::chattering_tau_u] = chat_u;
  m[Metric::chattering_tau_r] = chat_r;
  return m;
}

TEST(Claims, VerdictsFollowTheNumbers) {
  RunMetricsMap runs;
  runs["straight/binn_ntsm"] = metrics_with(10, 0.1, 1, 1);
  runs["straight/smc"] = metrics_with(20, 0.2, 5, 5);
  runs["circle/binn_ntsm"] = metrics_with(30, 0.5, 1, 9);
  runs["circle/smc"] = metrics_with(25, 0.6, 5, 5);
  auto claims = evaluate_claims(runs);
  auto verdict = [&](const char* id) {
    for (const auto& c : claims)
      if (c.id == id) return c.verdict;
    return std::string("missing");
  };
  EXPECT_EQ(verdict("C1"), "partly");        // faster on straight, slower on circle
  EXPECT_EQ(verdict("C2"), "holds");         // more accurate on both
  EXPECT_EQ(verdict("C6"), "partly");        // tau_r chatters more on the circle
  EXPECT_EQ(verdict("C4"), "not testable");  // no limited runs given
  runs["circle/binn_ntsm"][Metric::settling_time] = std::nan("");  // never settles
  runs["straight/binn_ntsm"].diverged = true;
  claims = evaluate_claims(runs);
  EXPECT_EQ(verdict("C1"), "does not hold");
}

TEST(ClaimRobustness, AVerdictThatFlipsUnderAnotherIntegratorIsNotRobust) {
  // Two scenarios, binn_ntsm vs smc chattering (C6): binn_ntsm is smoother in the
  // base runs; in the dt/2 variant its tau_r chatters more on the circle.
  std::vector<ReproductionRun> plan;
  for (const char* sc : {"straight", "circle"})
    for (const char* c : {"binn_ntsm", "smc"}) plan.push_back({sc, c, test::paper_scenario("paper_straight")});
  for (auto& r : plan) r.spec["controller"] = json{{"type", r.config}};
  RunMetricsMap base;
  base["straight/binn_ntsm"] = metrics_with(10, 0.1, 1, 1);
  base["straight/smc"] = metrics_with(20, 0.2, 5, 5);
  base["circle/binn_ntsm"] = metrics_with(30, 0.5, 1, 1);
  base["circle/smc"] = metrics_with(25, 0.6, 5, 5);
  auto claims = evaluate_claims(base);
  const auto variants = robustness_plan(plan);
  ASSERT_EQ(variants.size(), 8u);  // 4 runs x 2 integrators
  std::vector<RunMetrics> vm(variants.size());
  for (std::size_t k = 0; k < variants.size(); ++k) {
    const auto& r = plan[variants[k].plan_index];
    vm[k] = base[r.scenario + "/" + r.config];
    if (variants[k].variant == 0 && r.scenario == "circle" && r.config == "binn_ntsm")
      vm[k][Metric::chattering_tau_r] = 9;  // now worse than smc's 5
  }
  // DP5 is not run for sign-switching smc.
  for (const auto& v : variants)
    EXPECT_EQ(v.skipped.empty(), !(v.variant == 1 && plan[v.plan_index].config == "smc"));
  assess_robustness(claims, plan, base, variants, vm);
  for (const auto& c : claims) {
    if (c.id == "C6") {
      EXPECT_EQ(c.verdict, "holds");
      EXPECT_EQ(c.robustness.rfind("NOT ROBUST", 0), 0u) << c.robustness;
      EXPECT_NE(c.robustness.find("RK4 dt/2: partly"), std::string::npos) << c.robustness;
    }
    if (c.id == "C1") {
      EXPECT_TRUE(c.robustness.empty());
    }
  }
  // Without the flip, C6 is robust under dt/2.
  vm.assign(variants.size(), RunMetrics());
  for (std::size_t k = 0; k < variants.size(); ++k) {
    const auto& r = plan[variants[k].plan_index];
    vm[k] = base[r.scenario + "/" + r.config];
  }
  claims = evaluate_claims(base);
  assess_robustness(claims, plan, base, variants, vm);
  for (const auto& c : claims) {
    if (c.id == "C6") {
      EXPECT_EQ(c.robustness.rfind("robust: RK4 dt/2: holds", 0), 0u) << c.robustness;
    }
  }
}

}  // namespace
}  // namespace usv
