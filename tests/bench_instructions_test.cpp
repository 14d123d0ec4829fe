// Instructions per closed-loop derivative (benchmarks/bench_instructions.*): the
// callgrind totals are read from both line forms, the per-derivative division
// is the documented one, and, where valgrind runs the real binary, the count is
// the same over two different horizon differences (start-up cancels, the cost is
// linear in the horizon) and in the range of scripts/instructions.sh's figures.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <unistd.h>

#include "benchmarks/bench_instructions.hpp"
#include "test_paths.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;

std::string write_tmp(const std::string& name, const std::string& text) {
  const std::string p = (fs::temp_directory_path() / (name + std::to_string(::getpid()))).string();
  std::ofstream(p) << text;
  return p;
}

TEST(BenchInstructions, ReadsTheSummaryOrTotalsLineOfCallgrind) {
  const std::string a = write_tmp("usv_cg_summary", "version: 1\ncmd: x\nevents: Ir\nfn=main\n3 7\nsummary: 123456789\n");
  EXPECT_EQ(callgrind_total(a), 123456789LL);
  const std::string b = write_tmp("usv_cg_totals", "events: Ir\nfn=f\n1 2\ntotals: 42\n");
  EXPECT_EQ(callgrind_total(b), 42LL);
  const std::string c = write_tmp("usv_cg_none", "events: Ir\nfn=f\n1 2\n");
  EXPECT_THROW(callgrind_total(c), std::runtime_error);
  EXPECT_THROW(callgrind_total(c + ".missing"), std::runtime_error);
  for (const auto& p : {a, b, c}) fs::remove(p);
}

TEST(BenchInstructions, PerDerivativeIsTheDifferenceOverFourDerivativesPerStep) {
  InstructionOptions o;
  o.t1 = 2;
  o.t2 = 4;
  o.dt = 1e-3;  // 2000 extra steps, 8000 derivatives
  EXPECT_DOUBLE_EQ(instructions_per_derivative(1000000, 1000000 + 8000 * 1150, o), 1150.0);
  o.t2 = 2;
  EXPECT_THROW(instructions_per_derivative(0, 1, o), std::invalid_argument);
}

TEST(BenchInstructions, CallgrindCountIsLinearInTheHorizon) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "valgrind does not run AddressSanitizer builds";
#endif
  const std::string valgrind = find_valgrind();
  if (valgrind.empty()) GTEST_SKIP() << "valgrind not installed";
  if (::access(USVBENCH_BINARY, X_OK) != 0) GTEST_SKIP() << "no " << USVBENCH_BINARY;
  const BenchConfig binn{"binn_ntsm", "binn", "neso"};
  InstructionOptions a;
  a.t1 = 0.2;
  a.t2 = 0.4;
  InstructionOptions b = a;
  b.t2 = 0.6;
  const double per_a = count_derivative_instructions(valgrind, USVBENCH_BINARY, binn, a);
  const double per_b = count_derivative_instructions(valgrind, USVBENCH_BINARY, binn, b);
  EXPECT_NEAR(per_a, per_b, 0.02 * per_b) << per_a << " vs " << per_b;
  // scripts/instructions.sh counts 1151 for this configuration in a Release build; an
  // unoptimised build costs several times that, so only the order of magnitude is fixed.
  EXPECT_GT(per_b, 300.0);
  EXPECT_LT(per_b, 30000.0);
}

}  // namespace
}  // namespace usv
