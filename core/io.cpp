#include "core/io.hpp"

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include <unistd.h>

namespace usv {

namespace {
std::atomic<long> g_fail_at{-1};  // -1: not read from the environment yet
std::atomic<long> g_writes{0};
long fail_at() {
  long n = g_fail_at.load();
  if (n < 0) {
    const char* e = std::getenv("USVBENCH_FAIL_WRITE");
    long want = e ? std::atol(e) : 0L;
    if (!g_fail_at.compare_exchange_strong(n, want)) want = n;
    return want;
  }
  return n;
}
// True when this write is the one the seam fails.
bool seam_fails() {
  const long k = fail_at();
  return k > 0 && ++g_writes == k;
}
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
  if (seam_fails()) throw_io_error("cannot write", path, ENOSPC);
  errno = 0;
  if (n > 0 && std::fwrite(data, 1, n, f) != n) throw_io_error("cannot write", path, errno ? errno : EIO);
}

void write_fd_all(int fd, const char* data, std::size_t n, const std::string& path) {
  if (seam_fails()) {
    const ssize_t half = ::write(fd, data, n / 2);
    (void)half;
    throw_io_error("cannot write", path, ENOSPC);
  }
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) throw_io_error("cannot write", path, w < 0 ? errno : EIO);
    data += w;
    n -= static_cast<std::size_t>(w);
  }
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

namespace test_hooks {
void fail_nth_write(long n) {
  g_writes = 0;
  g_fail_at = n;
}
}  // namespace test_hooks

}  // namespace usv
