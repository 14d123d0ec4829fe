// The up-front check of a tune's parameter space catches a continuous range
// whose bounds are valid while values next to a bound are not: a key whose
// valid set is "0 or at least simulation.dt" (vessel.actuator_time_constant)
// over [0, 1] is refused before the first evaluation (exit 2 naming the key,
// no output folder), where it used to abort after evaluations. The ground:
// the scenario validator itself refuses a value inside the range (dt / 2).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "analysis/metric_schema.hpp"
#include "core/json_file.hpp"
#include "experiments/sim/scenario.hpp"
#include "experiments/tune/tune.hpp"
#include "temp_dir_test.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;

class TuneSpaceTest : public test::TempDirTest {
 protected:
  static json tune_over(double low, double high) {
    return {{"base", test::source_path("scenarios/paper_straight.json")},
            {"set", {{"simulation.t_final", 2}}},
            {"parameters", {{{"key", "vessel.actuator_time_constant"}, {"low", low}, {"high", high}, {"start", low}}}},
            {"objective", {{"terms", {{{"metric", metric_name(Metric::itae)}, {"weight", 1.0}}}}}},
            {"optimizer", {{"budget", 30}}}};
  }
};

TEST_F(TuneSpaceTest, ARangeWithInvalidValuesNextToAValidBoundIsRefusedBeforeAnyEvaluation) {
  json base = load_json_file(test::source_path("scenarios/paper_straight.json"));
  const double dt = build_scenario(base).sim.dt;
  base["vessel"]["actuator_time_constant"] = dt / 2;  // inside [0, 1], below dt: invalid by the validator
  EXPECT_THROW(build_scenario(base), InputError);

  const fs::path f = root_ / "tune.json";
  std::ofstream(f) << tune_over(0, 1).dump(2);
  const auto r = run_cli({"tune", f.string(), "--out", (root_ / "out").string(), "--threads", "1", "--no-figures"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  for (const char* n : {"parameters.0 (vessel.actuator_time_constant = ", "inside the range",
                        "vessel.actuator_time_constant: must be 0 (no lag) or at least simulation.dt"})
    EXPECT_NE(r.err.find(n), std::string::npos) << n << " in:\n" << r.err;
  EXPECT_FALSE(fs::exists(root_ / "out")) << "output folder created";

  // A range inside the valid set is accepted: [dt, 1] and [2 dt, 1].
  for (double low : {dt, 2 * dt}) EXPECT_NO_THROW(tune_from_json(tune_over(low, 1), test::source_path(""))) << low;
}

}  // namespace
}  // namespace usv
