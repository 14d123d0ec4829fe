// The base fixture of the end-to-end tests: a fresh folder per test (root_),
// removed afterwards, and run_cli(), which starts the real usvbench binary
// (through /bin/sh, every argument quoted, stdin from /dev/null, CI=1) and
// captures its exit code, stdout and stderr.
#pragma once

#include "test_paths.hpp"
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "test_util.hpp"

namespace usv::test {

struct CliResult {
  int exit_code = -1;
  std::string out, err;
};

class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = std::filesystem::temp_directory_path() /
            ("usvbench_" + std::string(info->test_suite_name()) + "_" + std::to_string(::getpid()) + "_" +
             std::to_string(counter++) + "_" + info->name());
    std::filesystem::remove_all(root_);
    std::filesystem::create_directories(root_);
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(root_, ec);
  }

  // `launcher` goes before the binary (e.g. "mpirun ... -n 2" with the binary "usvbench-mpi");
  // `env` before both (e.g. "USVBENCH_FAIL_WRITE=50").
  CliResult run_cli(const std::vector<std::string>& args, const std::string& env = "",
                    const std::string& launcher = "", const std::string& binary = USVBENCH_BINARY) {
    const std::filesystem::path o = root_ / "stdout.txt", e = root_ / "stderr.txt";
    std::string cmd = "CI=1 " + env + " " + launcher + " " + quote(binary);
    for (const auto& a : args) cmd += " " + quote(a);
    cmd += " >" + quote(o.string()) + " 2>" + quote(e.string()) + " </dev/null";
    const int rc = std::system(cmd.c_str());
    CliResult r;
    r.exit_code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    r.out = slurp(o.string());
    r.err = slurp(e.string());
    return r;
  }

  std::filesystem::path root_;
};

}  // namespace usv::test
