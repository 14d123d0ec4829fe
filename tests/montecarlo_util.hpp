// Helpers of the Monte Carlo tests (montecarlo_test.cpp, montecarlo_merge_test.cpp):
// a fresh folder, a short sweep file, the options of an in-process sweep.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/json_file.hpp"
#include "experiments/montecarlo/montecarlo.hpp"
#include "test_util.hpp"

namespace usv::test {

namespace mc_fs = std::filesystem;

inline std::string fresh_dir(const std::string& name) {
  const std::string d = (mc_fs::temp_directory_path() / ("usvbench_mc_" + name + "_" + std::to_string(::getpid()))).string();
  mc_fs::remove_all(d);
  return d;
}

// A short sweep over all three sea-state families, model error and initial states.
inline std::string small_sweep_file() {
  json s = load_json_file(test::source_path("sweeps/paper_straight_mc.json"));
  s["runs"] = 6;
  s["configurations"] = json::array({s["configurations"][0], s["configurations"][1]});
  json base = load_json_file(test::source_path("scenarios/paper_straight.json"));
  base["simulation"]["t_final"] = 4;
  s["base"] = base;  // inline, 4 s runs
  const std::string path = fresh_dir("sweepfile") + ".json";
  std::ofstream(path) << s.dump(2);
  return path;
}

inline MonteCarloOptions options(const std::string& sweep, const std::string& out, int threads) {
  MonteCarloOptions o;
  o.sweep_path = sweep;
  o.out = out;
  o.threads = threads;
  o.figures = false;
  return o;
}

}  // namespace usv::test
