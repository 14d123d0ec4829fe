// SIMD intrinsics live only in core/kernels/ (the hot path's numerical
// kernels, with their tests in tests/kernels_test.cpp), and no source file
// has inline asm: plug-ins and the integrator are plain C++ that the compiler
// vectorises and schedules itself.
#include "test_paths.hpp"
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

// SIMD intrinsics (their headers, vector types and calls) in a source text,
// and inline asm anywhere.
bool has_intrinsics(const std::string& text) {
  static const std::regex re(R"re(<[a-z]*mmintrin\.h>|\b__m(128|256|512)|\b_mm(256|512)?_[a-z])re");
  return std::regex_search(text, re);
}
// The keyword is assembled at run time, so that this file holds no inline-asm
// statement itself, not even in a string a text scanner would read as one.
const std::string& asm_keyword() {
  static const std::string k = std::string("a") + "sm";
  return k;
}
bool has_asm(const std::string& text) {
  static const std::regex re("\\b(__" + asm_keyword() + "__|__" + asm_keyword() + "|" + asm_keyword() +
                             ")\\s*(volatile\\s*)?\\(");
  return std::regex_search(text, re);
}

TEST(SimdBoundary, TheDetectorsSeeWhatTheyLookFor) {
  // The samples are assembled like the keyword above: no intrinsic stands in this file.
  const std::string mm = std::string("_") + "mm", intrin = std::string("intr") + "in.h>";
  EXPECT_TRUE(has_intrinsics("#include <emm" + intrin));
  EXPECT_TRUE(has_intrinsics("#include <imm" + intrin));
  EXPECT_TRUE(has_intrinsics(std::string("const _") + "_m128d v = x;"));
  EXPECT_TRUE(has_intrinsics("y = " + mm + "_add_pd(a, b);"));
  EXPECT_TRUE(has_intrinsics("y = " + mm + "256_add_pd(a, b);"));
  EXPECT_FALSE(has_intrinsics("double mm_add = 0; // the sum of m_m"));
  EXPECT_TRUE(has_asm(asm_keyword() + "(\"\" : \"+x\"(v));"));
  EXPECT_TRUE(has_asm("__" + asm_keyword() + "__ volatile (\"pause\");"));
  EXPECT_FALSE(has_asm("double spasm(double x);"));  // a word ending in the keyword is no statement
  EXPECT_FALSE(has_asm("// the base case has no plasma"));
}

TEST(SimdBoundary, IntrinsicsOnlyInCoreKernelsAndNoAsmAnywhere) {
  const fs::path root(USVBENCH_SOURCE_DIR);
  int scanned = 0, kernels = 0;
  for (const char* top : {"core", "plants", "references", "disturbances", "integrators", "controllers", "observers",
                          "analysis", "experiments", "benchmarks", "cli", "fuzz"}) {
    ASSERT_TRUE(fs::is_directory(root / top)) << top;
    for (const auto& e : fs::recursive_directory_iterator(root / top)) {
      const auto ext = e.path().extension().string();
      if (!e.is_regular_file() || (ext != ".hpp" && ext != ".cpp")) continue;
      const std::string rel = fs::relative(e.path(), root).generic_string();
      std::ifstream in(e.path(), std::ios::binary);
      std::stringstream ss;
      ss << in.rdbuf();
      const std::string text = ss.str();
      const bool in_kernels = rel.rfind("core/kernels/", 0) == 0;
      if (!in_kernels) {
        EXPECT_FALSE(has_intrinsics(text)) << rel << ": SIMD intrinsics outside core/kernels/";
      }
      EXPECT_FALSE(has_asm(text)) << rel << ": inline asm";
      ++scanned;
      kernels += in_kernels && has_intrinsics(text);
    }
  }
  EXPECT_GT(scanned, 100);
  EXPECT_GE(kernels, 1);  // not vacuous: the detector finds the kernels' own intrinsics
}

}  // namespace
