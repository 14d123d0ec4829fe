// Messages and leftovers of a hostile round: a FIFO given to --replay or to
// merge as a shard folder is bad input naming the option (exit 2, not 6 or an
// unclear open error); an array index that is not written in digits
// (waypoints.1e0.0) says the index must be a non-negative integer; a new
// montecarlo that cannot write its first files (a full disk) leaves no
// sweep.json or shard.json behind.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include "cli_process.hpp"

namespace usv::clitest {
namespace {

TEST_F(CliTest, AFifoAsReplayFolderOrMergeShardIsBadInputNamingTheOption) {
  const fs::path fifo = root_ / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const CliResult r = run({"montecarlo", "--replay", fifo.string(), "--run", "0"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--replay: " + fifo.string() + " is not a folder (a FIFO)"), std::string::npos) << r.err;
  const CliResult missing = run({"montecarlo", "--replay", (root_ / "none").string(), "--run", "0"});
  EXPECT_EQ(missing.exit_code, 2) << missing.err;
  EXPECT_NE(missing.err.find("does not exist"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(root_ / "none"));
  const CliResult m = run({"merge", fifo.string(), "--out", (root_ / "merged").string(), "--no-figures"});
  EXPECT_EQ(m.exit_code, 2) << m.err;
  EXPECT_NE(m.err.find("merge: shard folder: " + fifo.string() + " is not a folder (a FIFO)"), std::string::npos)
      << m.err;
  EXPECT_FALSE(fs::exists(root_ / "merged"));
}

TEST_F(CliTest, AnArrayIndexNotWrittenInDigitsMustBeANonNegativeInteger) {
  for (const char* index : {"1e0", "-1", "+1", "0x1"}) {
    const std::string set = std::string("reference.waypoints.") + index + ".0=5";
    const CliResult r = run({"simulate", paper("waypoints"), "--set", set, "--out", (root_ / "w").string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(std::string("index \"") + index + "\" of reference.waypoints." + index +
                         ".0 must be a non-negative integer"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(root_ / "w"));
  }
  const CliResult r = run({"simulate", paper("waypoints"), "--set", "reference.waypoints.9.0=5", "--out",
                           (root_ / "w").string()});
  EXPECT_NE(r.err.find("index 9 of reference.waypoints.9.0 out of range (the array has 6 entries)"), std::string::npos)
      << r.err;
}

TEST_F(CliTest, AMontecarloThatCannotWriteItsFirstFilesLeavesNothingBehind) {
  const std::string sw = tiny_sweep(root_, 2, 0.2);
  // The first checked writes of a new sweep: sweep.json, shard.json, the journal's header.
  for (int n = 1; n <= 3; ++n) {
    const fs::path out = root_ / ("full" + std::to_string(n));
    const CliResult r = run({"montecarlo", sw, "--out", out.string(), "--no-figures"},
                            "USVBENCH_FAIL_WRITE=" + std::to_string(n));
    EXPECT_EQ(r.exit_code, 6) << n << ": " << r.err;
    EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << n << ": left " << (fs::exists(out) ? files_in(out).size() : 0) << " files";
  }
}

}  // namespace
}  // namespace usv::clitest
