#include "core/io.hpp"

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include <unistd.h>

namespace usv {

namespace {
long fail_at() {
  static const long n = [] {
    const char* e = std::getenv("USVBENCH_FAIL_WRITE");
    return e ? std::atol(e) : 0L;
  }();
  return n;
}
std::atomic<long> g_writes{0};
}  // namespace

void throw_io_error(const std::string& what, const std::string& path, int err) {
  throw IoError(what + " " + path + ": " + std::strerror(err));
}

std::FILE* open_for_writing(const std::string& path, const char* mode) {
  std::FILE* f = std::fopen(path.c_str(), mode);
  if (!f) throw_io_error("cannot create", path, errno);
  return f;
}

void write_all(std::FILE* f, const char* data, std::size_t n, const std::string& path) {
  if (const long k = fail_at(); k > 0 && ++g_writes == k) throw_io_error("cannot write", path, ENOSPC);
  errno = 0;
  if (n > 0 && std::fwrite(data, 1, n, f) != n) throw_io_error("cannot write", path, errno ? errno : EIO);
}

void close_file(std::FILE*& f, const std::string& path, bool sync) {
  if (!f) return;
  std::FILE* g = f;
  f = nullptr;
  int err = 0;
  const char* what = nullptr;
  if (std::fflush(g) != 0) err = errno, what = "cannot write";
  else if (sync && ::fsync(::fileno(g)) != 0 && errno != EINVAL && errno != EROFS) err = errno, what = "cannot sync";
  if (std::fclose(g) != 0 && !what) err = errno, what = "cannot close";
  if (what) throw_io_error(what, path, err ? err : EIO);
}

}  // namespace usv
