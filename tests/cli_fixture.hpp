// The CliTest fixture shared by cli_test.cpp and cli_hardening_test.cpp: runs
// the real usvbench binary in a fresh folder per test.
#pragma once

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "temp_dir_test.hpp"
#include "test_util.hpp"

namespace usv::clitest {

namespace fs = std::filesystem;

using test::CliResult;

inline std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_text(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary);
  out << s;
}

using test::quote;

// A fresh folder per test (root_), removed afterwards.
class CliTest : public test::TempDirTest {
 protected:
  CliResult run(const std::vector<std::string>& args, const std::string& env = "") { return run_cli(args, env); }

  // simulate <scenario> --out <fresh dir> --set ... ; the folder is returned in out_dir.
  CliResult simulate(const std::string& scenario, const std::vector<std::string>& sets, fs::path& out_dir) {
    out_dir = root_ / ("out" + std::to_string(runs_++));
    std::vector<std::string> args = {"simulate", scenario, "--out", out_dir.string()};
    for (const auto& s : sets) {
      args.push_back("--set");
      args.push_back(s);
    }
    return run(args);
  }

  static std::string paper(const char* name) { return test::source_path(std::string("scenarios/") + name + ".json"); }

  // A scenario file in the test folder.
  std::string scenario_file(const std::string& text) {
    const fs::path p = root_ / ("scenario" + std::to_string(files_++) + ".json");
    write_text(p, text);
    return p.string();
  }

  // Files (hidden ones included) directly in dir; empty if dir does not exist.
  static std::vector<std::string> files_in(const fs::path& dir) {
    std::vector<std::string> names;
    if (!fs::exists(dir)) return names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  // Bad input: exit 2, every needle in stderr, no file in the output folder.
  void expect_bad_input(const std::string& scenario, const std::vector<std::string>& sets,
                        const std::vector<std::string>& needles) {
    fs::path out;
    const CliResult r = simulate(scenario, sets, out);
    std::string what = scenario;
    for (const auto& s : sets) what += " --set " + s;
    EXPECT_EQ(r.exit_code, 2) << what << "\nstderr: " << r.err;
    for (const auto& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << what << "\nstderr: " << r.err;
    EXPECT_EQ(r.err.rfind("usvbench: error: ", 0), 0u) << what << "\nstderr: " << r.err;
    EXPECT_TRUE(files_in(out).empty()) << what << ": output folder has files";
  }

  int runs_ = 0, files_ = 0;
};

inline const char* kFast = "simulation.t_final=2";

}  // namespace usv::clitest
