// The suite of benchmark_defects_test.cpp and benchmark_run_defects_test.cpp: one short task,
// two tuned controllers, and the helpers both files use.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "core/params.hpp"
#include "test_util.hpp"
#include "temp_dir_test.hpp"

namespace usv::test {

// One 2 s task on the straight path (its disturbance is the deterministic eq. 49), two controllers.
inline json tiny_suite(bool variables = true) {
  json j = {{"seed", 5},
            {"tasks", {{{"name", "straight"}, {"base", source_path("scenarios/paper_straight.json")}, {"horizon", 2},
                        {"set", {{"vessel.tau_u_max", 3e5}, {"vessel.tau_r_max", 2e6}}}}}},
            {"controllers",
             {{{"name", "binn_ntsm"}, {"type", "binn_ntsm"},
               {"parameters", {{{"key", "controller.lambda1"}, {"low", 1e3}, {"high", 1e6}, {"scale", "log"}}}}},
              {{"name", "smc"}, {"type", "smc"},
               {"parameters", {{{"key", "controller.k1s"}, {"low", 1e3}, {"high", 1e7}, {"scale", "log"}}}}}}},
            {"objective", {{"terms", {{{"metric", "itae"}, {"weight", 1.0}}}}}},
            {"optimizer", {{"algorithm", "LN_BOBYQA"}}},
            {"profiles", {{"quick", {{"budget", 1}, {"tuning_seeds", 1}, {"train_draws", 3}, {"heldout", 7}}},
                          {"full", {{"budget", 1}, {"tuning_seeds", 1}, {"train_draws", 1}, {"heldout", 7}}}}}};
  if (variables)
    j["variables"] = {{{"key", "model_error.m11"}, {"distribution", "uniform"}, {"low", -0.2}, {"high", 0.2}}};
  return j;
}

#define EXPECT_HAS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

using Defects = TempDirTest;

}  // namespace usv::test
