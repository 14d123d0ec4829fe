// The batch-scheduler recipes of docs/cluster.md, executed literally: the Slurm
// array script once per array index (set by hand, as Slurm would), then the
// merge script, must give the same files as one `usvbench montecarlo` process.
#include "test_paths.hpp"
#include <gtest/gtest.h>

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

// Runs argv with the current environment plus `env` (NAME=value); returns the exit code.
int run(const std::vector<std::string>& argv, const std::vector<std::string>& env) {
  std::vector<std::string> envs;
  for (char** e = environ; *e; ++e) envs.emplace_back(*e);
  envs.insert(envs.end(), env.begin(), env.end());
  std::vector<char*> a, ev;
  for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
  a.push_back(nullptr);
  for (const auto& s : envs) ev.push_back(const_cast<char*>(s.c_str()));
  ev.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, a[0], nullptr, nullptr, a.data(), ev.data()) != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string tmp(const std::string& name) {
  const std::string d = (fs::temp_directory_path() / ("usvbench_cluster_" + name + "_" + std::to_string(::getpid()))).string();
  fs::remove_all(d);
  return d;
}

TEST(ClusterRecipes, SlurmArrayShardsPlusMergeEqualOneProcess) {
  json s = load_json_file(test::source_path("sweeps/paper_straight_mc.json"));
  s["runs"] = 5;  // not a multiple of the shard count: the last shard is shorter
  s["configurations"] = json::array({s["configurations"][0], s["configurations"][1]});
  json base = load_json_file(test::source_path("scenarios/paper_straight.json"));
  base["simulation"]["t_final"] = 3;
  s["base"] = base;
  const std::string root = tmp("slurm");
  fs::create_directories(root);
  const std::string sweep = root + "/sweep.json";
  std::ofstream(sweep) << s.dump(2);

  const std::string single = root + "/single";
  ASSERT_EQ(run({USVBENCH_BINARY, "montecarlo", sweep, "--out", single, "--no-figures"}, {}), 0);

  const std::string out = root + "/array";
  const std::vector<std::string> common = {"USVBENCH=" + std::string(USVBENCH_BINARY), "SWEEP=" + sweep,
                                           "OUT=" + out, "SLURM_CPUS_PER_TASK=1"};
  const int n = 3;
  for (int k = 1; k <= n; ++k) {  // --array=1-3: SLURM_ARRAY_TASK_ID is the 1-based shard index
    auto env = common;
    env.push_back("SLURM_ARRAY_TASK_ID=" + std::to_string(k));
    env.push_back("SLURM_ARRAY_TASK_COUNT=" + std::to_string(n));
    ASSERT_EQ(run({"bash", test::source_path("scripts/cluster/slurm_array.sbatch")}, env), 0) << "shard " << k;
    ASSERT_TRUE(fs::exists(out + "/shard_" + std::to_string(k) + "/runs.journal.csv"));
  }
  ASSERT_EQ(run({"bash", test::source_path("scripts/cluster/slurm_merge.sbatch")}, common), 0);
  for (const char* f : {"runs.csv", "summary.json", "summary.csv", "paired.json", "paired.csv"})
    EXPECT_EQ(slurp(single + "/" + f), slurp(out + "/merged/" + f)) << f;
}

TEST(ClusterRecipes, DocumentationShowsTheShippedScriptsVerbatim) {
  // docs/cluster.md quotes each script whole, so the documented recipe is the tested one.
  const std::string doc = slurp(test::source_path("docs/cluster.md"));
  for (const char* f : {"scripts/cluster/slurm_array.sbatch", "scripts/cluster/slurm_merge.sbatch",
                        "scripts/cluster/k8s_indexed_job.yaml"}) {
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
