// Results are never half-written: every file goes to a hidden temporary name
// (DIR/.NAME.tmpPID) in the output folder and is renamed into place by
// commit(). If the run throws before commit(), the destructor removes the
// temporaries; they are also registered with core/interrupt so that a forced
// exit on SIGINT/SIGTERM removes them. Every write, flush, fsync, close and
// rename is checked: a failure removes the temporary and throws IoError with
// the system's reason.
#pragma once

#include <string>
#include <vector>

#include "core/params.hpp"

namespace usv {

class OutputDir {
 public:
  explicit OutputDir(std::string dir);  // creates the folder (and parents)
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  // Path to write `name` to; it becomes dir/name on commit().
  std::string staged(const std::string& name);
  void write_text(const std::string& name, const std::string& text);
  void write_json(const std::string& name, const json& j);
  void commit();
  const std::string& dir() const { return dir_; }

 private:
  struct Staged {
    std::string tmp, fin;
    int slot;
  };
  std::string dir_;
  std::vector<Staged> staged_;
  bool committed_ = false;
};

// The temporary name for `path`: same folder, ".NAME.tmpPID".
std::string temporary_name(const std::string& path);

// Writes one file atomically (temporary name in the same folder, fsync, then rename).
void write_file_atomic(const std::string& path, const std::string& text);

// Removes temporaries (.NAME.tmpPID) left in dir and its
// subfolders (3 levels) by processes that are no longer alive. Returns how many.
int remove_stale_temporaries(const std::string& dir);

}  // namespace usv
