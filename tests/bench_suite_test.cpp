// The benchmark family (benchmarks/bench_suite.*) covers every registered
// controller (with every derivative mode it accepts) and observer, and the
// timing tables are computed from Google Benchmark's JSON as documented.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "benchmarks/bench_states.hpp"

#ifdef USVBENCH_HAVE_BENCHMARKS
#include "benchmarks/bench_runner.hpp"
#include "benchmarks/bench_suite.hpp"
#endif

namespace usv {
namespace {

TEST(BenchConfigs, EveryControllerModeTimesEveryObserver) {
  const auto cfgs = bench_configs();
  std::set<std::string> seen;
  for (const auto& c : cfgs) seen.insert(c.label());
  EXPECT_EQ(seen.size(), cfgs.size()) << "duplicate configurations";
  std::size_t expected = 0;
  for (const auto& [cname, cd] : controller_registry().list()) {
    std::set<std::string> modes;
    for (const auto& c : cfgs)
      if (c.controller == cname) modes.insert(c.derivatives);
    EXPECT_FALSE(modes.empty()) << cname << " is not benchmarked";
    for (const auto& m : modes)
      for (const auto& [oname, od] : observer_registry().list()) {
        EXPECT_TRUE(seen.count(BenchConfig{cname, m, oname}.label())) << cname << "." << m << "/" << oname;
        ++expected;
      }
  }
  EXPECT_EQ(cfgs.size(), expected);
  // binn_ntsm is timed in all three derivative modes, ntsm only in exact.
  EXPECT_TRUE(seen.count("binn_ntsm.binn/neso"));
  EXPECT_TRUE(seen.count("binn_ntsm.exact/neso"));
  EXPECT_TRUE(seen.count("binn_ntsm.filtered/neso"));
  EXPECT_TRUE(seen.count("ntsm.exact/neso"));
  EXPECT_FALSE(seen.count("ntsm.binn/neso"));
}

TEST(BenchConfigs, ScenarioKeepsPaperGainsWherePluginAcceptsThem) {
  const json base = paper_scenario_json("paper_straight");
  const json j = bench_scenario_json({"ntsm", "exact", "neso"}, base);
  EXPECT_EQ(j["controller"]["type"], "ntsm");
  EXPECT_EQ(j["controller"]["lambda1"], base["controller"]["lambda1"]);
  EXPECT_EQ(j["observer"], base["observer"]);
  const json s = bench_scenario_json({"smc", "-", "leso"}, base);
  EXPECT_EQ(s["controller"], json({{"type", "smc"}}));
  EXPECT_EQ(s["observer"], json({{"type", "leso"}}));
  EXPECT_NO_THROW(build_scenario(s));
}

TEST(BenchStates, RecordsAboutTheRequestedNumberOfFiniteStatesAcrossTheRun) {
  json base = paper_scenario_json("paper_straight");
  base["simulation"]["t_final"] = 10;
  BenchLoop bl(bench_scenario_json({"binn_ntsm", "binn", "neso"}, base));
  const RecordedStates r = record_states(*bl.loop, 200);
  EXPECT_FALSE(r.diverged);
  EXPECT_EQ(r.size(), 200u);
  EXPECT_GT(r.t.front(), 0.0);
  EXPECT_LT(r.t.front(), 0.1);
  EXPECT_GT(r.t.back(), 9.9);
  for (const auto& x : r.x) {
    EXPECT_EQ(x.size(), bl.loop->size());
    EXPECT_TRUE(x.allFinite());
  }
  // The states differ: the benchmark does not time one point.
  EXPECT_NE(r.x.front()[0], r.x.back()[0]);
}

#ifdef USVBENCH_HAVE_BENCHMARKS

TEST(BenchSuite, RegisteredFamilyCoversEveryControllerAndObserver) {
  const auto& infos = bench::register_all();
  std::set<std::string> names;
  for (const auto& i : infos) names.insert(i.name);
  EXPECT_EQ(names.size(), infos.size()) << "duplicate benchmark names";
  const auto cfgs = bench_configs();
  std::size_t per_state = 0;
  for (const auto& i : infos)
    if (i.kind == "control" || i.kind == "derivative" || i.kind == "rk4_step") ++per_state;
  EXPECT_EQ(per_state, 3 * cfgs.size());
  for (const auto& [cname, cd] : controller_registry().list())
    for (const auto& [oname, od] : observer_registry().list()) {
      int found = 0;
      for (const auto& i : infos)
        if (i.controller == cname && i.observer == oname && i.kind == "control") ++found;
      EXPECT_GE(found, 1) << "no control benchmark for " << cname << " x " << oname;
    }
  for (const char* n : {"control/binn_ntsm.binn/neso", "derivative/smc/none", "rk4_step/nftsm/ndob",
                        "run/paper_straight/rk4", "run/paper_straight/dp5", "run/paper_circle/rk4",
                        "run/paper_circle/dp5", "scaling/horizon:10s", "scaling/horizon:40s", "scaling/dt:5e-4",
                        "montecarlo/threads:1", "montecarlo/threads:2"})
    EXPECT_TRUE(names.count(n)) << n;
  // Registering again does not duplicate.
  EXPECT_EQ(&bench::register_all(), &infos);
}

TEST(BenchRunner, TimingRowsTakeMedianMinMaxOverRepetitionsInNs) {
  const std::vector<bench::BenchInfo> infos = {{"control/a/b", "a", "-", "b", "control"},
                                               {"run/x/rk4", "binn_ntsm", "binn", "neso", "run:x:rk4"}};
  std::vector<bench::BenchInfo> infos_mc = infos;
  json j = {{"context", {{"git_commit", "abc"}}},
            {"benchmarks",
             {{{"name", "control/a/b"}, {"run_name", "control/a/b"}, {"run_type", "iteration"},
               {"cpu_time", 300.0}, {"real_time", 900.0}, {"time_unit", "ns"}},
              {{"name", "control/a/b"}, {"run_name", "control/a/b"}, {"run_type", "iteration"},
               {"cpu_time", 100.0}, {"real_time", 900.0}, {"time_unit", "ns"}},
              {{"name", "control/a/b"}, {"run_name", "control/a/b"}, {"run_type", "iteration"},
               {"cpu_time", 200.0}, {"real_time", 900.0}, {"time_unit", "ns"}},
              {{"name", "control/a/b_median"}, {"run_name", "control/a/b"}, {"run_type", "aggregate"},
               {"cpu_time", 1e9}, {"time_unit", "ns"}},
              {{"name", "run/x/rk4"}, {"run_name", "run/x/rk4"}, {"run_type", "iteration"},
               {"cpu_time", 2.5}, {"real_time", 3.0}, {"time_unit", "ms"}, {"steps", 1000.0}},
              {{"name", "montecarlo/threads:2/2/iterations:1/real_time"},
               {"run_name", "montecarlo/threads:2/2/iterations:1/real_time"}, {"run_type", "iteration"},
               {"cpu_time", 1.0}, {"real_time", 8.0}, {"time_unit", "s"}, {"runs_per_second", 8.0}}}}};
  infos_mc.push_back({"montecarlo/threads:2", "sweep", "-", "-", "montecarlo:2threads", true});
  const auto rows = bench::timing_rows(j, infos_mc);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[2].info.kind, "montecarlo:2threads");
  EXPECT_DOUBLE_EQ(rows[2].median_ns, 8e9);  // real time for the multi-threaded one
  EXPECT_DOUBLE_EQ(rows[0].median_ns, 200.0);
  EXPECT_DOUBLE_EQ(rows[0].min_ns, 100.0);
  EXPECT_DOUBLE_EQ(rows[0].max_ns, 300.0);
  EXPECT_EQ(rows[0].repetitions, 3);
  EXPECT_DOUBLE_EQ(rows[1].median_ns, 2.5e6);
  EXPECT_DOUBLE_EQ(rows[1].counters.value("steps", 0.0), 1000.0);
  const std::string csv = bench::timing_csv(rows);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "benchmark,controller,derivatives,observer,kind,median_ns,min_ns,max_ns,repetitions,time");
  EXPECT_NE(csv.find("control/a/b,a,-,b,control,200,100,300,3,cpu"), std::string::npos) << csv;
  const std::string md = bench::timing_md(rows, j["context"]);
  EXPECT_NE(md.find("200 (100–300)"), std::string::npos) << md;
  EXPECT_NE(md.find("0.02 % / 0.002 %"), std::string::npos) << md;
  EXPECT_NE(md.find("run/x/rk4"), std::string::npos) << md;
  EXPECT_NE(md.find("montecarlo/threads:2"), std::string::npos) << md;
}

TEST(BenchRunner, BareNanAndInfinityFromGoogleBenchmarkBecomeNull) {
  const std::string raw = "{\"a\": NaN, \"b\": -Infinity, \"c\": inf, \"d\": 1.5, \"name\": \"NaN_x\"}";
  const json j = json::parse(bench::sanitize_benchmark_json(raw));
  EXPECT_TRUE(j["a"].is_null());
  EXPECT_TRUE(j["b"].is_null());
  EXPECT_TRUE(j["c"].is_null());
  EXPECT_EQ(j["d"], 1.5);
  EXPECT_EQ(j["name"], "NaN_x");
}

#endif

}  // namespace
}  // namespace usv
