// The fixture of benchmark_analysis_test.cpp and benchmark_analysis_outputs_test.cpp: the
// statistics stage run on a synthetic benchmark folder (benchmark_fixture.hpp).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

#include "benchmark_fixture.hpp"
#include "experiments/benchmark/analysis.hpp"
#include "temp_dir_test.hpp"

namespace usv::test {

class BenchmarkAnalysis : public TempDirTest {
 protected:
  std::string run(const SyntheticBenchmark& b, const std::string& name = "bench") {
    const std::filesystem::path d = root_ / name;
    b.write(d);
    write_benchmark_analysis(d.string(), {false});
    return d.string();
  }
  static const json& comparison(const json& v, const std::string& baseline, const std::string& task) {
    for (const auto& c : v["comparisons"])
      if (c["baseline"] == baseline && c["task"] == task) return c;
    throw std::runtime_error("no comparison " + baseline + "/" + task);
  }
  static const json& board_row(const json& lb, const std::string& controller, const std::string& task) {
    for (const auto& r : lb["rows"])
      if (r["controller"] == controller && r["task"] == task) return r;
    throw std::runtime_error("no row " + controller + "/" + task);
  }
};

// Common random numbers: a draw effect shared by every controller, plus small own noise.
inline double crn(int t, int c, int s, int i, double shift) {
  return 5.0 + synthetic_normal(1, t, 0, i) + shift + 0.3 * synthetic_normal(2, t, c * 100 + s, i);
}

}  // namespace usv::test
