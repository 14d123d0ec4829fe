#include "core/data_dir.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <vector>

#include "core/io.hpp"
#include "core/params.hpp"

namespace usv {
namespace {

bool is_directory(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// A data folder holds scenarios/ (every layout below ships it).
bool is_data_dir(const std::string& p) { return is_directory(p + "/scenarios"); }

// The folder of the running executable, from /proc/self/exe (symlinks resolved
// by the kernel), so that the answer does not depend on the working directory
// or on argv[0].
std::string executable_dir() {
  std::vector<char> buf(4096);
  for (;;) {
    const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size());
    if (n < 0) throw_io_error("cannot read", "/proc/self/exe", errno);
    if (static_cast<std::size_t>(n) < buf.size()) {
      std::string exe(buf.data(), static_cast<std::size_t>(n));
      return exe.substr(0, exe.find_last_of('/'));
    }
    buf.resize(buf.size() * 2);
  }
}

// The absolute path without "..", for the messages and files that name it.
std::string canonical(const std::string& p) {
  char* r = ::realpath(p.c_str(), nullptr);
  if (!r) throw_io_error("cannot resolve", p, errno);
  std::string out(r);
  std::free(r);
  return out;
}

std::string find_data_dir() {
  if (const char* env = std::getenv("USVBENCH_DATA_DIR"); env && *env) {
    if (!is_data_dir(env))
      throw InputError(std::string("USVBENCH_DATA_DIR: ") + env + " is not a usvbench data folder (no scenarios/ in it)");
    return canonical(env);
  }
  const std::string exe = executable_dir();
  // BUILD/usvbench -> BUILD/share/usvbench, whose folders CMake links to the
  // source tree (cmake/install.cmake), so a build tree reads its checkout.
  // PREFIX/bin/usvbench -> PREFIX/share/usvbench (cmake --install, the .deb);
  // the same rule finds BUILD/share/usvbench from BUILD/tests/ and BUILD/benchmarks/.
  // The build tree's own folder comes first, so that a build folder placed
  // beside an installed share/usvbench still reads its checkout.
  const std::string candidates[] = {exe + "/share/usvbench", exe + "/../share/usvbench"};
  for (const auto& c : candidates)
    if (is_data_dir(c)) return canonical(c);
  throw IoError("cannot find the usvbench data folder (scenarios/, sweeps/, analysis/): looked in " + candidates[0] +
                " and " + candidates[1] + "; set USVBENCH_DATA_DIR to the installed share/usvbench");
}

}  // namespace

const std::string& data_dir() {
  // Decided once per process; a function-local static is initialised thread-safely.
  static const std::string dir = find_data_dir();
  return dir;
}

void check_data_dir_override() {
  if (const char* env = std::getenv("USVBENCH_DATA_DIR"); env && *env) data_dir();
}

std::string data_path(const std::string& rel) { return data_dir() + "/" + rel; }

}  // namespace usv
