// One writer per output folder: an advisory lock, flock(2) on DIR/.usvbench.lock,
// held for the whole command (simulate, reproduce, montecarlo, merge, tune,
// benchmark, bench, figures). A command that writes results names their kind, and
// the lock then also refuses a folder holding another command's results
// (refuse_other_results, experiments/io/result_kind.hpp). The lock file holds the
// holder's PID; a second writer gets OutputFolderBusy naming the folder and that
// PID (the CLI exits 5). Taking the lock also removes temporaries left in the
// folder by processes that are no longer alive. The lock file is removed on
// release, and a folder the lock itself created is removed again if it is
// still empty (bad input writes nothing).
#pragma once

#include <stdexcept>
#include <string>

#include "experiments/io/result_kind.hpp"

namespace usv {

constexpr const char* kLockFileName = ".usvbench.lock";

class OutputFolderBusy : public std::runtime_error {
 public:
  OutputFolderBusy(const std::string& dir, long pid);
  long holder_pid() const { return pid_; }

 private:
  long pid_;
};

class OutputLock {
 public:
  explicit OutputLock(const std::string& dir);  // throws OutputFolderBusy, IoError
  OutputLock(const std::string& dir, ResultKind writes);  // ... and InputError (refuse_other_results)
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_, path_;
  int fd_ = -1;
  int slot_ = -1;
  bool created_dir_ = false;
  int dir_slot_ = -1;  // the folder this lock created, removed (if empty) by a forced exit on a signal
};

}  // namespace usv
