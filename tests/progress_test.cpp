// The one progress reporter (experiments/io/progress.hpp) of simulate,
// reproduce, montecarlo, tune and benchmark: the ETA, the status-line form when
// stderr is not a terminal, and the note tune adds (its best objective).
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <filesystem>
#include <string>

#include "experiments/io/progress.hpp"
#include "hardening_util.hpp"
#include "temp_dir_test.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;

TEST(Progress, EtaIsUnknownBeforeTheFirstUnitAndRightAfterIt) {
  EXPECT_NE(progress_text("simulate", 0, 100, 15, true).find("ETA --"), std::string::npos);
  const std::string t = progress_text("simulate", 1, 100, 15, true);
  EXPECT_NE(t.find("ETA 24m45s"), std::string::npos) << t;  // 15 s per unit, 99 to go
  EXPECT_NE(progress_text("mc", 5, 10, 2, false).find("ETA 2.0s"), std::string::npos);
  EXPECT_EQ(progress_text("mc", 5, 10, 2, false).find('['), std::string::npos);  // no bar in status lines
  EXPECT_NE(progress_text("mc", 10, 10, 2, false).find("done"), std::string::npos);
  EXPECT_EQ(parse_progress_mode("never"), ProgressMode::never);
  EXPECT_NE(test::error_of([] { parse_progress_mode("sometimes"); }).find("--progress"), std::string::npos);
}

TEST(Progress, StatusLinesWhenStderrIsNotATerminal) {
  ::testing::internal::CaptureStderr();  // stderr becomes a file: not a terminal
  {
    ProgressBar b("montecarlo", true, 0.0);  // a status line at every update (the CLI uses 30 s)
    b.update(1, 4);
    b.update(2, 4);
  }
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(err.find('\r'), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 3) << err;  // two updates and the last line
  EXPECT_NE(err.find("montecarlo  25%  1/4"), std::string::npos) << err;
  ::testing::internal::CaptureStderr();
  {
    ProgressBar quiet("montecarlo", true);  // 30 s: a short run prints nothing
    quiet.update(1, 4);
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST(Progress, TheNoteFollowsTheCountsInBothForms) {
  EXPECT_NE(progress_text("tune", 3, 10, 1, true, "best 0.5").find("ETA 2.3s  best 0.5"), std::string::npos)
      << progress_text("tune", 3, 10, 1, true, "best 0.5");
  ::testing::internal::CaptureStderr();
  {
    ProgressBar b("tune", true, 0.0);
    b.update(1, 4, "best 2");
    b.update(2, 4, "best 1");
  }
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("tune  25%  1/4"), std::string::npos) << err;
  EXPECT_NE(err.find("best 2\n"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 3) << err;
  EXPECT_NE(err.rfind("best 1\n"), std::string::npos) << err;  // the last line repeats the last note
}

// Every long command takes the same --progress flag with the same behaviour:
// always draws the bar (here into a file), never prints nothing, a bad value is
// exit 2 naming the flag.
class ProgressCliTest : public test::TempDirTest {};

TEST_F(ProgressCliTest, TuneAndBenchmarkTakeTheSameProgressFlagAsTheOtherCommands) {
  const json tune = {{"base", test::source_path("scenarios/paper_straight.json")},
                     {"set", {{"simulation.t_final", 1}}},
                     {"parameters", {{{"key", "controller.lambda1"}, {"low", 1e2}, {"high", 1e8}, {"scale", "log"}}}},
                     {"objective", {{"terms", {{{"metric", "itae"}, {"weight", 1.0}}}}}},
                     {"optimizer", {{"budget", 2}, {"seed", 1}}}};
  const std::string tf = (root_ / "tune.json").string();
  std::ofstream(tf) << tune.dump();
  const test::CliResult a = run_cli({"tune", tf, "--out", (root_ / "a").string(), "--no-figures", "--progress", "always"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_NE(a.err.find("\rtune ["), std::string::npos) << a.err;
  EXPECT_NE(a.err.find("3/3"), std::string::npos) << a.err;
  const test::CliResult n = run_cli({"tune", tf, "--out", (root_ / "n").string(), "--no-figures", "--progress", "never"});
  ASSERT_EQ(n.exit_code, 0) << n.err;
  EXPECT_EQ(n.err, "");
  for (const char* cmd : {"simulate", "reproduce", "montecarlo", "tune", "benchmark"}) {
    std::vector<std::string> args = {cmd, tf, "--out", (root_ / "bad").string(), "--progress", "sometimes"};
    if (std::string(cmd) == "reproduce") args.erase(args.begin() + 1);  // no input file
    const test::CliResult bad = run_cli(args);
    EXPECT_EQ(bad.exit_code, 2) << cmd << ": " << bad.err;
    EXPECT_NE(bad.err.find("--progress"), std::string::npos) << cmd << ": " << bad.err;
    EXPECT_FALSE(fs::exists(root_ / "bad")) << cmd;
  }
}

}  // namespace
}  // namespace usv
