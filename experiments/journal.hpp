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
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "analysis/sweep_summary.hpp"
#include "experiments/sweep.hpp"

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
// Reads a journal file; a missing file gives no rows.
std::vector<JournalRow> read_journal(const std::string& path, const Sweep& s);
// Sorts by (run, configuration) and drops repeated (run, configuration) rows (keeping the first).
void sort_unique(std::vector<JournalRow>& rows);
// Header + rows, one per line: the journal, and runs.csv when rows are sorted.
std::string journal_text(const Sweep& s, const std::vector<JournalRow>& rows);

// Shard k of n holds the runs i with i % n == k - 1.
struct Shard {
  long k = 1, n = 1;
  bool holds(long run) const { return run % n == k - 1; }
  json to_json() const { return {{"k", k}, {"n", n}}; }
  void validate() const;  // InputError naming --shard
};

// Prepares `out` for the sweep: a fresh folder, or (resume) the stored sweep
// and shard must match; writes sweep.json, shard.json and a journal holding
// exactly the complete rows, and returns those rows.
std::vector<JournalRow> open_journal(const std::string& out, const Sweep& s, const Shard& shard, bool resume);

// Appends rows to an open journal, one fflush per row.
class JournalAppender {
 public:
  explicit JournalAppender(const std::string& path);
  ~JournalAppender();
  JournalAppender(const JournalAppender&) = delete;
  JournalAppender& operator=(const JournalAppender&) = delete;
  void append(const JournalRow& row);  // written and flushed, checked (IoError)
  void close();                         // fsync + close, checked

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
};

// The complete rows of a sweep split into shard folders (all must hold the
// same sweep, together every (run, configuration)); InputError otherwise.
struct MergedJournal {
  json source;  // the sweep as stored
  Sweep sweep;
  std::vector<JournalRow> rows;  // sorted
};
MergedJournal read_shards(const std::vector<std::string>& dirs);
// Writes sweep.json, shard.json (1/1) and the journal of merged rows into `out`.
void write_merged_journal(const std::string& out, const MergedJournal& m);

}  // namespace usv
