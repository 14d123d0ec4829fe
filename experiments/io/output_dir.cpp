#include "experiments/io/output_dir.hpp"
#include "experiments/io/atomic_file.hpp"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include "core/interrupt.hpp"
#include "core/io.hpp"

namespace usv {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kChunk = std::size_t{1} << 20;  // AtomicFileWriter's buffer

void write_file(const std::string& path, const std::string& text) {
  std::FILE* f = open_for_writing(path);
  try {
    write_all(f, text, path);
    close_file(f, path, true);
  } catch (...) {
    if (f) std::fclose(f);
    throw;
  }
}

void rename_checked(const std::string& from, const std::string& to) {
  if (std::rename(from.c_str(), to.c_str()) != 0)
    throw IoError("cannot move " + from + " to " + to + ": " + std::strerror(errno));
}

// Makes the renames durable; file systems that cannot sync a folder are fine.
void sync_dir(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

bool pid_alive(long pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

// The PID of one of our temporary names (".NAME.tmp123"), or -1. Only hidden
// names count, so that a user's own "notes.tmp42" in a folder given as --out is never touched.
long temporary_pid(const std::string& name) {
  const auto pos = name.rfind(".tmp");
  if (name.size() < 2 || name[0] != '.' || pos == std::string::npos || pos <= 1 || pos + 4 >= name.size() ||
      name.size() - pos > 4 + 10)
    return -1;
  long pid = 0;
  for (std::size_t i = pos + 4; i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9') return -1;
    pid = pid * 10 + (name[i] - '0');
  }
  return pid;
}

}  // namespace

std::string temporary_name(const std::string& path) {
  const fs::path p(path);
  return (p.parent_path() / ("." + p.filename().string() + ".tmp" + std::to_string(::getpid()))).string();
}

OutputDir::OutputDir(std::string dir) : dir_(std::move(dir)) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw IoError("cannot create output folder " + dir_ + ": " + ec.message());
}

OutputDir::~OutputDir() {
  for (const auto& s : staged_) {
    if (!committed_) ::unlink(s.tmp.c_str());
    unregister_temporary(s.slot);
  }
}

std::string OutputDir::staged(const std::string& name) {
  const std::string fin = (fs::path(dir_) / name).string();
  const std::string tmp = temporary_name(fin);
  staged_.push_back(Staged{tmp, fin, register_temporary(tmp)});
  return tmp;
}

void OutputDir::write_text(const std::string& name, const std::string& text) {
  const std::string tmp = staged(name);
  try {
    write_file(tmp, text);
  } catch (...) {
    ::unlink(tmp.c_str());
    throw;
  }
}

void OutputDir::write_json(const std::string& name, const json& j) { write_text(name, j.dump(2) + "\n"); }

void OutputDir::commit() {
  for (const auto& s : staged_) rename_checked(s.tmp, s.fin);
  committed_ = true;
  sync_dir(dir_);
}

void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = temporary_name(path);
  const int slot = register_temporary(tmp);
  try {
    write_file(tmp, text);
    rename_checked(tmp, path);
  } catch (...) {
    ::unlink(tmp.c_str());
    unregister_temporary(slot);
    throw;
  }
  unregister_temporary(slot);
  sync_dir(fs::path(path).parent_path().string());
}

int remove_stale_temporaries(const std::string& dir) {
  int removed = 0;
  std::error_code ec;
  fs::recursive_directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    if (it.depth() >= 3) it.disable_recursion_pending();
    std::error_code e2;
    if (!it->is_regular_file(e2)) continue;
    const long pid = temporary_pid(it->path().filename().string());
    if (pid <= 0 || pid == ::getpid() || pid_alive(pid)) continue;
    if (fs::remove(it->path(), e2)) ++removed;
  }
  return removed;
}

AtomicFileWriter::AtomicFileWriter(std::string path) : path_(std::move(path)), tmp_(temporary_name(path_)) {
  slot_ = register_temporary(tmp_);
  try {
    f_ = open_for_writing(tmp_);
  } catch (...) {
    unregister_temporary(slot_);
    throw;
  }
  buf_.reserve(kChunk);
}

AtomicFileWriter::~AtomicFileWriter() {
  if (committed_) return;
  if (f_) std::fclose(f_);
  ::unlink(tmp_.c_str());
  unregister_temporary(slot_);
}

void AtomicFileWriter::flush_buffer() {
  if (buf_.empty()) return;
  write_all(f_, buf_, tmp_);
  buf_.clear();
}

void AtomicFileWriter::write(std::string_view text) {
  if (buf_.size() + text.size() > kChunk) flush_buffer();
  if (text.size() >= kChunk) {
    write_all(f_, text.data(), text.size(), tmp_);
    return;
  }
  buf_.append(text);
}

void AtomicFileWriter::commit() {
  flush_buffer();
  close_file(f_, tmp_, true);
  rename_checked(tmp_, path_);
  committed_ = true;
  unregister_temporary(slot_);
  sync_dir(fs::path(path_).parent_path().string());
}

}  // namespace usv
