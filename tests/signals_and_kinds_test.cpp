// One interrupt mechanism and one exit code for every command (core/interrupt.hpp):
// SIGINT -> 130, SIGTERM -> 143, temporaries and the lock removed, also during
// tune's held-out draws; result kinds recognise unfinished folders (a tune is
// refused in an unfinished montecarlo folder) and name a folder of the retired
// `usvbench compare` as such; `figures D` while a montecarlo writes D is busy (exit 5);
// a FIFO as a tune, sweep, suite or scenario file, or as a tune's base, is refused
// with exit 2 naming it instead of blocking.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/stat.h>

#include "cli_process.hpp"
#include "experiments/io/figures.hpp"
#include "experiments/io/result_kind.hpp"
#include "hardening_util.hpp"

namespace usv::clitest {
namespace {

// A tune of 2 parameters on one short training scenario whose test set (many
// long draws) keeps the final phase busy: the signal lands in the held-out draws.
json tune_with_long_test(long budget, long test_draws) {
  return {{"base", test::source_path("scenarios/paper_straight.json")},
          {"set", {{"simulation.t_final", 3}}},
          {"parameters",
           {{{"key", "controller.lambda1"}, {"low", 1e2}, {"high", 1e8}, {"scale", "log"}},
            {{"key", "controller.lambda2"}, {"low", 1e2}, {"high", 1e9}, {"scale", "log"}}}},
          {"objective", {{"terms", {{{"metric", "itae"}, {"weight", 1.0}}}}}},
          {"test", {{"sweep", test::source_path("sweeps/paper_straight_mc.json")}, {"seed", 11}, {"draws", test_draws}}},
          {"optimizer", {{"budget", budget}, {"seed", 1}}}};
}

long lines_in(const fs::path& p) { return fs::exists(p) ? static_cast<long>(test::lines(read_text(p)).size()) : 0; }

TEST_F(CliTest, SignalsDuringTunesHeldOutDrawsExit130And143WithNothingLeft) {
  for (const int sig : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(sig);
    const std::string name = sig == SIGINT ? "int" : "term";
    const fs::path f = root_ / (name + ".json"), out = root_ / name;
    write_text(f, tune_with_long_test(3, 400).dump());
    const pid_t p = spawn_usvbench({"tune", f.string(), "--out", out.string(), "--no-figures", "--threads", "1"},
                                   root_ / (name + ".out"), root_ / (name + ".err"));
    ASSERT_GT(p, 0);
    // Head (2 lines) + the start + 3 evaluations: the optimisation is over, the final re-runs have begun.
    ASSERT_TRUE(wait_until([&] { return lines_in(out / "tune.journal.csv") == 6; }, 120));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ::kill(p, sig);
    EXPECT_EQ(wait_for(p, 60), 128 + sig) << read_text(root_ / (name + ".err"));
    EXPECT_FALSE(fs::exists(out / "summary.json"));  // interrupted: no outputs, the journal kept
    EXPECT_EQ(lines_in(out / "tune.journal.csv"), 6);
    EXPECT_FALSE(has_temporary(out));
    EXPECT_FALSE(fs::exists(out / ".usvbench.lock"));
  }
}

TEST(ResultKind, EachCommandsFolderIsRecognisedByItsFiles) {
  const fs::path root = fs::temp_directory_path() / ("usvbench_kind_" + std::to_string(::getpid()));
  fs::remove_all(root);
  auto folder = [&](const std::string& name, const std::vector<std::string>& files) {
    const fs::path d = root / name;
    fs::create_directories(d);
    for (const auto& f : files) {
      if (f.back() == '/')
        fs::create_directories(d / f);
      else
        write_text(d / f, "{}");
    }
    return d.string();
  };
  EXPECT_EQ(detect_result_kind(folder("rep", {"claims.json", "runs/", "summary.json"})), ResultKind::reproduction);
  EXPECT_EQ(detect_result_kind(folder("mc", {"sweep.json", "runs.csv", "shard.json"})), ResultKind::montecarlo);
  EXPECT_EQ(detect_result_kind(folder("benchmark", {"design.json", "per_draw.csv"})), ResultKind::benchmark);
  // A folder of the retired `usvbench compare` is named as such, not as unknown.
  const std::string cmp = folder("cmp", {"compare.json", "heldout/"});
  EXPECT_NE(test::error_of([&] { detect_result_kind(cmp); }).find("`usvbench compare`, which is retired"),
            std::string::npos);
  EXPECT_EQ(detect_result_kind(folder("tune", {"history.csv", "best.json", "summary.json"})), ResultKind::tune);
  // A tune whose final outputs had begun (no summary.json yet) has not finished.
  EXPECT_THROW(detect_result_kind(folder("tune_begun", {"tune.journal.csv", "history.csv", "best.json"})), InputError);
  EXPECT_EQ(detect_result_kind(folder("bench", {"bench.json", "timing.csv"})), ResultKind::bench);
  // A sweep that has not finished (journal, no runs.csv) has nothing to draw...
  const std::string mc = folder("unfinished", {"sweep.json", "runs.journal.csv"});
  EXPECT_THROW(detect_result_kind(mc), InputError);
  EXPECT_THROW(detect_result_kind((root / "missing").string()), InputError);
  EXPECT_EQ(redraw_command("a b"), "usvbench figures 'a b'");
  // ... but it is a montecarlo folder that no other command may write into.
  const auto kind = [](const std::string& d) {
    const auto k = claimed_result_kind(d);
    return k ? std::string(result_kind_name(k->kind)) + (k->finished ? "" : " unfinished") : std::string("none");
  };
  EXPECT_EQ(kind(mc), "montecarlo unfinished");
  EXPECT_EQ(kind(folder("tune_unfinished", {"tune.journal.csv"})), "tune unfinished");
  // Only the folder's own files count: a parent of an unfinished tune is nobody's results.
  EXPECT_EQ(kind(folder("parent_of_tune", {"t1/", "t1/tune.journal.csv"})), "none");
  EXPECT_EQ(kind(folder("benchmark_unfinished", {"design.json", "rows/"})), "benchmark unfinished");
  EXPECT_EQ(kind(folder("rep_unfinished", {"runs/"})), "reproduce unfinished");
  EXPECT_EQ(kind(folder("rep", {})), "reproduce");
  EXPECT_EQ(kind(folder("empty", {})), "none");
  EXPECT_NO_THROW(refuse_other_results(mc, ResultKind::montecarlo));
  for (ResultKind other : {ResultKind::tune, ResultKind::benchmark, ResultKind::simulate, ResultKind::reproduction})
    EXPECT_NE(test::error_of([&] { refuse_other_results(mc, other); }).find("unfinished results of `usvbench montecarlo`"),
              std::string::npos);
  // The retired compare's folders take no other command's results (they were accepted once it was gone).
  for (const char* mark : {"compare.json", "compare.pending"}) {
    const std::string old = folder(std::string("old_") + mark, {mark, "heldout/"});
    for (ResultKind any : {ResultKind::simulate, ResultKind::benchmark, ResultKind::montecarlo})
      EXPECT_NE(test::error_of([&] { refuse_other_results(old, any); }).find("results of `usvbench compare` (retired)"),
                std::string::npos);
  }
  fs::remove_all(root);
}

TEST_F(CliTest, ATuneIsRefusedInAnUnfinishedMontecarloFolderWhichStaysResumable) {
  const std::string sw = tiny_sweep(root_, 6, 0.2);
  const fs::path mc = root_ / "mc";
  ASSERT_EQ(run({"montecarlo", sw, "--out", mc.string(), "--no-figures", "--stop-after", "3"}).exit_code, 4);
  ASSERT_TRUE(fs::exists(mc / "runs.journal.csv"));
  ASSERT_FALSE(fs::exists(mc / "runs.csv"));
  const fs::path f = root_ / "t.json";
  write_text(f, tune_with_long_test(2, 1).dump());
  const CliResult t = run({"tune", f.string(), "--out", mc.string(), "--no-figures"});
  EXPECT_EQ(t.exit_code, 2) << t.err;
  EXPECT_NE(t.err.find("unfinished results of `usvbench montecarlo`"), std::string::npos) << t.err;
  EXPECT_FALSE(fs::exists(mc / "tune.journal.csv"));
  EXPECT_EQ(run({"montecarlo", sw, "--out", mc.string(), "--no-figures", "--resume"}).exit_code, 0);
  // and the other way round: a montecarlo in an unfinished tune folder
  const fs::path tn = root_ / "tn";
  ASSERT_EQ(run({"tune", f.string(), "--out", tn.string(), "--no-figures", "--stop-after", "1"}).exit_code, 4);
  fs::remove(tn / "history.csv");  // as a tune killed before its outputs leaves it
  const CliResult m = run({"montecarlo", sw, "--out", tn.string(), "--no-figures"});
  EXPECT_EQ(m.exit_code, 2) << m.err;
  EXPECT_NE(m.err.find("unfinished results of `usvbench tune`"), std::string::npos) << m.err;
}

TEST_F(CliTest, FiguresWhileAMontecarloWritesTheFolderIsBusy) {
  const std::string sw = tiny_sweep(root_, 100000, 100);
  const fs::path mc = root_ / "mc";
  const pid_t p = spawn_usvbench({"montecarlo", sw, "--out", mc.string(), "--no-figures", "--threads", "1"},
                                 root_ / "mc.out", root_ / "mc.err");
  ASSERT_GT(p, 0);
  ASSERT_TRUE(wait_until([&] { return fs::exists(mc / "runs.journal.csv"); }, 60));
  const CliResult f = run({"figures", mc.string()});
  EXPECT_EQ(f.exit_code, 5) << f.err;
  EXPECT_NE(f.err.find("in use by another usvbench process"), std::string::npos) << f.err;
  ::kill(p, SIGTERM);
  EXPECT_EQ(wait_for(p, 30), 143);
  const CliResult none = run({"figures", (root_ / "nowhere").string()});
  EXPECT_EQ(none.exit_code, 2) << none.err;
  EXPECT_FALSE(fs::exists(root_ / "nowhere"));  // the lock did not create it
}

TEST_F(CliTest, AFifoAsAnInputFileIsRefusedWithExit2NamingIt) {
  const fs::path fifo = root_ / "input.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const fs::path base_tune = root_ / "fifo_base.json";
  json t = tune_with_long_test(2, 1);
  t["base"] = fifo.string();
  write_text(base_tune, t.dump());
  const std::vector<std::vector<std::string>> cases = {
      {"tune", fifo.string(), "--out", (root_ / "t").string()},
      {"tune", base_tune.string(), "--out", (root_ / "tb").string()},
      {"montecarlo", fifo.string(), "--out", (root_ / "m").string()},
      {"simulate", fifo.string(), "--out", (root_ / "s").string()},
      {"benchmark", fifo.string(), "--out", (root_ / "c").string()}};
  for (std::size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i][0] + " " + cases[i][1]);
    const std::string n = std::to_string(i);
    const pid_t p = spawn_usvbench(cases[i], root_ / (n + ".out"), root_ / (n + ".err"));
    ASSERT_GT(p, 0);
    EXPECT_EQ(wait_for(p, 30), 2) << read_text(root_ / (n + ".err"));  // -1000: it blocked on the FIFO
    const std::string err = read_text(root_ / (n + ".err"));
    EXPECT_NE(err.find(fifo.string() + ": not a regular file (a FIFO)"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(cases[i][3])) << "nothing written";
  }
}

}  // namespace
}  // namespace usv::clitest
