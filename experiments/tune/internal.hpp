// Internals of `usvbench tune` shared by its files (not a public interface):
//   score.cpp    the objective of one evaluation, normalisers, metric means
//   draws.cpp    running a candidate on the draws (run engine or TaskDistributor)
//   journal.cpp  history rows, the journal file and --resume
//   tune.cpp          the optimisation loop
//   outputs.cpp  best.json, history.csv, summary.json, tracks, figures, report
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "experiments/tune/tune.hpp"

namespace usv {
class JournalFile;
namespace tune_detail {

// ---- scoring (score.cpp) ----
struct Normaliser {
  double value = 1;
  std::string source;  // "scale", "start", "fallback"
};
std::vector<Normaliser> normalisers_from(const TuneSpec& s, const std::vector<RunMetrics>& start);
std::vector<double> values(const std::vector<Normaliser>& n);
std::vector<double> t_finals(const std::vector<TuneDraw>& d);
// Mean over the non-diverged draws of every deterministic metric (null when none has it).
json metric_means(const std::vector<RunMetrics>& m);

// ---- RunMetrics between processes (draws.cpp): the exact bits ----
std::string encode_metrics(const RunMetrics& m);
RunMetrics decode_metrics(const std::string& bytes);

// ---- history rows and the journal (journal.cpp) ----
struct Row {
  long evaluation = 0;
  std::string phase;
  std::vector<double> x;
  Score score;
  double wall = 0;
};
std::string header_line(const TuneSpec& s);
std::string row_line(const Row& r);
Row parse_row(const std::string& line, const TuneSpec& s);
// fnv1a-64 of the resolved setup with the optimiser settings, in hex.
std::string tune_fingerprint(const TuneSpec& s);

// The journal of an earlier run: its normalisers and complete rows.
struct JournalContents {
  std::vector<Normaliser> norms;
  std::vector<Row> rows;
};
// Reads `path` (InputError when it belongs to another setup); a torn last row is dropped.
JournalContents read_tune_journal(const std::string& path, const TuneSpec& s, const std::string& fingerprint);

// Appends rows to DIR/tune.journal.csv (the writer process only) through the
// journal primitive. open() writes the first line (fingerprint, normalisers),
// the header and the replayed rows atomically, so that a torn row disappears;
// append() writes one row whole or not at all (IoError on a full disk).
class JournalWriter {
 public:
  JournalWriter();
  ~JournalWriter();
  void open(const std::string& path, const std::string& fingerprint, const std::vector<Normaliser>& norms,
            const std::string& header, const std::vector<Row>& replayed);
  bool is_open() const { return file_ != nullptr; }
  void append(const Row& r);

 private:
  std::unique_ptr<JournalFile> file_;
};

// ---- outputs (outputs.cpp) ----
struct TuneRun {  // what the loop hands to the outputs
  std::vector<double> start;
  std::vector<Row> rows;
  long best_index = 0;
  long replayed = 0;
  bool complete = true;
  std::vector<std::string> stage_results;
  std::vector<Normaliser> norms;
  std::string fingerprint, header;
};
// Re-runs start and best on the training and test draws (every process: the
// draws may be spread over MPI ranks) and, on the writer, writes every output.
TuneResult finish_tune(const TuneSpec& s, const TuneOptions& opt, const TuneRun& run,
                       std::chrono::steady_clock::time_point t0);

}  // namespace tune_detail
}  // namespace usv
