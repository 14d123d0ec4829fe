// A tune's results are committed as a whole: summary.json, the marker of a
// finished tune folder (experiments/io/result_kind.hpp), is written last. A
// SIGTERM while the final outputs are written (best.json and history.csv are
// there, the tracks are being run) leaves an unfinished tune folder: exit 143,
// no summary.json, `usvbench figures` refuses it (exit 2, naming the folder as
// an unfinished tune), and `tune --resume` completes it.
#include <gtest/gtest.h>

#include <signal.h>

#include "cli_process.hpp"
#include "experiments/io/result_kind.hpp"

namespace usv::clitest {
namespace {

TEST_F(CliTest, SigtermDuringTheFinalOutputsLeavesAnUnfinishedTuneThatFiguresRefusesAndResumeCompletes) {
  // One short evaluation budget on a long horizon: the two tracks (start, best) take about a second.
  const json t = {{"base", test::source_path("scenarios/paper_straight.json")},
                  {"set", {{"simulation.t_final", 120}}},
                  {"parameters", {{{"key", "controller.lambda1"}, {"low", 1e2}, {"high", 1e8}, {"scale", "log"}}}},
                  {"objective", {{"terms", {{{"metric", "itae"}, {"weight", 1.0}}}}}},
                  {"optimizer", {{"budget", 1}, {"seed", 1}}}};
  const fs::path f = root_ / "t.json", out = root_ / "tune";
  write_text(f, t.dump());
  const pid_t p = spawn_usvbench({"tune", f.string(), "--out", out.string(), "--threads", "1"}, root_ / "t.out",
                                 root_ / "t.err");
  ASSERT_GT(p, 0);
  ASSERT_TRUE(wait_until([&] { return fs::exists(out / "best.json"); }, 300)) << read_text(root_ / "t.err");
  ::kill(p, SIGTERM);
  ASSERT_EQ(wait_for(p, 60), 143) << read_text(root_ / "t.err");
  EXPECT_TRUE(fs::exists(out / "history.csv"));
  EXPECT_FALSE(fs::exists(out / "summary.json")) << "the signal did not land in the final outputs";
  EXPECT_FALSE(result_kind_of(out.string()).has_value());
  const auto claimed = claimed_result_kind(out.string());
  ASSERT_TRUE(claimed.has_value());
  EXPECT_EQ(claimed->kind, ResultKind::tune);
  EXPECT_FALSE(claimed->finished);

  const CliResult fig = run({"figures", out.string()});
  EXPECT_EQ(fig.exit_code, 2) << fig.err;
  EXPECT_NE(fig.err.find("unfinished results of `usvbench tune`"), std::string::npos) << fig.err;
  EXPECT_FALSE(fs::exists(out / ".usvbench.lock"));

  const CliResult r = run({"tune", f.string(), "--out", out.string(), "--threads", "1", "--resume", "--no-figures"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"summary.json", "report.md", "best.json", "history.csv"})
    EXPECT_TRUE(fs::exists(out / name)) << name;
  EXPECT_EQ(result_kind_of(out.string()), ResultKind::tune);
}

}  // namespace
}  // namespace usv::clitest
