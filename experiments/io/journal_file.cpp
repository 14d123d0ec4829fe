#include "experiments/io/journal_file.hpp"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/io.hpp"
#include "experiments/io/output_dir.hpp"

namespace usv {

void create_journal(const std::string& path, const std::string& head) { write_file_atomic(path, head); }

void truncate_journal(const std::string& path, std::uint64_t bytes) {
  if (::truncate(path.c_str(), static_cast<off_t>(bytes)) != 0) throw_io_error("cannot truncate", path, errno);
}

std::size_t complete_length(std::string_view text) {
  const std::size_t nl = text.rfind('\n');
  return nl == std::string_view::npos ? 0 : nl + 1;
}

JournalFile::JournalFile(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw_io_error("cannot open", path, errno);
  struct stat st {};
  if (::fstat(fd_, &st) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw_io_error("cannot stat", path, err);
  }
  end_ = static_cast<std::uint64_t>(st.st_size);
}

JournalFile::~JournalFile() {
  if (fd_ >= 0) ::close(fd_);
}

void JournalFile::append(std::string_view line) {
  if (fd_ < 0) throw_io_error("cannot write", path_, EBADF);
  buf_.assign(line);
  buf_ += '\n';
  try {
    write_fd_all(fd_, buf_.data(), buf_.size(), path_);
  } catch (const IoError& e) {
    // Part of the line may be on disk: cut it off, so that the journal holds complete rows only.
    if (::ftruncate(fd_, static_cast<off_t>(end_)) != 0)
      throw IoError(std::string(e.what()) + "; and cannot cut the torn row off: " + std::strerror(errno));
    throw;
  }
  end_ += buf_.size();
}

void JournalFile::close() {
  if (fd_ < 0) return;
  const int fd = fd_;
  fd_ = -1;
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) {
    const int err = errno;
    ::close(fd);
    throw_io_error("cannot sync", path_, err);
  }
  if (::close(fd) != 0) throw_io_error("cannot close", path_, errno);
}

}  // namespace usv
