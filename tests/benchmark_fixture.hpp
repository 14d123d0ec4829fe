// Synthetic benchmark folders for the statistics stage's tests: design.json,
// tuning.json and per_draw.csv in the formats of
// experiments/benchmark/analysis.hpp, with scores and metrics given by
// functions, so a test knows the effects it put in.
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "analysis/metric_schema.hpp"
#include "core/params.hpp"

namespace usv::test {

struct SyntheticBenchmark {
  std::string proposed = "binn_ntsm";
  std::vector<std::string> controllers = {"binn_ntsm", "smc", "ntsm"};
  struct Task {
    std::string name;
    double weight;
    int heldout;
  };
  std::vector<Task> tasks = {{"straight", 1.0, 64}, {"circle", 2.0, 64}};
  std::vector<int> seeds = {1, 2};
  std::vector<int> chosen = {1, 1, 1};  // per controller: the chosen tuning seed's value
  double alpha = 0.05;
  bool forced = false;
  double smallest_p = 1e-9;  // design.json smallest_attainable_adjusted_p
  // score(task, controller, tuning seed value, draw)
  std::function<double(int, int, int, int)> score = [](int, int, int, int) { return 1.0; };
  std::function<bool(int, int, int, int)> diverged = [](int, int, int, int) { return false; };
  // metric value (NaN: empty cell); default: the score for every metric
  std::function<double(int, int, int, int, Metric)> metric = [](int, int, int, int, Metric) { return 1.0; };

  // The primary family: every baseline x (every task + overall).
  json family() const {
    json a = json::array();
    for (std::size_t c = 1; c < controllers.size(); ++c) {
      for (const auto& t : tasks) a.push_back({{"baseline", controllers[c]}, {"task", t.name}});
      a.push_back({{"baseline", controllers[c]}, {"task", "overall"}});
    }
    return a;
  }

  void write(const std::filesystem::path& dir) const {
    std::filesystem::create_directories(dir);
    json ts = json::array();
    for (const auto& t : tasks)
      ts.push_back({{"name", t.name}, {"weight", t.weight}, {"train", {{"draws", 2}, {"seeds", {7, 8}}}},
                    {"heldout", {{"draws", t.heldout}, {"seeds", json::array()}}}});
    const json fam = family();
    json d = {{"proposed", proposed}, {"controllers", controllers}, {"tasks", ts}, {"tuning_seeds", seeds},
              {"budget", 10}, {"alpha", alpha}, {"family", {{"primary", fam}, {"size", fam.size()}}},
              {"smallest_attainable_adjusted_p", smallest_p}, {"forced", forced}, {"normalisation", json::object()}};
    std::ofstream(dir / "design.json") << d.dump(2);
    json tu = json::object();
    for (std::size_t c = 0; c < controllers.size(); ++c) {
      json ss = json::array();
      for (int s : seeds)
        ss.push_back({{"seed", s}, {"train_score", 1.0}, {"evaluations", 10}, {"parameters", json::object()},
                      {"history", "tuned/" + controllers[c] + "/history_seed" + std::to_string(s) + ".csv"}});
      tu[controllers[c]] = {{"seeds", ss}, {"chosen_seed", chosen[c]}};
    }
    std::ofstream(dir / "tuning.json") << tu.dump(2);
    std::ofstream f(dir / "per_draw.csv");
    f << "task,split,draw,draw_seed,controller,tuning_seed,score";
    for (const auto& m : metric_schema()) f << "," << m.name;
    f << ",status\n";
    for (std::size_t t = 0; t < tasks.size(); ++t)
      for (std::size_t c = 0; c < controllers.size(); ++c)
        for (int s : seeds) {
          for (int i = 0; i < 2; ++i)  // training rows: skipped by the statistics stage
            f << tasks[t].name << ",train," << i << "," << 7 + i << "," << controllers[c] << "," << s << ",1e9"
              << std::string(metric_schema().size(), ',') << ",ok\n";
          for (int i = 0; i < tasks[t].heldout; ++i) {
            const int ti = static_cast<int>(t), ci = static_cast<int>(c);
            f << tasks[t].name << ",heldout," << i << "," << 1000 + i << "," << controllers[c] << "," << s << ","
              << format_number(score(ti, ci, s, i));
            for (const auto& m : metric_schema()) {
              const double v = metric(ti, ci, s, i, m.id);
              f << "," << (std::isnan(v) ? "" : format_number(v));
            }
            f << "," << (diverged(ti, ci, s, i) ? "diverged" : "ok") << "\n";
          }
        }
  }
};

// A deterministic standard normal per (a, b, c, d) for synthetic scores (Box-Muller on a hash).
inline double synthetic_normal(std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t d) {
  auto mix = [](std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
  };
  const std::uint64_t h = mix(a ^ mix(b ^ mix(c ^ mix(d))));
  const double u1 = (static_cast<double>(h >> 11) + 0.5) * 0x1.0p-53;
  const double u2 = (static_cast<double>(mix(h) >> 11) + 0.5) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

}  // namespace usv::test
