// The run engine (ordered results, one consumer at a time, exceptions,
// --threads validation), the journal format, and starting external programs.
#include <gtest/gtest.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>

#include <unistd.h>

#include "core/interrupt.hpp"
#include "core/process.hpp"
#include "experiments/montecarlo/journal.hpp"
#include "experiments/exec/task_pool.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;

TEST(RunEngine, ResultsAreOrderedByIndexAndConsumedOnceEachOneAtATime) {
  for (int threads : {1, 2, 4}) {
    std::atomic<int> inside{0};
    int max_inside = 0;
    std::vector<long> consumed;
    const auto out = run_tasks<long>(
        200, threads,
        [](long i) {
          if (i % 7 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));  // uneven tasks
          return i * i;
        },
        [&](long i, const long& r) {
          max_inside = std::max(max_inside, ++inside);
          EXPECT_EQ(r, i * i);
          consumed.push_back(i);
          --inside;
        });
    ASSERT_EQ(out.size(), 200u);
    for (long i = 0; i < 200; ++i) EXPECT_EQ(out[static_cast<std::size_t>(i)], i * i);
    EXPECT_EQ(max_inside, 1) << threads;
    std::sort(consumed.begin(), consumed.end());
    for (long i = 0; i < 200; ++i) EXPECT_EQ(consumed[static_cast<std::size_t>(i)], i);
  }
  EXPECT_TRUE(run_tasks<int>(0, 2, [](long) { return 1; }).empty());
}

TEST(RunEngine, TheLowestFailingTaskIsRethrownWithItsTypeAfterTheOthersRan) {
  std::atomic<int> ran{0};
  try {
    run_tasks<int>(50, 2, [&](long i) -> int {
      ++ran;
      if (i == 31) throw std::runtime_error("task 31");
      if (i == 17) throw InputError("task 17");
      return 0;
    });
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "task 17");
  }
  EXPECT_EQ(ran.load(), 50);
}

// Once SIGINT arrived no further task starts (a large sweep would otherwise start
// every remaining task only to stop it at its first check), and Interrupted follows.
TEST(RunEngine, NoTaskStartsOnceInterruptedAndInterruptedIsThrown) {
  install_interrupt_handlers();
  std::atomic<long> started{0};
  std::atomic<bool> raised{false};
  const std::function<int(long)> task = [&](long i) {
    ++started;
    if (i == 3 && !raised.exchange(true)) std::raise(SIGINT);  // once; the handler only sets the flag
    return static_cast<int>(i);
  };
  EXPECT_THROW(run_tasks<int>(1000, 1, task), Interrupted);
  EXPECT_EQ(started.load(), 4);  // tasks 0..3 on one thread, none after the signal
  test_hooks::reset_interrupt();
  EXPECT_EQ(run_tasks<int>(5, 1, task).size(), 5u);  // and a cleared flag runs everything again
  EXPECT_EQ(started.load(), 9);
}

TEST(RunEngine, ThreadsMustBeZeroOrBetweenOneAndTheMaximum) {
  EXPECT_EQ(resolve_threads(1), 1);
  EXPECT_EQ(resolve_threads(kMaxThreads), kMaxThreads);
  EXPECT_GE(resolve_threads(0), 1);
  for (int bad : {-1, -1000, kMaxThreads + 1}) {
    try {
      resolve_threads(bad);
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--threads"), std::string::npos);
    }
  }
}

Sweep tiny_sweep() {
  json s = load_json_file(test::source_path("sweeps/paper_straight_mc.json"));
  s["runs"] = 4;
  return sweep_from_json(s, test::source_path("sweeps"));
}

TEST(Journal, RowsRoundTripExactlyThroughTheText) {
  const Sweep s = tiny_sweep();
  RunMetrics m;
  m[Metric::iae] = 0.1 + 0.2;  // not short in decimal
  m[Metric::final_ep] = 1e-300;
  m[Metric::settling_time] = std::nan("");
  m[Metric::peak_tau_u] = INFINITY;  // not finite: null in the journal, NaN typed
  m[Metric::wall_seconds] = 3.0;     // not deterministic: not in the journal
  const RunDraw d = draw_run(s, 2);
  const JournalRow row = make_journal_row(s, 2, 1, d, RowStatus::ok, &m);
  EXPECT_TRUE(std::isnan(row.record.metrics[Metric::peak_tau_u]));
  EXPECT_TRUE(std::isnan(row.record.metrics[Metric::wall_seconds]));
  const JournalRow invalid = make_journal_row(s, 3, 0, draw_run(s, 3), RowStatus::invalid, nullptr);
  const std::string text = journal_text(s, {row, invalid}) + "1,smc,12";  // + a torn line
  const auto back = parse_journal(text, "j.csv", s);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].line, row.line);
  EXPECT_EQ(back[0].record.run, 2);
  EXPECT_EQ(back[0].record.config, 1u);
  EXPECT_EQ(back[0].record.status, RowStatus::ok);
  for (Metric k : journal_metrics()) {
    const double a = row.record.metrics[k], b = back[0].record.metrics[k];
    EXPECT_TRUE((std::isnan(a) && std::isnan(b)) || a == b) << metric_name(k);
  }
  EXPECT_EQ(back[0].record.metrics[Metric::iae], 0.1 + 0.2);
  EXPECT_EQ(back[1].record.status, RowStatus::invalid);
}

TEST(Journal, AMalformedFieldNamesFileLineAndColumn) {
  const Sweep s = tiny_sweep();
  RunMetrics m;
  m[Metric::iae] = 2.5;
  const JournalRow row = make_journal_row(s, 0, 0, draw_run(s, 0), RowStatus::ok, &m);
  auto expect_error = [&](const std::string& bad_line, const std::string& needle) {
    const std::string text = journal_text(s, {row}) + bad_line + "\n";
    try {
      parse_journal(text, "dir/runs.journal.csv", s);
      ADD_FAILURE() << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("dir/runs.journal.csv:3:"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  std::string l = row.line;
  const std::string iae = format_number(2.5);
  expect_error(l.replace(l.find("," + iae + ","), iae.size() + 2, ",2.5x,"), std::string("column ") + metric_name(Metric::iae));
  expect_error("0,binn_ntsm", "fields");
  l = row.line;
  expect_error(l.replace(l.find(",ok,"), 4, ",fine,"), "column status");
  l = row.line;
  expect_error("x" + l, "column run");
  l = row.line;
  expect_error(l.replace(0, 2, "9,"), "outside");
  EXPECT_THROW(parse_journal("run,config\n", "j", s), InputError);  // another sweep's header
}

TEST(Process, ArgumentsArePassedLiterallyAndExitStatusIsReported) {
  const std::string dir = (fs::temp_directory_path() / ("usvbench_proc_" + std::to_string(::getpid()))).string();
  fs::create_directories(dir);
  const std::string marker = dir + "/pwned";
  const std::string arg = "a \"b\" 'c' $(touch " + marker + ") `touch " + marker + "` ; touch " + marker + "\nz";
  run_program_checked({USVBENCH_PYTHON, "-c", "import sys; open(sys.argv[1], 'w').write(sys.argv[2])", dir + "/out", arg},
                      "test");
  EXPECT_EQ(test::slurp(dir + "/out"), arg);
  EXPECT_FALSE(fs::exists(marker));
  const ProgramExit e = run_program({USVBENCH_PYTHON, "-c", "import sys; sys.exit(3)"});
  EXPECT_TRUE(e.exited);
  EXPECT_EQ(e.exit_code, 3);
  EXPECT_FALSE(e.ok());
  try {
    run_program_checked({USVBENCH_PYTHON, "-c", "import sys; sys.exit(3)"}, "figures");
    FAIL();
  } catch (const std::runtime_error& err) {
    EXPECT_NE(std::string(err.what()).find("figures:"), std::string::npos);
    EXPECT_NE(std::string(err.what()).find("exit status 3"), std::string::npos) << err.what();
  }
  const ProgramExit k = run_program({USVBENCH_PYTHON, "-c", "import os, signal; os.kill(os.getpid(), signal.SIGKILL)"});
  EXPECT_FALSE(k.exited);
  EXPECT_EQ(k.signal, 9);
  EXPECT_THROW(run_program({dir + "/no_such_program"}), std::runtime_error);
  EXPECT_THROW(run_program({}), std::runtime_error);
  EXPECT_EQ(quote_argv({"/bin/x", "a b", "it's"}), "/bin/x 'a b' 'it'\\''s'");
}

}  // namespace
}  // namespace usv
