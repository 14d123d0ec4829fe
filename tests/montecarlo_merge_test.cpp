// Shards and merge of `montecarlo` in process: shards merge into the files one
// process writes, also with more shards than the process may hold open files
// and when shard journals must be reopened to refill their windows.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <sys/resource.h>
#include <unistd.h>

#include "experiments/montecarlo/montecarlo.hpp"
#include "montecarlo_util.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;

using test::slurp;
using test::fresh_dir;
using test::small_sweep_file;
using test::options;

TEST(MonteCarlo, ShardsMergeIntoTheSameFilesAsOneProcess) {
  const std::string sweep = small_sweep_file();
  const std::string full = fresh_dir("single"), s1 = fresh_dir("sh1"), s2 = fresh_dir("sh2"), merged = fresh_dir("merged");
  montecarlo(options(sweep, full, 1));
  auto o1 = options(sweep, s1, 1), o2 = options(sweep, s2, 2);
  o1.shard_k = 1; o1.shard_n = 2;
  o2.shard_k = 2; o2.shard_n = 2;
  EXPECT_EQ(montecarlo(o1).tasks_total, 6);
  montecarlo(o2);
  EXPECT_THROW(merge_shards({s1}, merged, false), InputError);  // one shard alone is incomplete
  // A shard twice (under another spelling of its path), or --out one of the shards: refused.
  const auto refusal = [&](const std::vector<std::string>& dirs, const std::string& out) {
    try {
      merge_shards(dirs, out, false);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(refusal({s1, s2, s1 + "/."}, merged).find("shard folder " + s1 + "/. is given twice"), std::string::npos);
  EXPECT_NE(refusal({s1, s2}, s2 + "/.").find("is one of the shard folders"), std::string::npos);
  // A copy of a shard in another folder (its rows could differ): the overlap is named.
  const std::string s1copy = fresh_dir("sh1copy");
  fs::copy(s1, s1copy, fs::copy_options::recursive);
  const std::string overlap = refusal({s1, s2, s1copy}, merged);
  EXPECT_NE(overlap.find(s1copy + "/runs.journal.csv:2: run 0 of configuration "), std::string::npos) << overlap;
  EXPECT_NE(overlap.find("is also in " + s1 + "/runs.journal.csv: the shards overlap"), std::string::npos) << overlap;
  fs::remove_all(s1copy);
  EXPECT_FALSE(fs::exists(merged));
  const auto r = merge_shards({s2, s1}, merged, false);
  EXPECT_TRUE(r.finalized);
  for (const char* f : {"runs.csv", "summary.json", "summary.csv", "paired.json", "paired.csv", "sweep.json"})
    EXPECT_EQ(slurp(merged + "/" + f), slurp(full + "/" + f)) << f;
}

// A sweep of `runs` runs of the shipped straight sweep's first configuration,
// t_final seconds each, run in one process into `full` and as `n` shards.
struct ShardedSweep {
  std::string full;
  std::vector<std::string> shards;
};
ShardedSweep sharded_sweep(const std::string& name, int runs, double t_final, int n) {
  json s = load_json_file(test::source_path("sweeps/paper_straight_mc.json"));
  s["runs"] = runs;
  s["configurations"] = json::array({s["configurations"][0]});
  json base = load_json_file(test::source_path("scenarios/paper_straight.json"));
  base["simulation"]["t_final"] = t_final;
  s["base"] = base;
  const std::string sweep = fresh_dir(name + "_sweepfile") + ".json";
  std::ofstream(sweep) << s.dump(2);
  ShardedSweep out;
  out.full = fresh_dir(name + "_single");
  montecarlo(options(sweep, out.full, 2));
  for (int k = 1; k <= n; ++k) {
    out.shards.push_back(fresh_dir(name + "_sh" + std::to_string(k)));
    auto o = options(sweep, out.shards.back(), 2);
    o.shard_k = k;
    o.shard_n = n;
    montecarlo(o);
  }
  return out;
}

// merge_shards under a soft descriptor limit (restored after): its error, "" if none.
std::string merge_under_fd_limit(const std::vector<std::string>& shards, const std::string& out, rlim_t limit) {
  rlimit before{};
  if (::getrlimit(RLIMIT_NOFILE, &before) != 0 || before.rlim_max < limit) return "(cannot set the limit)";
  rlimit low = before;
  low.rlim_cur = limit;
  if (::setrlimit(RLIMIT_NOFILE, &low) != 0) return "(cannot set the limit)";
  std::string error;
  try {
    merge_shards(shards, out, false);
  } catch (const std::exception& e) {
    error = e.what();
  }
  ::setrlimit(RLIMIT_NOFILE, &before);
  return error;
}

std::size_t open_descriptors() {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator("/proc/self/fd")) ++n;
  return n;
}

// Rows in task order visit every shard in turn: a merge of more shards than the
// process may hold descriptors must still succeed (the row reader keeps a
// quarter of the limit open and reopens the rest as their windows refill).
// With the soft limit at 64, 80 shards open at once would fail (EMFILE).
TEST(MonteCarlo, MergesMoreShardsThanTheProcessMayHoldOpenFiles) {
  const ShardedSweep sw = sharded_sweep("many", 80, 0.05, 80);
  const std::string merged = fresh_dir("many_merged");
  ASSERT_EQ(merge_under_fd_limit(sw.shards, merged, 64), "");
  for (const char* f : {"runs.csv", "summary.json", "summary.csv"})
    EXPECT_EQ(slurp(merged + "/" + f), slurp(sw.full + "/" + f)) << f;
  for (const auto& d : sw.shards) fs::remove_all(d);
}

// The reopen path: under ulimit -n 12 the reader keeps 3 journals open; 4
// shards of 1700 rows (~1.2 MB each, more than the 1 MiB window of a 4-file
// merge) are visited in turn, so every shard is closed and reopened to refill
// its window. The merge equals one process's files, leaks no descriptor, and a
// failing merge (rows missing) none either.
TEST(MonteCarlo, MergeReopensClosedShardJournalsToRefillTheirWindows) {
  const ShardedSweep sw = sharded_sweep("reopen", 1700 * 4, 0.02, 4);
  for (const auto& d : sw.shards) ASSERT_GT(fs::file_size(d + "/runs.journal.csv"), std::uintmax_t{1100000});
  const std::string merged = fresh_dir("reopen_merged");
  const std::size_t fds = open_descriptors();
  ASSERT_EQ(merge_under_fd_limit(sw.shards, merged, 12), "");
  EXPECT_EQ(open_descriptors(), fds);
  for (const char* f : {"runs.csv", "summary.json", "summary.csv"})
    EXPECT_EQ(slurp(merged + "/" + f), slurp(sw.full + "/" + f)) << f;
  EXPECT_THROW(merge_shards({sw.shards[0], sw.shards[1], sw.shards[2]}, fresh_dir("reopen_fail"), false), InputError);
  EXPECT_EQ(open_descriptors(), fds);
  for (const auto& d : sw.shards) fs::remove_all(d);
}

// The documented derivation (sweep.hpp), written out here from its definition
// and not from core/random.hpp: SplitMix64's finaliser, FNV-1a 64 of the
// stream name, run_seed(m, i) = mix(mix(m + G) ^ mix((fnv("montecarlo-run") + i) G + C)).
}  // namespace
}  // namespace usv
