// No source file of the tree is longer than 300 lines (docs/architecture.md): a file that
// grows past that holds more than one concept and is split. Every C++ source or header under the
// repository is counted, except hidden folders and build folders (those holding a
// CMakeCache.txt, wherever they are).
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "test_paths.hpp"

namespace {

namespace fs = std::filesystem;

constexpr long kMaxLines = 300;

// Lines as an editor shows them: ended by \n, \r\n or a lone \r, and a last line without an end counts too.
long lines_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  long n = 0;
  for (std::size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n' || (text[i] == '\r' && (i + 1 == text.size() || text[i + 1] != '\n'))) ++n;
  if (!text.empty() && text.back() != '\n' && text.back() != '\r') ++n;
  return n;
}

bool is_source(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".hpp" || ext == ".cpp" || ext == ".h" || ext == ".cc" || ext == ".cxx" || ext == ".ipp";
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
    if (!it->is_regular_file() || !is_source(p)) continue;
    ++counted;
    const long n = lines_of(p);
    EXPECT_LE(n, kMaxLines) << fs::relative(p, root).generic_string() << " has " << n << " lines";
  }
  EXPECT_GT(counted, 200) << "the walk found too few sources under " << root;
}

TEST(SourceSize, LinesAreCountedAsAnEditorShowsThem) {
  const fs::path p = fs::temp_directory_path() / ("usvbench_source_size_" + std::to_string(getpid()) + ".cpp");
  const auto count = [&](const std::string& text) {
    std::ofstream(p, std::ios::binary) << text;
    return lines_of(p);
  };
  EXPECT_EQ(count("a\nb\nc\n"), 3);
  EXPECT_EQ(count("a\nb\nc"), 3);      // no end on the last line
  EXPECT_EQ(count("a\r\nb\r\nc\r\n"), 3);
  EXPECT_EQ(count("a\rb\rc\r"), 3);    // CR-only endings
  EXPECT_EQ(count(""), 0);
  fs::remove(p);
  EXPECT_TRUE(is_source("x.H"));
  EXPECT_TRUE(is_source("x.cc"));
  EXPECT_FALSE(is_source("x.py"));
}

}  // namespace
