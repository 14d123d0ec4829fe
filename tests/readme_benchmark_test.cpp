// The README's benchmark verdict against the shipped result files it quotes
// (docs/benchmark/: verdicts.json, leaderboard.json, design.json of a
// `usvbench benchmark suites/paper.json` run). Every verdict cell is the
// file's verdict with its median paired difference as printed (%.3g), the
// mark of "not robust to tuning" is there exactly when the file says so,
// every leaderboard cell is the file's number (%.3g, P(rank 1) %.2f), and the
// sizes the README's sentence states are those of design.json.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "core/json_file.hpp"
#include "core/process.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

using test::slurp;
using test::source_path;

std::string g3(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

std::string f2(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

using test::trim;

// The README's text between the benchmark markers.
std::string section() {
  const std::string r = slurp(source_path("README.md"));
  const auto a = r.find("<!-- benchmark-verdict:begin -->"), b = r.find("<!-- benchmark-verdict:end -->");
  EXPECT_NE(a, std::string::npos);
  EXPECT_NE(b, std::string::npos);
  return a == std::string::npos || b == std::string::npos ? "" : r.substr(a, b - a);
}

// Table rows "| name | cell | ... |" whose first cell is one of `names`.
std::map<std::string, std::vector<std::string>> rows(const std::string& text, const std::vector<std::string>& names,
                                                     const std::string& first_header) {
  std::map<std::string, std::vector<std::string>> out;
  std::istringstream in(text);
  std::string line;
  bool in_table = false;
  while (std::getline(in, line)) {
    if (line.rfind("| " + first_header + " |", 0) == 0) {
      in_table = true;
      continue;
    }
    if (line.empty() || line[0] != '|') in_table = false;
    if (!in_table) continue;
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ls(line.substr(1, line.size() - 2));
    while (std::getline(ls, cell, '|')) cells.push_back(trim(cell));
    for (const auto& n : names)
      if (!cells.empty() && cells[0] == n) out[n] = cells;
  }
  return out;
}

TEST(ReadmeBenchmark, VerdictTableIsTheShippedVerdicts) {
  const json v = load_json_file(source_path("docs/benchmark/verdicts.json"));
  const json d = load_json_file(source_path("docs/benchmark/design.json"));
  std::vector<std::string> baselines, tasks;
  for (const auto& c : d["controllers"])
    if (c != d["proposed"]) baselines.push_back(c.get<std::string>());
  for (const auto& t : d["tasks"]) tasks.push_back(t["name"].get<std::string>());
  tasks.push_back("overall");
  const auto table = rows(section(), baselines, "baseline");
  ASSERT_EQ(table.size(), baselines.size());
  static const std::regex cell(R"(^(better|worse|n\.d\.)( \*)? \((-?[0-9.]+(e[-+]?[0-9]+)?)\)$)");
  int checked = 0;
  for (const auto& c : v["comparisons"]) {
    const std::string b = c["baseline"], t = c["task"];
    std::size_t col = 0;
    for (std::size_t i = 0; i < tasks.size(); ++i)
      if (tasks[i] == t) col = i + 1;
    ASSERT_GT(col, 0u) << t;
    const std::string& text = table.at(b).at(col);
    std::smatch m;
    ASSERT_TRUE(std::regex_match(text, m, cell)) << b << " " << t << ": " << text;
    const std::string verdict = c["verdict"];
    EXPECT_EQ(m[1].str(), verdict == "better" ? "better" : verdict == "worse" ? "worse" : "n.d.") << b << " " << t;
    EXPECT_EQ(m[2].matched, c["tuning"] == "not robust to tuning") << b << " " << t;
    EXPECT_EQ(m[3].str(), g3(c["median_difference"]["estimate"].get<double>())) << b << " " << t;
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(baselines.size() * tasks.size()));
}

TEST(ReadmeBenchmark, LeaderboardRowsAreTheShippedLeaderboard) {
  const json lb = load_json_file(source_path("docs/benchmark/leaderboard.json"));
  const json d = load_json_file(source_path("docs/benchmark/design.json"));
  std::vector<std::string> controllers;
  for (const auto& c : d["controllers"]) controllers.push_back(c.get<std::string>());
  const auto table = rows(section(), controllers, "controller");
  ASSERT_EQ(table.size(), controllers.size());
  for (const auto& r : lb["rows"]) {
    if (r["task"] != "overall") continue;
    const auto& cells = table.at(r["controller"].get<std::string>());
    ASSERT_EQ(cells.size(), 4u);
    EXPECT_EQ(cells[1], g3(r["median_score"]["estimate"].get<double>()));
    EXPECT_EQ(cells[2], g3(r["tuning_spread"]["min"].get<double>()) + " - " + g3(r["tuning_spread"]["max"].get<double>()));
    EXPECT_EQ(cells[3], f2(r["p_rank1"].get<double>()));
  }
}

// The sizes in the sentence: "<n> held-out draws per task", "<K> tuning seeds", "budget <B>", "<T> tasks".
TEST(ReadmeBenchmark, StatedSizesAreTheDesign) {
  const json d = load_json_file(source_path("docs/benchmark/design.json"));
  const std::string s = section();
  EXPECT_NE(s.find(std::to_string(d["tasks"][0]["heldout"]["draws"].get<long>()) + " held-out draws per task"), std::string::npos);
  EXPECT_NE(s.find(std::to_string(d["tuning_seeds"].size()) + " tuning seeds"), std::string::npos);
  EXPECT_NE(s.find("budget " + std::to_string(d["budget"].get<long>())), std::string::npos);
  EXPECT_NE(s.find(std::to_string(d["tasks"].size()) + " tasks"), std::string::npos);
  EXPECT_NE(s.find("profile `" + d["profile"]["name"].get<std::string>() + "`"), std::string::npos);
  EXPECT_NE(s.find(std::to_string(d["profile"]["train_draws"].get<long>()) + " training draws per task"), std::string::npos);
  EXPECT_NE(s.find("horizons x " + g3(d["profile"]["horizon_scale"].get<double>())), std::string::npos);
  EXPECT_NE(s.find("alpha " + g3(d["alpha"].get<double>())), std::string::npos);
  EXPECT_NE(s.find("Holm over the " + std::to_string(d["family"]["size"].get<long>()) + " comparisons"), std::string::npos);
}

// The whole section, the sentences "In words" included, is the generator's output on the
// shipped files: a hand edit, or files regenerated without the README, fails here.
TEST(ReadmeBenchmark, SectionIsTheGeneratorsOutputOnTheShippedFiles) {
  const std::string out = ::testing::TempDir() + "readme_benchmark_section.md";
  const ProgramExit e = run_program({"/usr/bin/python3", source_path("scripts/benchmark_readme.py"),
                                     source_path("docs/benchmark"), out});
  ASSERT_TRUE(e.ok()) << "benchmark_readme.py: " << e.describe();
  std::string generated = slurp(out);
  const auto end = generated.find("<!-- benchmark-verdict:end -->");
  ASSERT_NE(end, std::string::npos);
  EXPECT_EQ(section(), generated.substr(0, end));
  EXPECT_NE(generated.find("In words: overall,"), std::string::npos);
}

}  // namespace
}  // namespace usv
