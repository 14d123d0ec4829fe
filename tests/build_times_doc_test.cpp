// The set-up and build times that docs/performance.md quotes, against the files that
// scripts/build_time.sh and scripts/fresh_machine.sh wrote (docs/performance/build_*.json):
// every figure the section gives is the file's, formatted as the section writes it, and the
// targets the section says are met hold in the files (first command at most 3 minutes on a
// fresh machine, the usvbench target at most 90 s there, second command at most 10 minutes).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "core/json_file.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

using test::slurp;
using test::source_path;

json shipped(const std::string& name) { return load_json_file(source_path("docs/performance/" + name)); }

// 160.6 -> "2 min 41 s", 59.4 -> "59 s" (whole seconds, rounded).
std::string minutes(double seconds) {
  const long s = std::lround(seconds);
  if (s < 60) return std::to_string(s) + " s";
  return std::to_string(s / 60) + " min " + std::to_string(s % 60) + " s";
}

std::string one_decimal(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", x);
  return buf;
}

double part_seconds(const json& r, const std::string& starts_with) {
  for (const auto& p : r.at("parts"))
    if (p.at("command").get<std::string>().rfind(starts_with, 0) == 0) return p.at("seconds").get<double>();
  ADD_FAILURE() << "no part starting with " << starts_with;
  return NAN;
}

// The section of docs/performance.md between its heading and the next one.
std::string performance_section() {
  const std::string doc = slurp(source_path("docs/performance.md"));
  const auto a = doc.find("## Set-up and build time");
  EXPECT_NE(a, std::string::npos);
  const auto b = doc.find("\n## ", a + 1);
  return doc.substr(a, b == std::string::npos ? std::string::npos : b - a);
}

#define EXPECT_QUOTED(text) EXPECT_NE(performance_section().find(text), std::string::npos) << "docs/performance.md lacks: " << (text)

TEST(BuildTimesDoc, TheFormatsAreTheSections) {
  EXPECT_EQ(minutes(160.6), "2 min 41 s");
  EXPECT_EQ(minutes(59.4), "59 s");
  EXPECT_EQ(minutes(600.0), "10 min 0 s");
  EXPECT_EQ(one_decimal(73.94), "73.9");
}

TEST(BuildTimesDoc, EachFileIsTheCommandItNamesOnItsCommit) {
  const std::string readme = slurp(source_path("README.md"));
  for (const char* f : {"build_first_fresh.json", "build_second_fresh.json", "build_first_here.json"}) {
    const json r = shipped(f);
    EXPECT_NE(readme.find("    " + r.at("readme_command").get<std::string>() + "\n"), std::string::npos)
        << f << ": not the README's command today";
    double sum = 0;
    for (const auto& p : r.at("parts")) sum += p.at("seconds").get<double>();
    EXPECT_NEAR(sum, r.at("total_seconds").get<double>(), 0.11) << f;
    EXPECT_EQ(r.at("commit").get<std::string>().size(), 40u) << f;
  }
  // The fresh roots installed packages; this machine had them all.
  EXPECT_FALSE(shipped("build_first_fresh.json").at("bootstrap_installed").empty());
  EXPECT_FALSE(shipped("build_second_fresh.json").at("bootstrap_installed").empty());
  EXPECT_TRUE(shipped("build_first_here.json").at("bootstrap_installed").empty());
}

TEST(BuildTimesDoc, FirstCommandOnAFreshMachine) {
  const json r = shipped("build_first_fresh.json");
  const double total = r.at("total_seconds").get<double>();
  const double build = part_seconds(r, "cmake --build build -j2 --target usvbench");
  EXPECT_QUOTED("**" + minutes(total) + "**");
  EXPECT_QUOTED(one_decimal(part_seconds(r, "bash scripts/bootstrap.sh")) + " s");
  EXPECT_QUOTED(one_decimal(build) + " s");
  EXPECT_QUOTED(one_decimal(part_seconds(r, "./build/usvbench reproduce")) + " s");
  EXPECT_QUOTED(one_decimal(r.at("build_step_seconds_sum").get<double>()) + " s");
  for (std::size_t i = 0; i < 8; ++i)  // the table of the slowest steps
    EXPECT_QUOTED("| " + one_decimal(r.at("slowest_steps").at(i).at("seconds").get<double>()) + " |");
  EXPECT_LE(total, 180.0) << "the section says the 3-minute target is met";
  EXPECT_LE(build, 90.0) << "the section says the 90 s target is met";
}

TEST(BuildTimesDoc, SecondCommandOnAFreshMachine) {
  const json r = shipped("build_second_fresh.json");
  const double total = r.at("total_seconds").get<double>();
  EXPECT_QUOTED("**" + minutes(total) + "**");
  EXPECT_QUOTED(one_decimal(part_seconds(r, "bash scripts/bootstrap.sh --test")) + " s");
  EXPECT_QUOTED(one_decimal(part_seconds(r, "cmake --build build -j2")) + " s");
  EXPECT_QUOTED(one_decimal(part_seconds(r, "ctest")) + " s");
  EXPECT_LE(total, 600.0) << "the section says the 10-minute target is met";
}

TEST(BuildTimesDoc, TheUsvbenchTargetOnThisMachineBeforeAndAfter) {
  const json here = shipped("build_first_here.json"), before = shipped("build_first_before.json");
  for (const json* r : {&here, &before}) {
    EXPECT_QUOTED(one_decimal(part_seconds(*r, "cmake --build build -j2 --target usvbench")) + " s");
    EXPECT_QUOTED(one_decimal(r->at("build_step_seconds_sum").get<double>()) + " s");
    EXPECT_QUOTED(r->at("commit").get<std::string>().substr(0, 7));
  }
}

}  // namespace
}  // namespace usv
