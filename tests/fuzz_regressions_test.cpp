// Replays every input in fuzz/regressions/<harness>/ (crashes and contract
// violations the fuzzers found, plus the hostile tester's inputs) and the seed
// corpus through the same entry points the libFuzzer harnesses use: each must
// end in an InputError or a valid scenario.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include "fuzz/entry_points.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;

using Check = std::function<std::string(const std::uint8_t*, std::size_t)>;

int replay(const fs::path& dir, const Check& check) {
  int n = 0;
  if (!fs::exists(dir)) return 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string bytes = test::slurp(e.path().string());
    EXPECT_EQ(check(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), "") << e.path();
    ++n;
  }
  return n;
}

TEST(FuzzRegressions, ScenarioInputs) {
  EXPECT_GT(replay(test::source_path("fuzz/regressions/scenario"), fuzz::check_scenario_bytes), 0);
  EXPECT_GT(replay(test::source_path("scenarios"), fuzz::check_scenario_bytes), 0);
}

TEST(FuzzRegressions, SweepInputs) {
  EXPECT_GT(replay(test::source_path("fuzz/regressions/sweep"), fuzz::check_sweep_bytes), 0);
  EXPECT_GT(replay(test::source_path("sweeps"), fuzz::check_sweep_bytes), 0);
}

TEST(FuzzRegressions, TuneInputs) {
  EXPECT_GT(replay(test::source_path("fuzz/regressions/tune"), fuzz::check_tune_bytes), 0);
  EXPECT_GT(replay(test::source_path("tuning"), fuzz::check_tune_bytes), 0);
}

TEST(FuzzRegressions, OverrideInputs) {
  EXPECT_GT(replay(test::source_path("fuzz/regressions/override"), fuzz::check_override_bytes), 0);
  EXPECT_GT(replay(test::source_path("fuzz/corpus/override"), fuzz::check_override_bytes), 0);
}

}  // namespace
}  // namespace usv
