// The Monte Carlo finalisation in bounded memory (journal.hpp, sweep_columns.hpp):
// statistics from metric columns loaded a few per pass equal the in-memory
// summarise_sweep() byte for byte; runs.csv written from a byte-offset index
// equals the sorted rows; the tasks to run numbered from the done bitmap equal
// the list they replace; and finalising a large journal in a child process
// stays within a per-row bound far below what holding the rows would take.
#include "test_paths.hpp"
#include <gtest/gtest.h>

#include <omp.h>

#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include "analysis/sweep_columns.hpp"
#include "analysis/sweep_summary.hpp"
#include "experiments/montecarlo/journal.hpp"
#include "experiments/sweep/sweep.hpp"
#include "test_util.hpp"

extern char** environ;

namespace usv {
namespace {

namespace fs = std::filesystem;
using test::slurp;

std::string fresh_dir(const std::string& name) {
  const std::string d = (fs::temp_directory_path() / ("usvbench_stream_" + name + "_" + std::to_string(::getpid()))).string();
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A value from a small set (ties), sometimes NaN (never / undefined).
double draw_value(std::mt19937_64& g) {
  std::uniform_int_distribution<int> pick(0, 9);
  const int k = pick(g);
  if (k == 0) return std::nan("");
  if (k <= 3) return 0.25 * k;  // ties
  return std::uniform_real_distribution<double>(-3.0, 50.0)(g);
}

RowStatus draw_status(std::mt19937_64& g) {
  const int k = std::uniform_int_distribution<int>(0, 9)(g);
  return k == 0 ? RowStatus::invalid : k <= 2 ? RowStatus::diverged : RowStatus::ok;
}

// The four files a finalisation writes from a summary.
std::string files_of(const SweepSummary& s) { return summary_json(s) + summary_csv(s) + paired_json(s) + paired_csv(s); }

// Columns built directly from records (what the journal passes load).
SweepColumns columns_of(const std::vector<RunRecord>& records, std::size_t nc, long runs) {
  SweepColumns cols;
  cols.runs = static_cast<std::size_t>(runs);
  cols.status.assign(nc * cols.runs, kNoRecord);
  for (const auto& r : records) cols.status[r.config * cols.runs + static_cast<std::size_t>(r.run)] = static_cast<std::int8_t>(r.status);
  cols.load = [&records, nc, runs](const std::vector<Metric>& metrics, std::vector<std::vector<double>>& out) {
    for (auto& c : out) c.assign(nc * static_cast<std::size_t>(runs), std::nan(""));
    for (const auto& r : records)
      for (std::size_t k = 0; k < metrics.size(); ++k)
        out[k][r.config * static_cast<std::size_t>(runs) + static_cast<std::size_t>(r.run)] = encode_outcome(r, metrics[k]);
  };
  return cols;
}

TEST(SweepStreaming, SummaryFromColumnsEqualsTheInMemorySummaryByteForByte) {
  auto g = test::rng(7);
  const std::vector<std::string> names{"ref", "a", "b"};
  const long runs = 40;
  std::vector<RunRecord> records;
  for (long i = 0; i < runs; ++i)
    for (std::size_t c = 0; c < names.size(); ++c) {
      if ((i + static_cast<long>(c)) % 13 == 5) continue;  // a missing record: the pair is left out
      RunRecord r;
      r.run = i;
      r.config = c;
      r.status = draw_status(g);
      r.metrics.diverged = r.status == RowStatus::diverged;
      if (r.status != RowStatus::invalid)
        for (Metric m : summary_metrics()) r.metrics[m] = draw_value(g);
      records.push_back(r);
    }
  std::shuffle(records.begin(), records.end(), g);  // any order
  const stats::BootstrapParams b{50, 0.9};
  const std::string reference = files_of(summarise_sweep(names, 99, b, records));
  int loads = 0;
  for (std::size_t per_pass : {std::size_t{1}, std::size_t{3}, std::size_t{100}}) {
    SweepColumns cols = columns_of(records, names.size(), runs);
    const auto inner = cols.load;
    loads = 0;
    cols.load = [&](const std::vector<Metric>& m, std::vector<std::vector<double>>& out) {
      ++loads;
      EXPECT_LE(m.size(), per_pass);
      inner(m, out);
    };
    EXPECT_EQ(files_of(summarise_sweep_columns(names, 99, b, cols, per_pass)), reference) << "per pass " << per_pass;
    const std::size_t n = summary_metrics().size();
    EXPECT_EQ(static_cast<std::size_t>(loads), (n + per_pass - 1) / per_pass);
  }
  // The statistics of one pass run on OpenMP threads: the same bytes on 1, 2 and 3.
  const int before = omp_get_max_threads();
  for (int t : {1, 2, 3}) {
    omp_set_num_threads(t);
    EXPECT_EQ(files_of(summarise_sweep_columns(names, 99, b, columns_of(records, names.size(), runs), 100)), reference)
        << t << " threads";
  }
  omp_set_num_threads(before);
}

TEST(SweepStreaming, MetricsPerPassFollowsTheBudget) {
  EXPECT_EQ(metrics_per_pass(4, 1000000, std::size_t{192} << 20), 6u);  // 32 MB per column
  EXPECT_EQ(metrics_per_pass(4, 1000000, 1), 1u);                      // at least one
  EXPECT_EQ(metrics_per_pass(2, 0, 100), 100u);
}

TEST(SweepStreaming, TodoNumberingFromTheBitmapEqualsTheListOfMissingTasks) {
  for (const Shard shard : {Shard{1, 1}, Shard{2, 3}, Shard{3, 3}}) {
    TaskSpace ts;
    ts.runs = 301;
    ts.configs = 3;
    ts.shard = shard;
    DoneSet done(ts.size());
    auto g = test::rng(static_cast<std::uint64_t>(shard.k));
    std::vector<std::pair<long, std::size_t>> expected;
    for (long i = 0; i < ts.runs; ++i)
      for (std::size_t c = 0; c < ts.configs && shard.holds(i); ++c) {
        EXPECT_EQ(ts.run_of(ts.slot(i, c)), i);
        EXPECT_EQ(ts.config_of(ts.slot(i, c)), c);
        if (g() % 3 == 0) {
          EXPECT_TRUE(done.insert(ts.slot(i, c)));
          EXPECT_FALSE(done.insert(ts.slot(i, c)));  // once
        } else {
          expected.push_back({i, c});
        }
      }
    done.freeze();
    ASSERT_EQ(done.todo_count(), expected.size());
    for (std::size_t t = 0; t < expected.size(); ++t) {
      const std::size_t slot = done.todo(t);
      EXPECT_EQ(std::make_pair(ts.run_of(slot), ts.config_of(slot)), expected[t]) << t;
    }
  }
}

// A sweep (no simulation needed) and journal rows with drawn metrics.
json sweep_json(long runs, int resamples) {
  json j = load_json_file(test::source_path("sweeps/paper_straight_mc.json"));
  j["runs"] = runs;
  j["statistics"] = {{"bootstrap", {{"resamples", resamples}, {"level", 0.95}}}};
  return j;
}

JournalRow synthetic_row(const Sweep& s, long run, std::size_t c, std::mt19937_64& g) {
  const RowStatus st = draw_status(g);
  RunMetrics m;
  for (Metric x : journal_metrics()) m[x] = draw_value(g);
  if (st == RowStatus::diverged) m.diverged_time = 0.5;
  return make_journal_row(s, run, c, draw_run(s, run), st, st == RowStatus::invalid ? nullptr : &m);
}

TEST(SweepStreaming, JournalOutOfOrderGivesSortedRunsCsvAndTheInMemorySummary) {
  const Sweep s = sweep_from_json(sweep_json(30, 40), test::source_path("sweeps"));
  const std::size_t nc = s.configs.size();
  auto g = test::rng(11);
  std::vector<JournalRow> rows;
  for (long i = 0; i < s.runs; ++i)
    for (std::size_t c = 0; c < nc; ++c) rows.push_back(synthetic_row(s, i, c, g));
  std::vector<JournalRow> shuffled = rows;
  std::shuffle(shuffled.begin(), shuffled.end(), g);
  // A repeated task (the first row counts, as before) and a torn last line.
  JournalRow again = synthetic_row(s, shuffled[0].record.run, shuffled[0].record.config, g);
  shuffled.insert(shuffled.begin() + 7, again);
  const std::string dir = fresh_dir("journal");
  const std::string path = dir + "/" + kJournalFile;
  { std::ofstream(path, std::ios::binary) << journal_text(s, shuffled) << "3,smc,12"; }

  const TaskSpace ts = task_space(s, Shard{});
  const JournalIndex idx = index_journals({path}, s, ts);
  EXPECT_EQ(idx.present, static_cast<long>(rows.size()));
  write_sorted_rows(dir + "/runs.csv", s, idx);
  EXPECT_EQ(slurp(dir + "/runs.csv"), journal_text(s, rows));

  std::vector<RunRecord> records;
  for (const auto& r : rows) records.push_back(r.record);
  std::vector<std::string> names;
  for (const auto& c : s.configs) names.push_back(c.name);
  // Through the journal text (numbers round-trip exactly) against the records made in memory.
  const std::string reference = files_of(summarise_sweep(names, s.seed, s.bootstrap, records));
  EXPECT_EQ(files_of(summarise_journal(s, ts, idx, 1)), reference);              // one metric per pass
  EXPECT_EQ(files_of(summarise_journal(s, ts, idx, std::size_t{1} << 30)), reference);  // all at once
  fs::remove_all(dir);
}

// The maximum resident set of `usvbench montecarlo SWEEP --out DIR --resume`
// finalising a complete synthetic journal, in KiB.
long finalise_rss_kib(const std::string& dir, long runs, const std::string& tag) {
  const json j = sweep_json(runs, 10);
  const Sweep s = sweep_from_json(j, test::source_path("sweeps"));
  const std::string out = fresh_dir(tag);
  json file = j;
  file["base"] = s.source["base"];  // inline, so that the file works from any folder
  const std::string sweep_path = dir + "/" + tag + ".json";
  { std::ofstream(sweep_path) << file.dump(2); }
  const Sweep stored = sweep_from_json(file, dir);
  { std::ofstream(out + "/sweep.json") << stored.source.dump(2) << "\n"; }
  { std::ofstream(out + "/shard.json") << Shard{}.to_json().dump() << "\n"; }
  {
    std::ofstream journal(out + "/" + kJournalFile, std::ios::binary);
    journal << journal_header(stored) << "\n";
    auto g = test::rng(5);
    for (long i = runs - 1; i >= 0; --i)  // completion order is not run order
      for (std::size_t c = 0; c < stored.configs.size(); ++c) journal << synthetic_row(stored, i, c, g).line << "\n";
  }
  std::vector<std::string> args = {USVBENCH_BINARY, "montecarlo", sweep_path, "--out",     out,
                                   "--resume",      "--no-figures", "--threads", "1"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, USVBENCH_BINARY, nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  rusage ru{};
  if (::wait4(pid, &status, 0, &ru) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1;
  EXPECT_TRUE(fs::exists(out + "/runs.csv"));
  fs::remove_all(out);
  return ru.ru_maxrss;
}

TEST(SweepStreaming, FinalisingPeakMemoryGrowsByASmallConstantPerRow) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "under AddressSanitizer the RSS is its shadow memory and quarantine, not the program's";
#endif
  const std::string dir = fresh_dir("rss");
  const long small_runs = 500, large_runs = 50000;  // x 4 configurations: 2000 and 200000 rows
  const long small = finalise_rss_kib(dir, small_runs, "small");
  const long large = finalise_rss_kib(dir, large_runs, "large");
  ASSERT_GT(small, 0);
  ASSERT_GT(large, 0);
  // Holding the rows took ~2.5 KB each (500 MB here); the finalisation keeps an
  // offset, a status byte and at most a few metric columns per row (~200 B).
  const long rows = (large_runs - small_runs) * 4;
  const long bound_kib = small + rows * 512 / 1024;
  EXPECT_LT(large, bound_kib) << "small " << small << " KiB, large " << large << " KiB";
  std::printf("finalising %ld rows: max RSS %ld KiB (%ld rows: %ld KiB)\n", large_runs * 4, large, small_runs * 4, small);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace usv
