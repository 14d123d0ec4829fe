// The one journal primitive of every resumable command (montecarlo's
// runs.journal.csv, tune's tune.journal.csv): a text file of lines, appended
// one line at a time and each line written whole or not at all.
//
// create_journal() writes the first lines (header) atomically, so a journal
// exists only with its complete header. JournalFile::append() writes the line
// and its '\n' with write(2) (it reaches the operating system before the
// caller counts it); when the write fails part-way (a full disk), the file is
// cut back to its previous end, so no torn row is left, and IoError names the
// file and the system's reason (the CLI exits 6). A process killed in the
// middle of a write may still leave a torn last line: the readers drop a last
// line without '\n' (complete_length) and the next writer cuts it off
// (truncate_journal) before appending.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace usv {

// Writes `head` (complete lines) as the whole journal, atomically (temporary + rename).
void create_journal(const std::string& path, const std::string& head);

// Cuts the journal back to its first `bytes` bytes (the end of its last complete line), checked.
void truncate_journal(const std::string& path, std::uint64_t bytes);

// The length of the complete lines of `text`: up to and including its last '\n'.
std::size_t complete_length(std::string_view text);

class JournalFile {
 public:
  explicit JournalFile(const std::string& path);  // opens for appending; IoError if it cannot
  ~JournalFile();
  JournalFile(const JournalFile&) = delete;
  JournalFile& operator=(const JournalFile&) = delete;

  void append(std::string_view line);  // line + '\n', whole or not at all (IoError)
  void close();                         // fsync + close, checked (IoError)
  const std::string& path() const { return path_; }

 private:
  std::string path_, buf_;
  int fd_ = -1;
  std::uint64_t end_ = 0;  // the file's length after the last complete append
};

}  // namespace usv
