// The sea-state tasks scenarios/figure8.json and scenarios/waypoints.json: the
// files have the sea on (limits, rate limits, current, noise), binn_ntsm with
// the shipped gains tracks both below 1 m (the claim itself is the expected
// value: settled into the 1 m band and a steady RMS e_p below 1 m), on the
// shipped seed by a fresh run and on seeds 0-4 in the shipped result file
// docs/sea_tasks/results.json, and the tables of docs/scenario.md quote that
// file.
#include <cstdio>
#include <regex>
#include <sstream>

#include "cli_fixture.hpp"

namespace usv::clitest {
namespace {

constexpr double kClaim = 1.0;  // m: "tracks to below 1 m"

json shipped_results() { return load_json_file(test::source_path("docs/sea_tasks/results.json")); }

std::string fixed2(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

void expect_claim(const json& m, const std::string& what) {
  EXPECT_FALSE(m["diverged"].get<bool>()) << what << m.dump();
  ASSERT_TRUE(m["settling_time"].is_number()) << what << ": never settled into the band " << m.dump();
  ASSERT_TRUE(m["rms_ep_steady"].is_number()) << what << m.dump();
  EXPECT_LT(m["rms_ep_steady"].get<double>(), kClaim) << what << m.dump();
}

TEST_F(CliTest, TheSeaTasksHaveTheSeaOn) {
  for (const char* name : {"figure8", "waypoints"}) {
    const json s = test::paper_scenario(name);
    EXPECT_EQ(s["vessel"]["tau_u_max"].get<double>(), 3e5) << name;
    EXPECT_EQ(s["vessel"]["tau_r_max"].get<double>(), 2e6) << name;
    EXPECT_GT(s["vessel"]["tau_u_rate_max"].get<double>(), 0) << name;
    EXPECT_GT(s["vessel"]["tau_r_rate_max"].get<double>(), 0) << name;
    EXPECT_GT(s["vessel"]["actuator_time_constant"].get<double>(), 0) << name;
    EXPECT_GE(s["current"]["speed"].get<double>(), 0.2) << name;
    for (const char* k : {"position_std", "heading_std", "velocity_std", "rate_std"})
      EXPECT_GT(s["sensors"][k].get<double>(), 0) << name << " " << k;
    EXPECT_EQ(s["controller"]["type"], "binn_ntsm") << name;
    EXPECT_EQ(s["observer"]["type"], "neso") << name;
  }
}

// A fresh run of each shipped file (its own seed, the full horizon).
TEST_F(CliTest, BinnNtsmTracksTheSeaTasksBelowOneMetre) {
  for (const char* name : {"figure8", "waypoints"}) {
    fs::path out;
    const CliResult r = simulate(paper(name), {}, out);
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.err;
    const json m = json::parse(read_text(out / "metrics.json"));
    EXPECT_EQ(m["settling_band"].get<double>(), kClaim) << name;
    expect_claim(m, name);
  }
}

TEST(SeaTasks, TheShippedResultsHoldTheClaimOnEverySeed) {
  const json r = shipped_results();
  ASSERT_EQ(r["seeds"], json::parse("[0, 1, 2, 3, 4]"));
  for (const char* task : {"figure8", "waypoints"}) {
    const json& runs = r["tasks"][task]["binn_ntsm"];
    ASSERT_EQ(runs.size(), 5u) << task;
    for (size_t i = 0; i < runs.size(); ++i) expect_claim(runs[i], std::string(task) + " seed " + std::to_string(i));
    for (const char* c : {"smc", "nftsm", "ntsm"}) EXPECT_EQ(r["tasks"][task][c].size(), 5u) << task << " " << c;
  }
}

// The rows "| task | controller | min–max | settled |" of docs/scenario.md:
// min and max of rms_ep_steady over the seeds (2 decimals) and the number of
// seeds that settled into the 1 m band; "| ablation | label | rms |" rows
// likewise for the figure8 ablation.
TEST(SeaTasks, TheDocsQuoteTheShippedResults) {
  const json r = shipped_results();
  std::istringstream in(test::slurp(test::source_path("docs/scenario.md")));
  static const std::regex row(R"(^\| (figure8|waypoints) \| (binn_ntsm|smc|nftsm|ntsm)[^|]* \| ([0-9.]+)-([0-9.]+) \| ([0-9]) \|$)");
  static const std::regex abl(R"(^\| figure8, seed 0 \| ([^|]+) \| ([0-9.]+) \|$)");
  std::string line;
  int rows = 0, ablations = 0;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, row)) {
      const json& runs = r["tasks"][m[1].str()][m[2].str()];
      double lo = 1e300, hi = 0;
      int settled = 0;
      for (const auto& x : runs) {
        const double v = x["rms_ep_steady"].is_number() ? x["rms_ep_steady"].get<double>() : 1e300;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
        settled += x["settling_time"].is_number() ? 1 : 0;
      }
      EXPECT_EQ(m[3].str(), fixed2(lo)) << line;
      EXPECT_EQ(m[4].str(), fixed2(hi)) << line;
      EXPECT_EQ(std::stoi(m[5].str()), settled) << line;
      ++rows;
    } else if (std::regex_match(line, m, abl)) {
      bool found = false;
      for (const auto& a : r["ablation_figure8_seed0"]) {
        if (a["label"].get<std::string>() != m[1].str()) continue;
        found = true;
        EXPECT_EQ(m[2].str(), fixed2(a["metrics"]["rms_ep_steady"].get<double>())) << line;
      }
      EXPECT_TRUE(found) << line;
      ++ablations;
    }
  }
  EXPECT_EQ(rows, 8) << "docs/scenario.md: one row per task and controller";
  EXPECT_EQ(ablations, 7) << "docs/scenario.md: the figure8 ablation rows";
}

}  // namespace
}  // namespace usv::clitest
