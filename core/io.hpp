// Checked file output: every write, flush, fsync and close is checked and a
// failure throws IoError with the system's reason (strerror), e.g.
// "cannot write out/.trajectory.csv.tmp123: No space left on device".
//
// Test seam: with USVBENCH_FAIL_WRITE=N in the environment (or
// test_hooks::fail_nth_write(N)), the N-th call of write_all() or write_fd_all()
// in the process fails as if the disk were full (ENOSPC); write_fd_all() first
// writes half of its bytes, as a disk that fills up in the middle of a row does.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>

namespace usv {

class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "<what> <path>: <strerror(err)>"
[[noreturn]] void throw_io_error(const std::string& what, const std::string& path, int err);

std::FILE* open_for_writing(const std::string& path, const char* mode = "wb");
void write_all(std::FILE* f, const char* data, std::size_t n, const std::string& path);
inline void write_all(std::FILE* f, const std::string& s, const std::string& path) {
  write_all(f, s.data(), s.size(), path);
}
// write(2) until all n bytes are written (EINTR retried), checked.
void write_fd_all(int fd, const char* data, std::size_t n, const std::string& path);
// fflush, fsync (if `sync`) and fclose, each checked; f is closed (and null) afterwards either way.
void close_file(std::FILE*& f, const std::string& path, bool sync = true);

namespace test_hooks {
// The n-th write from now fails with ENOSPC (0: none); overrides USVBENCH_FAIL_WRITE.
void fail_nth_write(long n);
}  // namespace test_hooks

}  // namespace usv
