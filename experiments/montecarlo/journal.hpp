// The journal of a Monte Carlo sweep, runs.journal.csv: a header, then one row
// per finished (run, configuration), appended and flushed as runs finish, in
// completion order. runs.csv is the same text sorted by run then configuration.
//
// Columns: run, config, seed, one per random variable (the drawn value as
// written by format_number, "" when the variable did not apply), status
// (ok | diverged | invalid), diverged_time, then every deterministic metric of
// analysis/metric_schema.hpp in schema order ("" where null or not finite).
//
// Rows travel typed (JournalRow: a RunRecord and its csv line). Only reading a
// journal from disk parses text: a torn last line (no newline: killed while
// writing) is dropped; any other malformed line is an InputError naming the
// file and line. Numbers round-trip exactly (shortest round-trip form written,
// std::from_chars read), so a resumed sweep's statistics equal an uninterrupted one's.
//
// Memory does not grow with the sweep (docs/architecture.md, Monte Carlo): no
// row is kept after it is appended. What is done is one bit per task
// (DoneSet); the tasks still to run are numbered from that bitmap, never
// listed. runs.csv, the merged journal and the statistics are written from
// passes over the journal files on disk (JournalIndex: 8 bytes and one status
// byte per task), reading one row at a time.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/sweep_columns.hpp"
#include "experiments/sweep/sweep.hpp"

namespace usv {

inline constexpr const char* kJournalFile = "runs.journal.csv";

// The metric columns: every deterministic metric, schema order.
const std::vector<Metric>& journal_metrics();
std::string journal_header(const Sweep& s);

struct JournalRow {
  RunRecord record;  // metrics: journal_metrics() only (others NaN), non-finite values as NaN
  std::string line;  // the csv row, without '\n'
};

// The row of one finished task; metrics is null for an invalid run.
JournalRow make_journal_row(const Sweep& s, long run, std::size_t config, const RunDraw& d, RowStatus status,
                            const RunMetrics* metrics);

// Parses journal text (header must equal journal_header(s)); `path` names the file in errors.
std::vector<JournalRow> parse_journal(const std::string& text, const std::string& path, const Sweep& s);
// Header + rows, one per line.
std::string journal_text(const Sweep& s, const std::vector<JournalRow>& rows);

// Reads a journal file one row at a time (4 MiB chunks), with the checks and
// messages of parse_journal; visit() sees each complete row with its byte
// offset in the file and its line number. A missing file is no rows (exists false).
struct JournalEntry {
  const RunRecord& record;
  std::uint64_t offset;  // of the line's first byte
  std::string_view line;  // without '\n'
  std::size_t lineno;
};
using JournalVisitor = std::function<void(const JournalEntry&)>;
struct JournalScan {
  bool exists = false;
  std::uint64_t size = 0;      // bytes read
  std::uint64_t complete = 0;  // bytes up to the end of the last complete line
  long rows = 0;
};
JournalScan scan_journal(const std::string& path, const Sweep& s, const JournalVisitor& visit);

// Shard k of n holds the runs i with i % n == k - 1.
struct Shard {
  long k = 1, n = 1;
  bool holds(long run) const { return run % n == k - 1; }
  json to_json() const { return {{"k", k}, {"n", n}}; }
  void validate() const;  // InputError naming --shard
};

// The (run, configuration) tasks of one shard, numbered in runs.csv order:
// slot = (index of the run among the shard's runs) * configs + configuration.
struct TaskSpace {
  long runs = 0;
  std::size_t configs = 0;
  Shard shard;
  long held_runs() const { return runs > shard.k - 1 ? (runs - shard.k + shard.n) / shard.n : 0; }
  std::size_t size() const { return static_cast<std::size_t>(held_runs()) * configs; }
  std::size_t slot(long run, std::size_t c) const {
    return static_cast<std::size_t>((run - (shard.k - 1)) / shard.n) * configs + c;
  }
  long run_of(std::size_t slot) const { return static_cast<long>(slot / configs) * shard.n + shard.k - 1; }
  std::size_t config_of(std::size_t slot) const { return slot % configs; }
};
TaskSpace task_space(const Sweep& s, const Shard& shard);

// The tasks done, one bit each. After freeze(), the tasks not done are
// numbered 0.. in slot order (todo(t): the slot of the t-th), from a count per
// 64-bit word: no list of tasks is built.
class DoneSet {
 public:
  explicit DoneSet(std::size_t size = 0);
  bool insert(std::size_t slot);  // false if already done
  bool contains(std::size_t slot) const { return (words_[slot / 64] >> (slot % 64)) & 1U; }
  std::size_t count() const { return count_; }
  std::size_t size() const { return size_; }
  void freeze();
  std::size_t todo_count() const { return size_ - count_; }
  std::size_t todo(std::size_t t) const;  // t < todo_count(), after freeze()

 private:
  std::size_t free_bits(std::size_t word) const;
  std::size_t size_ = 0, count_ = 0;
  std::vector<std::uint64_t> words_;
  std::vector<std::size_t> todo_before_;
};

// Prepares `out` for the sweep: a fresh folder, or (resume) the stored sweep
// and shard must match; writes sweep.json, shard.json and a journal holding
// exactly the complete rows (a torn last line is cut off), and returns the
// tasks those rows complete. A row of a run outside the shard is an InputError.
DoneSet open_journal(const std::string& out, const Sweep& s, const Shard& shard, bool resume,
                     const json& plugins = json::array());
// The tasks completed by an existing journal (ranks that do not write); a missing file: none.
DoneSet read_done(const std::string& path, const Sweep& s, const Shard& shard);

// Rows are appended through JournalFile (experiments/io/journal_file.hpp):
// each row whole or not at all, a full disk an IoError naming the journal.

// Where the row of each task is, over one or more journal files read as one
// (file f's byte o at bases[f] + o): the first row of each task, as
// parse + stable sort + unique would keep. 8 bytes + 1 status byte per task.
inline constexpr std::uint64_t kNoRow = ~std::uint64_t{0};
struct JournalIndex {
  std::vector<std::string> files;
  std::vector<std::uint64_t> bases;
  std::vector<std::uint64_t> offsets;  // per slot: kNoRow or the first row's offset
  std::vector<std::int8_t> status;     // per slot: kNoRecord (sweep_columns.hpp) or the RowStatus
  long present = 0;                    // slots with a row
};
// A row of a run outside ts's shard is an InputError.
JournalIndex index_journals(const std::vector<std::string>& files, const Sweep& s, const TaskSpace& ts);
// Header + the indexed rows in slot order (run, then configuration): runs.csv,
// or a merged journal. Streamed into an AtomicFileWriter (checked, atomic).
void write_sorted_rows(const std::string& path, const Sweep& s, const JournalIndex& idx);
// The statistics of the rows indexed in ONE journal file (idx from
// index_journals({path}, ...)): summarise_sweep_columns over passes that each
// load as many metric columns as fit in budget_bytes (at least one).
SweepSummary summarise_journal(const Sweep& s, const TaskSpace& ts, const JournalIndex& idx,
                               std::size_t budget_bytes);
// The metric columns a finalisation holds at once: 192 MiB (6 of 16 metrics per pass at 10^6 x 4 rows).
inline constexpr std::size_t kSummaryBudgetBytes = std::size_t{192} << 20;

// The complete rows of a sweep split into shard folders (all must hold the
// same sweep, together every (run, configuration)); InputError otherwise.
struct MergedJournal {
  json source;  // the sweep as stored
  Sweep sweep;
  JournalIndex index;  // over the shards' journals, every task present
};
MergedJournal read_shards(const std::vector<std::string>& dirs);
// Writes sweep.json, shard.json (1/1) and the journal of merged rows (sorted) into `out`.
void write_merged_journal(const std::string& out, const MergedJournal& m);

}  // namespace usv
