// `usvbench compare` end to end (the real binary): a tiny comparison (binn_ntsm
// and smc, 2 training draws, budget 8, 4 s horizon) writes every output; the
// held-out evaluation gives every controller the same draws (seeds and drawn
// values of runs.csv); the held-out metrics are the tune's test draws at the
// tuned gains; bad compare files exit 2 naming the key and write nothing; under
// usvbench-mpi (2 ranks) the outputs equal one process's.
#include "test_paths.hpp"
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "analysis/metric_schema.hpp"
#include "core/params.hpp"
#include "temp_dir_test.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;
using test::quote;
using test::lines;
using test::fields;
using test::without_wall;

class CompareTest : public test::TempDirTest {
 protected:
  int run(const std::vector<std::string>& args, int ranks = 0) {
    std::string launcher, binary = USVBENCH_BINARY;
#ifdef USVBENCH_HAVE_MPI
    if (ranks > 0) {
      launcher = quote(USVBENCH_MPIRUN) + " --allow-run-as-root --oversubscribe -n " + std::to_string(ranks);
      binary = USVBENCH_MPI_BINARY;
    }
#endif
    (void)ranks;
    last_ = run_cli(args, "", launcher, binary);
    return last_.exit_code;
  }
  std::string err() const { return last_.err; }
  std::string file(const json& j) {
    const fs::path p = root_ / ("compare" + std::to_string(files_++) + ".json");
    std::ofstream(p) << j.dump(2);
    return p.string();
  }
  // The tiny comparison of the tests.
  static json tiny() {
    const std::string sweep = test::source_path("sweeps/paper_straight_mc.json");
    return {{"base", test::source_path("scenarios/paper_straight.json")},
            {"set", {{"simulation.t_final", 4}, {"vessel.tau_u_max", 3e5}, {"vessel.tau_r_max", 2e6}}},
            {"controllers",
             {{{"type", "binn_ntsm"},
               {"parameters",
                {{{"key", "controller.lambda1"}, {"low", 1e2}, {"high", 1e8}, {"scale", "log"}},
                 {{"key", "controller.lambda2"}, {"low", 1e2}, {"high", 1e9}, {"scale", "log"}}}}},
              {{"type", "smc"},
               {"parameters",
                {{{"key", "controller.k1s"}, {"low", 1e3}, {"high", 1e7}, {"scale", "log"}},
                 {{"key", "controller.k2s"}, {"low", 1e3}, {"high", 1e8}, {"scale", "log"}}}}}}},
            {"objective",
             {{"terms",
               {{{"metric", metric_name(Metric::itae)}, {"weight", 1.0}},
                {{"metric", metric_name(Metric::saturated_fraction)}, {"weight", 0.5}}}}}},
            {"train", {{"sweep", sweep}, {"seed", 1}, {"draws", 2}}},
            {"test", {{"sweep", sweep}, {"seed", 11}, {"draws", 2}}},
            {"optimizer", {{"budget", 8}, {"seed", 1}}},
            {"claims", {{"t_final", 3}}}};
  }
  test::CliResult last_;
  int files_ = 0;
};

TEST_F(CompareTest, TinyComparisonWritesEveryOutputWithTheSameHeldOutDrawsForEveryController) {
  const fs::path out = root_ / "out";
  ASSERT_EQ(run({"compare", file(tiny()), "--out", out.string(), "--threads", "2"}), 0) << err();
  for (const char* name : {"compare.json", "report.md", "report.html", "figures/convergence.png", "figures/tracking.png",
                           "binn_ntsm/history.csv", "binn_ntsm/best.json", "smc/history.csv", "smc/best.json",
                           "smc/tracks/best/trajectory.csv", "heldout/runs.csv", "heldout/paired.csv",
                           "heldout/summary.json", "heldout_sweep.json"})
    EXPECT_TRUE(fs::exists(out / name)) << name;
  EXPECT_FALSE(fs::exists(out / "compare.pending"));  // the mark of an unfinished compare is gone
  EXPECT_EQ(lines(test::slurp((out / "binn_ntsm/history.csv").string())).size(), 1u + 9u);
  EXPECT_EQ(lines(test::slurp((out / "smc/history.csv").string())).size(), 1u + 9u);

  const json c = load_json_file((out / "compare.json").string());
  ASSERT_EQ(c["controllers"].size(), 2u);
  EXPECT_EQ(c["controllers"][0]["name"], "binn_ntsm");
  EXPECT_EQ(c["controllers"][1]["name"], "smc");
  for (const auto& e : c["controllers"]) {
    EXPECT_EQ(e["gains"].size(), 2u);
    EXPECT_LE(e["objective"]["train"]["tuned"].get<double>(), e["objective"]["train"]["printed"].get<double>());
    EXPECT_TRUE(e["objective"]["test"]["tuned"].is_number());
  }
  EXPECT_EQ(c["controllers"][0]["gains"][0]["printed"].get<double>(), 3e4);  // the printed lambda1
  // Shared normalisers: binn_ntsm starts at the sum of the weights, smc does not have to.
  EXPECT_DOUBLE_EQ(c["controllers"][0]["objective"]["train"]["printed"].get<double>(), 1.5);
  ASSERT_EQ(c["claims"].size(), 9u);
  for (const auto& cl : c["claims"]) {
    EXPECT_TRUE(cl["verdict_printed"].is_string());
    EXPECT_TRUE(cl["verdict_tuned"].is_string());
  }
  EXPECT_EQ(c["heldout_paired"]["reference"], "binn_ntsm");
  EXPECT_TRUE(c["heldout_paired"]["comparisons"].contains("smc"));
  const std::string report = test::slurp((out / "report.md").string());
  for (const char* needle : {"printed/default", "tuned", "C9", "paired differences"})
    EXPECT_NE(report.find(needle), std::string::npos) << needle;

  // Common random numbers: every held-out run has the same seed and drawn values for both controllers.
  const auto rows = lines(test::slurp((out / "heldout/runs.csv").string()));
  ASSERT_EQ(rows.size(), 1u + 2u * 2u);
  const auto head = fields(rows[0]);
  ASSERT_EQ(head[1], "config");
  ASSERT_EQ(head[2], "seed");
  std::size_t first_metric = head.size();
  for (std::size_t i = 0; i < head.size(); ++i)
    if (head[i] == "status") first_metric = std::min(first_metric, i);
  std::map<std::string, std::vector<std::string>> draws;  // run -> seed and drawn values
  std::map<std::string, int> configs;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto f = fields(rows[r]);
    const std::vector<std::string> d(f.begin() + 2, f.begin() + static_cast<long>(std::min(first_metric, f.size())));
    ++configs[f[1]];
    if (!draws.count(f[0])) draws[f[0]] = d;
    EXPECT_EQ(draws[f[0]], d) << "run " << f[0] << " of " << f[1] << " drew other values";
  }
  EXPECT_EQ(draws.size(), 2u);
  EXPECT_EQ(configs["binn_ntsm"], 2);
  EXPECT_EQ(configs["smc"], 2);
  EXPECT_NE(draws["0"], draws["1"]);
  // The held-out runs are the tune's test draws at the tuned gains: the same metrics.
  const json hsum = load_json_file((out / "heldout/summary.json").string());
  for (const char* name : {"binn_ntsm", "smc"}) {
    const json ts = load_json_file((out / name / "summary.json").string());
    const char* iae = metric_name(Metric::iae);
    if (ts["test"]["metrics"]["best"]["diverged_draws"].get<int>() == 0) {
      EXPECT_EQ(hsum["configurations"][name]["metrics"][iae]["mean"].get<double>(),
                ts["test"]["metrics"]["best"][iae].get<double>())
          << name;
    }
  }
  // The held-out configurations carry the tuned gains.
  const json hs = load_json_file((out / "heldout_sweep.json").string());
  EXPECT_EQ(hs["configurations"][1]["controller"]["k1s"].get<double>(),
            c["controllers"][1]["gains"][0]["tuned"].get<double>());
}

TEST_F(CompareTest, BadCompareFilesExit2NamingTheKeyAndWriteNothing) {
  struct Bad {
    std::function<void(json&)> edit;
    std::vector<std::string> needles;
  };
  const std::vector<Bad> bad = {
      {[](json& j) { j["controlers"] = 1; }, {"controlers", "unknown key"}},
      {[](json& j) { j["controllers"][1]["parameters"][0]["key"] = "controller.k1"; },
       {"controllers.1.parameters.0.key", "virtual law"}},
      {[](json& j) { j["controllers"][0]["parameters"][0]["key"] = "observer.fal_delta"; },
       {"controllers.0.parameters.0.key", "only controller gains"}},
      {[](json& j) { j["controllers"][0]["controller"] = {{"D", 3}}; }, {"controllers.0.controller.D", "virtual law"}},
      {[](json& j) { j["controllers"][1]["name"] = "binn_ntsm"; }, {"controllers.1.name", "duplicate"}},
      {[](json& j) { j["controllers"][0]["parameters"][0]["low"] = 0; }, {"controllers.0.parameters.0.low"}},
      {[](json& j) { j["controllers"][1]["parameters"][0]["key"] = "controller.lambda7"; },
       {"controllers.1.parameters.0.key", "controller.lambda7"}},
      {[](json& j) { j["controllers"][1]["type"] = "pid"; }, {"controllers.1", "pid"}},
      {[](json& j) { j["controllers"][0].erase("type"); }, {"controllers.0.type", "required"}},
      {[](json& j) { j["controllers"] = json::array(); }, {"controllers"}},
      {[](json& j) { j.erase("test"); }, {"test"}},
      {[](json& j) { j["test"]["draws"] = 0; }, {"test.draws"}},
      {[](json& j) { j["objective"]["terms"][0]["metric"] = "itea"; }, {"objective.terms.0.metric", "itea"}},
      {[](json& j) { j["optimizer"]["budget"] = 0; }, {"optimizer.budget"}},
      {[](json& j) { j["claims"]["t_final"] = -1; }, {"claims.t_final"}},
      {[](json& j) { j["claims"]["horizon"] = 3; }, {"claims.horizon", "unknown key"}},
      {[](json& j) { j["set"]["vessel.m99"] = 3; }, {"m99"}},
      // The names of what compare writes itself (DIR/heldout/, DIR/figures/) are not controller folders.
      {[](json& j) { j["controllers"][1]["name"] = "heldout"; }, {"controllers.1.name", "reserved"}},
      {[](json& j) { j["controllers"][0]["name"] = "figures"; }, {"controllers.0.name", "reserved"}},
      // The claims read the controllers named binn_ntsm, ntsm, smc, nftsm as the paper's laws.
      {[](json& j) { j["controllers"][1]["name"] = "nftsm"; }, {"controllers.1.name", "the claims read"}},
      {[](json& j) { j["controllers"][0]["name"] = std::string(300, 'a'); },
       {"controllers.0.name", "at most 64 characters (got 300"}},
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    json j = tiny();
    bad[i].edit(j);
    const fs::path out = root_ / ("bad" + std::to_string(i));
    EXPECT_EQ(run({"compare", file(j), "--out", out.string()}), 2) << i << ": " << err();
    const std::string e = err();
    for (const auto& n : bad[i].needles) EXPECT_NE(e.find(n), std::string::npos) << i << ": " << e;
    EXPECT_FALSE(fs::exists(out)) << i << ": output folder created";
  }
  EXPECT_EQ(run({"compare", file(tiny()), "--out", (root_ / "t").string(), "--threads", "5000"}), 2);
  EXPECT_FALSE(fs::exists(root_ / "t"));
}

#ifdef USVBENCH_HAVE_MPI
TEST_F(CompareTest, UnderMpiTheOutputsEqualOneProcess) {
  json j = tiny();
  j["optimizer"]["budget"] = 4;
  const std::string f = file(j);
  const fs::path a = root_ / "plain", b = root_ / "mpi";
  ASSERT_EQ(run({"compare", f, "--out", a.string(), "--threads", "1", "--no-figures"}), 0) << err();
  ASSERT_EQ(run({"compare", f, "--out", b.string(), "--threads", "1", "--no-figures"}, 2), 0) << err();
  for (const char* name : {"binn_ntsm/history.csv", "smc/history.csv"})
    EXPECT_EQ(without_wall(test::slurp((a / name).string())), without_wall(test::slurp((b / name).string()))) << name;
  for (const char* name : {"binn_ntsm/best.json", "smc/best.json", "heldout/runs.csv", "heldout/paired.json",
                           "heldout_sweep.json"})
    EXPECT_EQ(test::slurp((a / name).string()), test::slurp((b / name).string())) << name;
  json ca = load_json_file((a / "compare.json").string()), cb = load_json_file((b / "compare.json").string());
  ca.erase("wall_seconds");
  cb.erase("wall_seconds");
  EXPECT_EQ(ca, cb);
}
#endif

}  // namespace
}  // namespace usv
