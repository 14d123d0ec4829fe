// The batch-scheduler recipes of docs/cluster.md, executed literally: the Slurm
// array script once per array index (set by hand, as Slurm would), then the
// merge script, must give the same files as one `usvbench montecarlo` process;
// the merge script names unfinished shards and prints their resubmission.
// scripts/slurm_test.sh runs the same scripts under a real Slurm.
#include "test_paths.hpp"
#include <gtest/gtest.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "experiments/sim/scenario.hpp"
#include "test_util.hpp"

extern char** environ;

namespace usv {
namespace {

namespace fs = std::filesystem;
using test::slurp;

// Runs argv with the current environment plus `env` (NAME=value), stdout and
// stderr into `log` if given; returns the exit code. The variables the scripts
// read are dropped from the inherited environment (the suite may itself run
// inside a Slurm job).
int run(const std::vector<std::string>& argv, const std::vector<std::string>& env, const std::string& log = "") {
  std::vector<std::string> envs;
  for (char** e = environ; *e; ++e) {
    const std::string v = *e, name = v.substr(0, v.find('='));
    if (name.rfind("SLURM_", 0) == 0 || name == "SHARDS" || name == "ARRAY_BASE" || name == "RUNS" ||
        name == "USVBENCH" || name == "SWEEP" || name == "OUT")
      continue;
    envs.push_back(v);
  }
  envs.insert(envs.end(), env.begin(), env.end());
  std::vector<char*> a, ev;
  for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
  a.push_back(nullptr);
  for (const auto& s : envs) ev.push_back(const_cast<char*>(s.c_str()));
  ev.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (!log.empty()) {
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
  }
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, a[0], &fa, nullptr, a.data(), ev.data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string tmp(const std::string& name) {
  const std::string d = (fs::temp_directory_path() / ("usvbench_cluster_" + name + "_" + std::to_string(::getpid()))).string();
  fs::remove_all(d);
  return d;
}

// A short sweep: 5 runs (not a multiple of the shard count: the last shard is
// shorter) of two configurations over 3 s, in root/sweep.json.
std::string short_sweep(const std::string& root) {
  json s = load_json_file(test::source_path("sweeps/paper_straight_mc.json"));
  s["runs"] = 5;
  s["configurations"] = json::array({s["configurations"][0], s["configurations"][1]});
  json base = load_json_file(test::source_path("scenarios/paper_straight.json"));
  base["simulation"]["t_final"] = 3;
  s["base"] = base;
  fs::create_directories(root);
  const std::string sweep = root + "/sweep.json";
  std::ofstream(sweep) << s.dump(2);
  return sweep;
}

const std::string kArray = test::source_path("scripts/cluster/slurm_array.sbatch");
const std::string kMerge = test::source_path("scripts/cluster/slurm_merge.sbatch");
const char* kFiles[] = {"runs.csv", "summary.json", "summary.csv", "paired.json", "paired.csv"};

TEST(ClusterRecipes, SlurmArrayShardsPlusMergeEqualOneProcess) {
  const std::string root = tmp("slurm"), sweep = short_sweep(root), single = root + "/single";
  ASSERT_EQ(run({USVBENCH_BINARY, "montecarlo", sweep, "--out", single, "--no-figures"}, {}), 0);
  for (const int base : {1, 0}) {  // --array=1-3 (ARRAY_BASE=1, the default) and --array=0-2 (ARRAY_BASE=0)
    const std::string out = root + "/array" + std::to_string(base);
    std::vector<std::string> common = {"USVBENCH=" + std::string(USVBENCH_BINARY), "SWEEP=" + sweep, "OUT=" + out,
                                       "SHARDS=3", "SLURM_CPUS_PER_TASK=1"};
    if (base == 0) common.push_back("ARRAY_BASE=0");
    for (int k = 1; k <= 3; ++k) {
      auto env = common;
      env.push_back("SLURM_ARRAY_TASK_ID=" + std::to_string(k - 1 + base));
      env.push_back("SLURM_ARRAY_TASK_COUNT=1");  // what a resubmission of one task sees: not n
      ASSERT_EQ(run({"bash", kArray}, env), 0) << "shard " << k;
      // Task k - 1 + base fills shard_k, which holds shard k/3.
      EXPECT_EQ(slurp(out + "/shard_" + std::to_string(k) + "/shard.json"), "{\"k\":" + std::to_string(k) + ",\"n\":3}\n");
      if (k == 2) {  // resubmitted (or requeued) after it finished: --resume leaves it as it is
        const std::string before = slurp(out + "/shard_2/runs.csv");
        ASSERT_EQ(run({"bash", kArray}, env), 0);
        EXPECT_EQ(slurp(out + "/shard_2/runs.csv"), before);
      }
    }
    ASSERT_EQ(run({"bash", kMerge}, common), 0);
    for (const char* f : kFiles) EXPECT_EQ(slurp(single + "/" + f), slurp(out + "/merged/" + f)) << f << " base " << base;
  }
}

TEST(ClusterRecipes, MergeJobNamesUnfinishedShardsAndPrintsTheResubmission) {
  const std::string root = tmp("recover"), sweep = short_sweep(root), out = root + "/array";
  const std::vector<std::string> common = {"USVBENCH=" + std::string(USVBENCH_BINARY), "SWEEP=" + sweep, "OUT=" + out,
                                           "SHARDS=3", "SLURM_CPUS_PER_TASK=1", "SLURM_SUBMIT_DIR=" + root};
  auto env = common;
  env.push_back("SLURM_ARRAY_TASK_ID=1");
  ASSERT_EQ(run({"bash", kArray}, env), 0);
  // Shard 2 interrupted after one task, shard 3 never ran.
  ASSERT_NE(run({USVBENCH_BINARY, "montecarlo", sweep, "--out", out + "/shard_2", "--shard", "2/3", "--stop-after", "1",
                 "--threads", "1", "--no-figures"}, {}, root + "/stop.log"), 0);
  ASSERT_EQ(run({"bash", kMerge}, common, root + "/merge.log"), 1);
  EXPECT_FALSE(fs::exists(out + "/merged"));
  const std::string log = slurp(root + "/merge.log");
  EXPECT_NE(log.find("shards not finished: 2/3 3/3 (array tasks 2,3); nothing merged"), std::string::npos) << log;
  const std::string vars = "ALL,USVBENCH=" + std::string(USVBENCH_BINARY) + ",SWEEP=" + sweep + ",OUT=" + out +
                           ",SHARDS=3,ARRAY_BASE=1";
  EXPECT_NE(log.find("\ncd " + root + "\n"), std::string::npos) << log;
  EXPECT_NE(log.find("\njid=$(sbatch --parsable --array=2,3 --export=" + vars + " scripts/cluster/slurm_array.sbatch)\n"),
            std::string::npos) << log;
  EXPECT_NE(log.find("\nsbatch --dependency=afterany:$jid --export=" + vars + " scripts/cluster/slurm_merge.sbatch\n"),
            std::string::npos) << log;

  // usvbench merge names them too: the absent one, and the unfinished one with its row count
  // (1 of 2 runs x 2 configurations present).
  ASSERT_EQ(run({USVBENCH_BINARY, "merge", out + "/shard_1", out + "/shard_2", "--out", root + "/m"}, {},
                root + "/m.log"), 2);
  const std::string m = slurp(root + "/m.log");
  EXPECT_NE(m.find("shard 3/3 not given; unfinished: 2/3 in " + out + "/shard_2 (1 of 4 rows)"), std::string::npos) << m;

  // Finishing them as printed (the array script for tasks 2 and 3) lets the merge job through.
  for (const char* t : {"2", "3"}) {
    env = common;
    env.push_back(std::string("SLURM_ARRAY_TASK_ID=") + t);
    ASSERT_EQ(run({"bash", kArray}, env), 0) << t;
  }
  ASSERT_EQ(run({"bash", kMerge}, common), 0);
  EXPECT_TRUE(fs::exists(out + "/merged/runs.csv"));
}

TEST(ClusterRecipes, ArrayScriptRefusesAMissingOrBadShardCount) {
  const std::string root = tmp("bad"), sweep = short_sweep(root), out = root + "/array";
  const std::vector<std::string> common = {"USVBENCH=" + std::string(USVBENCH_BINARY), "SWEEP=" + sweep, "OUT=" + out};
  struct Case {
    std::vector<std::string> env;
    const char* says;
  };
  const Case cases[] = {{{"SLURM_ARRAY_TASK_ID=1"}, "SHARDS must be the number of shards"},
                        {{"SLURM_ARRAY_TASK_ID=1", "SHARDS=$(touch " + root + "/pwned)"}, "SHARDS must be the number of shards"},
                        {{"SHARDS=3"}, "SLURM_ARRAY_TASK_ID is not set"},
                        {{"SLURM_ARRAY_TASK_ID=1", "SHARDS=3", "ARRAY_BASE=2"}, "ARRAY_BASE must be 0 or 1"},
                        {{"SLURM_ARRAY_TASK_ID=4", "SHARDS=3"}, "outside 1..3"}};
  for (const auto& c : cases) {
    auto env = common;
    env.insert(env.end(), c.env.begin(), c.env.end());
    EXPECT_EQ(run({"bash", kArray}, env, root + "/log"), 2) << c.says;
    EXPECT_NE(slurp(root + "/log").find(c.says), std::string::npos) << slurp(root + "/log");
  }
  EXPECT_FALSE(fs::exists(root + "/pwned"));
  EXPECT_FALSE(fs::exists(out));
}

TEST(ClusterRecipes, DocumentationShowsTheShippedScriptsVerbatim) {
  // docs/cluster.md quotes each script whole, so the documented recipe is the tested one.
  const std::string doc = slurp(test::source_path("docs/cluster.md"));
  for (const char* f : {"scripts/cluster/slurm_array.sbatch", "scripts/cluster/slurm_merge.sbatch",
                        "scripts/cluster/slurm_mpi.sbatch", "scripts/cluster/k8s_indexed_job.yaml"}) {
    const std::string body = slurp(test::source_path(f));
    ASSERT_FALSE(body.empty()) << f;
    EXPECT_NE(doc.find(body), std::string::npos) << f << " is not quoted verbatim in docs/cluster.md";
  }
  // The 0-based Kubernetes index is shifted to usvbench's 1-based shards.
  EXPECT_NE(slurp(test::source_path("scripts/cluster/k8s_indexed_job.yaml")).find("--shard $((JOB_COMPLETION_INDEX + 1))/8"),
            std::string::npos);
}

}  // namespace
}  // namespace usv
