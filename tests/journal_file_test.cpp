// The journal primitive (experiments/io/journal_file.hpp): rows are written
// whole or not at all. A write that fails part-way (the injected ENOSPC of
// core/io.hpp writes half the row first, as a filling disk does) leaves the
// journal at its last complete row and names the file and the reason; on a real
// full file system (a tiny tmpfs, when the tests run as root, as in CI) the
// journal ends with a complete row. `usvbench tune` on a full disk: exit 6 with
// errno and a journal that --resume accepts.
#include <gtest/gtest.h>

#include <sys/mount.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "core/io.hpp"
#include "experiments/io/journal_file.hpp"
#include "temp_dir_test.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;

class JournalFileTest : public test::TempDirTest {
 protected:
  void TearDown() override {
    test_hooks::fail_nth_write(0);
    TempDirTest::TearDown();
  }
};

TEST(JournalText, CompleteLengthEndsAtTheLastNewline) {
  EXPECT_EQ(complete_length(""), 0u);
  EXPECT_EQ(complete_length("head"), 0u);
  EXPECT_EQ(complete_length("head\n"), 5u);
  EXPECT_EQ(complete_length("head\nrow,1\nro"), 11u);
}

TEST_F(JournalFileTest, AFailedAppendLeavesNoTornRowNamesTheFileAndTheNextAppendContinues) {
  const std::string path = (root_ / "j.csv").string();
  create_journal(path, "a,b\n");
  JournalFile j(path);
  j.append("1,one");
  j.append("2,two");
  test_hooks::fail_nth_write(1);  // the next write writes half of "3,three-three\n", then ENOSPC
  try {
    j.append("3,three-three");
    FAIL() << "the append did not fail";
  } catch (const IoError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find("No space left on device"), std::string::npos) << m;
  }
  EXPECT_EQ(test::slurp(path), "a,b\n1,one\n2,two\n");
  j.append("4,four");
  j.close();
  EXPECT_EQ(test::slurp(path), "a,b\n1,one\n2,two\n4,four\n");
}

TEST_F(JournalFileTest, AFailedHeaderLeavesNoJournal) {
  const std::string path = (root_ / "j.csv").string();
  test_hooks::fail_nth_write(1);
  EXPECT_THROW(create_journal(path, "a,b\n"), IoError);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(fs::is_empty(root_));  // nor its temporary
}

TEST_F(JournalFileTest, TruncateCutsATornLastLine) {
  const std::string path = (root_ / "j.csv").string();
  create_journal(path, "a,b\n1,one\n2,tw");
  const std::string text = test::slurp(path);
  truncate_journal(path, complete_length(text));
  EXPECT_EQ(test::slurp(path), "a,b\n1,one\n");
}

// A tmpfs of `bytes` mounted on `dir` for the test (root only; unmounted at the end).
struct TinyFs {
  TinyFs(const fs::path& dir, long bytes) : dir_(dir) {
    fs::create_directories(dir);
    ok = ::geteuid() == 0 &&
         ::mount("tmpfs", dir.c_str(), "tmpfs", 0, ("size=" + std::to_string(bytes)).c_str()) == 0;
  }
  bool grow(long bytes) {
    return ::mount("tmpfs", dir_.c_str(), "tmpfs", MS_REMOUNT, ("size=" + std::to_string(bytes)).c_str()) == 0;
  }
  ~TinyFs() {
    if (ok) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  bool ok = false;
  fs::path dir_;
};

TEST_F(JournalFileTest, OnARealFullFileSystemTheJournalEndsWithACompleteRow) {
  TinyFs tiny(root_ / "tiny", 16 * 1024);
  if (!tiny.ok) GTEST_SKIP() << "needs root to mount a tmpfs (CI runs as root); the injected failure above covers it";
  const std::string path = (root_ / "tiny" / "j.csv").string();
  create_journal(path, "head\n");
  JournalFile j(path);
  const std::string row(99, 'x');  // 100 bytes with '\n': 4096 is not a multiple, so a row tears at a page end
  long rows = 0;
  try {
    for (; rows < 10000; ++rows) j.append(row);
    FAIL() << "a 16 KiB file system took 1 MB";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
  EXPECT_GT(rows, 10);
  EXPECT_EQ(fs::file_size(path), 5u + 100u * static_cast<std::uintmax_t>(rows));
}

// `usvbench tune` on a full disk: exit 6 naming the journal and the reason, no
// temporaries, and a journal that --resume accepts (it replays every row).
class TuneFullDiskTest : public test::TempDirTest {
 protected:
  std::string tune_file(long budget) {
    const json j = {
        {"base", test::source_path("scenarios/paper_straight.json")},
        {"set", {{"simulation.t_final", 2}}},
        {"parameters",
         {{{"key", "controller.lambda1"}, {"low", 1e2}, {"high", 1e8}, {"scale", "log"}},
          {{"key", "controller.lambda2"}, {"low", 1e2}, {"high", 1e9}, {"scale", "log"}}}},
        {"objective", {{"terms", {{{"metric", "itae"}, {"weight", 1.0}}}}}},
        {"optimizer", {{"budget", budget}, {"seed", 3}}}};
    const fs::path p = root_ / "tune.json";
    std::ofstream(p) << j.dump(2);
    return p.string();
  }
  // The journal's rows (after its two head lines), checking that it ends with a complete row.
  static long journal_rows(const fs::path& journal) {
    if (!fs::exists(journal)) return 0;
    const std::string text = test::slurp(journal.string());
    EXPECT_TRUE(text.empty() || text.back() == '\n') << "torn last row: ..." << text.substr(text.size() - 40);
    const auto n = static_cast<long>(test::lines(text).size());
    return n >= 2 ? n - 2 : 0;
  }
  void expect_exit6_then_resume(const fs::path& out, const std::string& f, const test::CliResult& r,
                                const std::function<void()>& make_room) {
    EXPECT_EQ(r.exit_code, 6) << r.err;
    EXPECT_NE(r.err.find("tune.journal.csv"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
    for (const auto& e : fs::directory_iterator(out))
      EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
    const long rows = journal_rows(out / "tune.journal.csv");
    make_room();
    const test::CliResult again = run_cli({"tune", f, "--out", out.string(), "--no-figures", "--resume"});
    ASSERT_EQ(again.exit_code, 0) << again.err;
    EXPECT_NE(again.out.find("(" + std::to_string(rows) + " from the journal)"), std::string::npos) << again.out;
  }
};

TEST_F(TuneFullDiskTest, AnInjectedFullDiskMidRowIsExit6AndResumable) {
  const std::string f = tune_file(12);
  const fs::path out = root_ / "out";
  // Write 1 is the journal's head, writes 2-4 its first rows; the 5th tears the 4th row.
  const test::CliResult r = run_cli({"tune", f, "--out", out.string(), "--no-figures"}, "USVBENCH_FAIL_WRITE=5");
  EXPECT_EQ(journal_rows(out / "tune.journal.csv"), 3);
  expect_exit6_then_resume(out, f, r, [] {});
}

TEST_F(TuneFullDiskTest, ARealFullDiskIsExit6AndResumable) {
  const std::string f = tune_file(150);
  for (long pages : {1L, 2L, 3L}) {  // the lock file takes one page; then 0, 4096 or 8192 bytes for the journal
    SCOPED_TRACE(pages);
    const fs::path out = root_ / ("tiny" + std::to_string(pages));
    TinyFs tiny(out, pages * 4096);
    if (!tiny.ok) GTEST_SKIP() << "needs root to mount a tmpfs (CI runs as root); the injected failure covers it";
    const test::CliResult r = run_cli({"tune", f, "--out", out.string(), "--no-figures"});
    expect_exit6_then_resume(out, f, r, [&] { ASSERT_TRUE(tiny.grow(4 << 20)); });
  }
}

}  // namespace
}  // namespace usv
