// A file written in pieces and still never half-written: the text goes to the
// temporary name of output_dir.hpp (DIR/.NAME.tmpPID, registered with
// core/interrupt), in buffered chunks, each one checked write_all() (so the
// USVBENCH_FAIL_WRITE seam of core/io.hpp applies); commit() flushes, fsyncs,
// closes and renames it into place. Destroyed without commit() (an exception),
// the temporary is removed. For files too large to build in memory first
// (runs.csv and the merged journal of a large sweep); small files use
// write_file_atomic.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace usv {

class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(std::string path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  void write(std::string_view text);  // buffered (1 MiB chunks)
  void commit();                      // IoError on failure (the temporary is removed)

 private:
  void flush_buffer();
  std::string path_, tmp_, buf_;
  std::FILE* f_ = nullptr;
  int slot_ = -1;
  bool committed_ = false;
};

}  // namespace usv
