// The held-out set of `tune` may not repeat the training draws:
// the same sweep written as another path (./ and ../), as an inline copy or as
// a copied file, with the same seed, is refused with exit 2 naming test.seed,
// and so is a set of scenarios equal to a training one; a different test seed
// is accepted. The ground is the draw itself (run_seed is a hash of seed and
// index, so equal seeds give equal draws and different seeds do not).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "analysis/metric_schema.hpp"
#include "core/json_file.hpp"
#include "experiments/tune/tune.hpp"
#include "temp_dir_test.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;

class HeldOutTest : public test::TempDirTest {
 protected:
  // A copy of the shipped sweep and its base scenario in root_/sweeps and root_/scenarios.
  void SetUp() override {
    TempDirTest::SetUp();
    fs::create_directories(root_ / "sweeps");
    fs::create_directories(root_ / "scenarios");
    fs::copy_file(test::source_path("sweeps/paper_straight_mc.json"), root_ / "sweeps/copy.json");
    fs::copy_file(test::source_path("scenarios/paper_straight.json"), root_ / "scenarios/paper_straight.json");
  }

  static json tune_file(const json& train_sweep, const json& test_sweep, int test_seed) {
    return {{"base", test::source_path("scenarios/paper_straight.json")},
            {"set", {{"simulation.t_final", 4}}},
            {"parameters", {{{"key", "controller.lambda1"}, {"low", 1e2}, {"high", 1e8}, {"scale", "log"}}}},
            {"objective", {{"terms", {{{"metric", metric_name(Metric::itae)}, {"weight", 1.0}}}}}},
            {"train", {{"sweep", train_sweep}, {"seed", 3}, {"draws", 2}}},
            {"test", {{"sweep", test_sweep}, {"seed", test_seed}, {"draws", 3}}}};
  }

  // The spellings of the same sweep as the training one (the training one is "sweeps/paper_straight_mc.json"
  // relative to the source tree, given to the reader with base_dir = the source tree).
  std::vector<json> aliases() const {
    return {json("./sweeps/../sweeps/paper_straight_mc.json"), load_json_file(test::source_path("sweeps/paper_straight_mc.json")),
            json((root_ / "sweeps/copy.json").string())};
  }

  std::string message_of(const std::function<void()>& f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(HeldOutTest, TuneRefusesEverySpellingOfTheTrainingSweepWithTheSameSeed) {
  const std::string src = test::source_path("");
  for (std::size_t i = 0; i < aliases().size(); ++i) {
    json a = aliases()[i];
    if (a.is_object()) a["base"] = test::source_path("scenarios/paper_straight.json");  // the inline copy's base
    const std::string m = message_of([&] { tune_from_json(tune_file("sweeps/paper_straight_mc.json", a, 3), src); });
    EXPECT_EQ(m.rfind("test.seed: ", 0), 0u) << i << ": " << m;
    EXPECT_NE(m.find("test draw 0"), std::string::npos) << i << ": " << m;
  }
  // The same sweep, the same seed, 3 test draws over 2 training draws: a partial overlap is refused too.
  EXPECT_NE(message_of([&] { tune_from_json(tune_file("sweeps/paper_straight_mc.json", "sweeps/paper_straight_mc.json", 3), src); }),
            "");
  // A different seed: accepted, with test draws other than the training ones.
  const TuneSpec s = tune_from_json(tune_file("sweeps/paper_straight_mc.json", "./sweeps/../sweeps/paper_straight_mc.json", 4), src);
  ASSERT_EQ(s.test.size(), 3u);
  EXPECT_NE(s.test[0].scenario, s.train[0].scenario);
}

TEST_F(HeldOutTest, TuneRefusesTestScenariosEqualToTrainingScenarios) {
  json j = tune_file("sweeps/paper_straight_mc.json", "sweeps/paper_straight_mc.json", 4);
  j["train"] = {{"scenarios", {{{"label", "a"}, {"set", {{"initial.eta.0", -40}}}}}}};
  j["test"] = {{"scenarios", {{{"label", "b"}, {"set", {{"initial.eta.1", 1}}}}, {{"label", "c"}, {"set", {{"initial.eta.0", -40.0}}}}}}};
  const std::string m = message_of([&] { tune_from_json(j, test::source_path("")); });
  EXPECT_EQ(m.rfind("test.scenarios.1.set: ", 0), 0u) << m;
  j["test"]["scenarios"][1]["set"]["initial.eta.0"] = -41;
  EXPECT_EQ(message_of([&] { tune_from_json(j, test::source_path("")); }), "");
}

// What a run does not depend on cannot make a held-out draw new: description, the spelling of a seed, and a
// tuned key (the tuner overwrites it with the candidate's value). Each of these test sets runs the training
// scenarios and is refused; a test set that differs in a key that changes the run (initial.eta.0) passes.
TEST_F(HeldOutTest, TuneRefusesTestSetsThatDifferFromTrainingOnlyInWhatCannotChangeTheRun) {
  const std::string src = test::source_path("");
  json j = tune_file("sweeps/paper_straight_mc.json", "sweeps/paper_straight_mc.json", 4);
  auto scenarios = [](const json& set) { return json{{"scenarios", {{{"label", "x"}, {"set", set}}}}}; };
  const std::vector<std::pair<json, json>> same_run = {
      {scenarios(json::object()), scenarios({{"description", "held out"}})},
      {scenarios({{"simulation.seed", 5}}), scenarios({{"simulation.seed", "5"}})},
      {scenarios(json::object()), scenarios({{"controller.lambda1", 12345.0}})},
  };
  for (std::size_t i = 0; i < same_run.size(); ++i) {
    j["train"] = same_run[i].first;
    j["test"] = same_run[i].second;
    const std::string m = message_of([&] { tune_from_json(j, src); });
    EXPECT_EQ(m.rfind("test.scenarios.0.set: ", 0), 0u) << i << ": " << m;
  }
  j["test"] = scenarios({{"description", "held out"}, {"initial.eta.0", -41}});
  EXPECT_EQ(message_of([&] { tune_from_json(j, src); }), "");

  // A sweep whose only variable is a tuned key or description, with the training seed: the same runs.
  const json tuned_var = {{"key", "controller.lambda1"}, {"distribution", "uniform"}, {"low", 1e3}, {"high", 1e4}};
  const json descr_var = {{"key", "description"}, {"distribution", "choice"}, {"values", {"a", "b"}}};
  const json tuned_other = {{"key", "controller.lambda1"}, {"distribution", "uniform"}, {"low", 2e3}, {"high", 3e4}};
  const json descr_other = {{"key", "description"}, {"distribution", "choice"}, {"values", {"c", "d", "e"}}};
  for (const auto& [var, other] : {std::pair{tuned_var, tuned_other}, std::pair{descr_var, descr_other}}) {
    const json sweep = {{"base", test::source_path("scenarios/paper_straight.json")},
                        {"configurations", {{{"name", "c"}}}},
                        {"variables", {var}}};
    j["train"] = {{"sweep", sweep}, {"seed", 3}, {"draws", 2}};
    j["test"] = {{"sweep", sweep}, {"seed", 3}, {"draws", 2}};
    j["test"]["sweep"]["variables"][0] = other;  // other values of the same key
    const std::string m = message_of([&] { tune_from_json(j, src); });
    EXPECT_EQ(m.rfind("test.seed: ", 0), 0u) << var.dump() << ": " << m;
    j["test"]["seed"] = 4;  // other run seeds: other runs
    EXPECT_EQ(message_of([&] { tune_from_json(j, src); }), "") << var.dump();
  }
}

}  // namespace
}  // namespace usv
