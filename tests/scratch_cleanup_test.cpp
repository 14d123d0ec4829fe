// Scratch files of the test process are removed when it ends. The helpers that are not the
// TempDirTest fixture (montecarlo_util.hpp, the MPI, cluster, reproduce and hardening tests)
// name their folders and files under the temporary folder "usvbench_<what>_<pid>..."; a global
// environment removes, after the last test of the process, every entry of the temporary folder
// whose name starts with "usvbench_" and holds this process's id as a whole "_<pid>" field.
// Without it every ctest run left about 1 400 folders in /tmp.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace {

namespace fs = std::filesystem;

// "usvbench_mc_full_4242", "usvbench_x_4242.json", "usvbench_a_4242_3_b" are of pid 4242;
// "usvbench_mc_full_42421" and "other_4242" are not.
bool is_scratch_of(const std::string& name, long pid) {
  if (name.rfind("usvbench_", 0) != 0) return false;
  const std::string field = "_" + std::to_string(pid);
  for (auto at = name.find(field); at != std::string::npos; at = name.find(field, at + 1)) {
    const auto end = at + field.size();
    if (end == name.size() || name[end] == '_' || name[end] == '.') return true;
  }
  return false;
}

void remove_scratch_in(const fs::path& dir, long pid) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (is_scratch_of(e.path().filename().string(), pid)) fs::remove_all(e.path(), ec);
}

class RemoveScratch final : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    const fs::path tmp = fs::temp_directory_path(ec);
    if (!ec) remove_scratch_in(tmp, static_cast<long>(::getpid()));
  }
};

const auto* const kRegistered = ::testing::AddGlobalTestEnvironment(new RemoveScratch);

TEST(ScratchCleanup, NamesOfThisProcessAreMatchedAsAWholeField) {
  EXPECT_TRUE(is_scratch_of("usvbench_mc_full_4242", 4242));
  EXPECT_TRUE(is_scratch_of("usvbench_mc_sweepfile_4242.json", 4242));
  EXPECT_TRUE(is_scratch_of("usvbench_Suite_4242_3_Name", 4242));
  EXPECT_FALSE(is_scratch_of("usvbench_mc_full_42421", 4242));
  EXPECT_FALSE(is_scratch_of("usvbench_mc_full_14242", 4242));
  EXPECT_FALSE(is_scratch_of("other_4242", 4242));
  EXPECT_FALSE(is_scratch_of("usvbench_mc_full", 4242));
}

TEST(ScratchCleanup, OnlyThisProcessesEntriesAreRemoved) {
  const long pid = static_cast<long>(::getpid());
  const fs::path dir = fs::temp_directory_path() / ("scratchtest_root_" + std::to_string(pid));
  fs::remove_all(dir);
  const fs::path mine = dir / ("usvbench_x_" + std::to_string(pid));
  const fs::path file = dir / ("usvbench_x_" + std::to_string(pid) + ".json");
  const fs::path other = dir / ("usvbench_x_" + std::to_string(pid) + "9");
  fs::create_directories(mine / "sub");
  std::ofstream(mine / "sub" / "f") << "x";
  std::ofstream(file) << "{}";
  fs::create_directories(other);
  remove_scratch_in(dir, pid);
  EXPECT_FALSE(fs::exists(mine));
  EXPECT_FALSE(fs::exists(file));
  EXPECT_TRUE(fs::exists(other));
  fs::remove_all(dir);
  ASSERT_NE(kRegistered, nullptr);
}

}  // namespace
