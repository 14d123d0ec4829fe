// `usvbench reproduce` on a shortened horizon: every run, the summary, the
// claims table, the figures and both reports are produced from the runs; the
// claims' verdicts follow the numbers (nothing hard-coded).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "analysis/claims.hpp"
#include "experiments/reproduce.hpp"
#include "experiments/scenario.hpp"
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
    EXPECT_DOUBLE_EQ(m["t_end"].get<double>(), m["diverged"].get<bool>() ? m["t_end"].get<double>() : 3.0);
  }
  const std::string summary = slurp(dir + "/summary.csv");
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), 29);
  const json claims = load_json_file(dir + "/claims.json");
  ASSERT_EQ(claims.size(), 9u);
  for (const auto& c : claims) {
    const std::string v = c["verdict"];
    EXPECT_TRUE(v == "holds" || v == "partly" || v == "does not hold" || v == "not testable") << v;
    EXPECT_FALSE(c["numbers"].get<std::string>().empty()) << c["id"];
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
  EXPECT_NE(md.find("figures/fig3_straight_tracking.png"), std::string::npos);
  EXPECT_NE(html.find("<table>"), std::string::npos);
  EXPECT_NE(html.find("<img src=\"figures/fig6_circle_tracking.png\""), std::string::npos);
  EXPECT_NE(md.find("shortened horizon"), std::string::npos);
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

}  // namespace
}  // namespace usv
