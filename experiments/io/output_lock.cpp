#include "experiments/io/output_lock.hpp"

#include "core/params.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/interrupt.hpp"
#include "core/io.hpp"
#include "experiments/io/output_dir.hpp"

namespace usv {

namespace fs = std::filesystem;

namespace {
long read_pid(int fd) {
  char buf[32] = {0};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return -1;
  long pid = 0;
  for (ssize_t i = 0; i < n && buf[i] >= '0' && buf[i] <= '9'; ++i) pid = pid * 10 + (buf[i] - '0');
  return pid > 0 ? pid : -1;
}
}  // namespace

OutputFolderBusy::OutputFolderBusy(const std::string& dir, long pid)
    : std::runtime_error("output folder " + dir + " is in use by another usvbench process" +
                         (pid > 0 ? " (PID " + std::to_string(pid) + ")" : std::string()) +
                         "; wait for it to finish or choose another --out"),
      pid_(pid) {}

// The delegated constructor has finished when refuse_other_results throws, so
// the destructor releases the lock.
OutputLock::OutputLock(const std::string& dir, ResultKind writes) : OutputLock(dir) {
  refuse_other_results(dir, writes);
}

OutputLock::OutputLock(const std::string& dir) : dir_(dir), path_((fs::path(dir) / kLockFileName).string()) {
  if (dir_.empty()) throw InputError("--out: the output folder must not be empty");
  std::error_code ec;
  created_dir_ = !fs::exists(dir_, ec);
  fs::create_directories(dir_, ec);
  if (ec) throw IoError("cannot create output folder " + dir_ + ": " + ec.message());
  if (created_dir_) dir_slot_ = register_temporary(dir_);
  try {
    for (;;) {
      fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
      if (fd_ < 0) throw_io_error("cannot create lock file", path_, errno);
      if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
        const int err = errno;
        const long pid = err == EWOULDBLOCK ? read_pid(fd_) : -1;
        ::close(fd_);
        fd_ = -1;
        if (err == EWOULDBLOCK) throw OutputFolderBusy(dir_, pid);
        throw_io_error("cannot lock", path_, err);
      }
      // The previous holder unlinks the file on release: retry if we locked an unlinked inode.
      struct stat a {}, b {};
      if (::fstat(fd_, &a) == 0 && ::stat(path_.c_str(), &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino)
        break;
      ::close(fd_);
      fd_ = -1;
    }
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
      const int err = errno;
      ::unlink(path_.c_str());
      ::close(fd_);
      fd_ = -1;
      throw_io_error("cannot write", path_, err);
    }
  } catch (...) {  // the destructor will not run
    if (fd_ >= 0) {  // locked, then failed (writing the PID): release and remove the lock file
      ::unlink(path_.c_str());
      ::close(fd_);
      fd_ = -1;
    }
    unregister_temporary(dir_slot_);
    if (created_dir_) ::rmdir(dir_.c_str());
    throw;
  }
  slot_ = register_temporary(path_);  // a forced exit on a signal removes it too
  remove_stale_temporaries(dir_);
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // while still holding the lock (see the retry above)
  unregister_temporary(slot_);
  ::close(fd_);
  unregister_temporary(dir_slot_);
  if (created_dir_) ::rmdir(dir_.c_str());  // only succeeds if nothing was written
}

}  // namespace usv
