// No source file of the tree is longer than 300 lines (docs/architecture.md): a file that
// grows past that holds more than one concept and is split. Every .hpp/.cpp under the
// repository is counted, except hidden folders and build folders (those holding a
// CMakeCache.txt, wherever they are).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "test_paths.hpp"

namespace {

namespace fs = std::filesystem;

constexpr long kMaxLines = 300;

long lines_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return static_cast<long>(std::count(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>(), '\n'));
}

TEST(SourceSize, NoSourceFileIsOver300Lines) {
  const fs::path root(USVBENCH_SOURCE_DIR);
  int counted = 0;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    const fs::path& p = it->path();
    if (it->is_directory()) {
      if (p.filename().string().rfind('.', 0) == 0 || fs::exists(p / "CMakeCache.txt")) it.disable_recursion_pending();
      continue;
    }
    const std::string ext = p.extension().string();
    if (!it->is_regular_file() || (ext != ".hpp" && ext != ".cpp")) continue;
    ++counted;
    const long n = lines_of(p);
    EXPECT_LE(n, kMaxLines) << fs::relative(p, root).generic_string() << " has " << n << " lines";
  }
  EXPECT_GT(counted, 200) << "the walk found too few sources under " << root;
}

TEST(SourceSize, TheCountIsOfNewlines) {
  const fs::path p = fs::temp_directory_path() / ("usvbench_source_size_" + std::to_string(getpid()) + ".cpp");
  {
    std::ofstream(p) << "a\nb\nc\n";
  }
  EXPECT_EQ(lines_of(p), 3);
  fs::remove(p);
}

}  // namespace
