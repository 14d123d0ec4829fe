#include "experiments/journal.hpp"

#include <cerrno>

#include "core/io.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "experiments/output_dir.hpp"
#include "experiments/scenario.hpp"

namespace usv {

namespace fs = std::filesystem;

namespace {

std::string field(double v) { return std::isfinite(v) ? format_number(v) : ""; }

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

// Where a parse error is: "file:line: column <name>".
struct Where {
  const std::string& path;
  std::size_t line;
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path + ":" + std::to_string(line) + ": " + what);
  }
};

double parse_double(const std::string& f, const Where& w, const std::string& column) {
  if (f.empty()) return std::nan("");
  double v = 0;
  const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
  if (ec != std::errc() || ptr != f.data() + f.size() || !std::isfinite(v))
    w.fail("column " + column + ": \"" + f + "\" is not a finite number");
  return v;
}

template <class Int>
Int parse_int(const std::string& f, const Where& w, const std::string& column) {
  Int v = 0;
  const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
  if (f.empty() || ec != std::errc() || ptr != f.data() + f.size())
    w.fail("column " + column + ": \"" + f + "\" is not an integer");
  return v;
}

RowStatus parse_status(const std::string& f, const Where& w) {
  for (RowStatus s : {RowStatus::ok, RowStatus::diverged, RowStatus::invalid})
    if (f == row_status_name(s)) return s;
  w.fail("column status: \"" + f + "\" is not ok, diverged or invalid");
}

}  // namespace

const std::vector<Metric>& journal_metrics() {
  static const std::vector<Metric> m = [] {
    std::vector<Metric> out;
    for (const auto& d : metric_schema())
      if (d.deterministic) out.push_back(d.id);
    return out;
  }();
  return m;
}

std::string journal_header(const Sweep& s) {
  std::string h = "run,config,seed";
  for (const auto& v : s.variables) h += "," + v.key;
  h += ",status,diverged_time";
  for (Metric m : journal_metrics()) h += std::string(",") + metric_name(m);
  return h;
}

JournalRow make_journal_row(const Sweep& s, long run, std::size_t config, const RunDraw& d, RowStatus status,
                            const RunMetrics* metrics) {
  JournalRow row;
  RunRecord& r = row.record;
  r.run = run;
  r.config = config;
  r.status = status;
  r.metrics.diverged = status == RowStatus::diverged;
  if (metrics) {  // exactly what the journal can hold: finite values, NaN otherwise
    r.metrics.diverged_time = std::isfinite(metrics->diverged_time) ? metrics->diverged_time : std::nan("");
    for (Metric m : journal_metrics()) r.metrics[m] = std::isfinite((*metrics)[m]) ? (*metrics)[m] : std::nan("");
  }
  std::string& l = row.line;
  l = std::to_string(run) + "," + s.configs.at(config).name + "," + std::to_string(d.seed);
  for (const auto& v : d.values) l += "," + v;
  l += std::string(",") + row_status_name(status) + "," + (metrics ? field(r.metrics.diverged_time) : "");
  for (Metric m : journal_metrics()) l += "," + (metrics ? field(r.metrics[m]) : "");
  return row;
}

std::vector<JournalRow> parse_journal(const std::string& text, const std::string& path, const Sweep& s) {
  std::vector<JournalRow> rows;
  const std::string hdr = journal_header(s);
  const std::size_t nvar = s.variables.size(), ncol = 5 + nvar + journal_metrics().size();
  std::map<std::string, std::size_t> config_index;
  for (std::size_t i = 0; i < s.configs.size(); ++i) config_index[s.configs[i].name] = i;
  std::size_t pos = 0, lineno = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // torn last line
    const std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    const Where w{path, ++lineno};
    if (lineno == 1) {
      if (line != hdr) w.fail("header does not match this sweep");
      continue;
    }
    const auto f = split_csv(line);
    if (f.size() != ncol) w.fail(std::to_string(f.size()) + " fields, expected " + std::to_string(ncol));
    JournalRow row;
    RunRecord& r = row.record;
    r.run = parse_int<long>(f[0], w, "run");
    if (r.run < 0 || r.run >= s.runs) w.fail("column run: " + f[0] + " is outside [0, " + std::to_string(s.runs) + ")");
    const auto ci = config_index.find(f[1]);
    if (ci == config_index.end()) w.fail("column config: no configuration named \"" + f[1] + "\" in this sweep");
    r.config = ci->second;
    parse_int<std::uint64_t>(f[2], w, "seed");
    r.status = parse_status(f[3 + nvar], w);
    r.metrics.diverged = r.status == RowStatus::diverged;
    r.metrics.diverged_time = parse_double(f[4 + nvar], w, "diverged_time");
    for (std::size_t k = 0; k < journal_metrics().size(); ++k) {
      const Metric m = journal_metrics()[k];
      r.metrics[m] = parse_double(f[5 + nvar + k], w, metric_name(m));
    }
    row.line = line;
    rows.push_back(std::move(row));
  }
  if (lineno == 0 && !text.empty()) Where{path, 1}.fail("torn header");
  return rows;
}

std::vector<JournalRow> read_journal(const std::string& path, const Sweep& s) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_journal(ss.str(), path, s);
}

void sort_unique(std::vector<JournalRow>& rows) {
  auto key = [](const JournalRow& r) { return std::make_pair(r.record.run, r.record.config); };
  std::stable_sort(rows.begin(), rows.end(), [&](const JournalRow& a, const JournalRow& b) { return key(a) < key(b); });
  rows.erase(std::unique(rows.begin(), rows.end(), [&](const JournalRow& a, const JournalRow& b) { return key(a) == key(b); }),
             rows.end());
}

std::string journal_text(const Sweep& s, const std::vector<JournalRow>& rows) {
  std::string text = journal_header(s) + "\n";
  for (const auto& r : rows) text += r.line + "\n";
  return text;
}

void Shard::validate() const {
  if (n < 1 || k < 1 || k > n) throw InputError("--shard: expected k/n with 1 <= k <= n");
}

std::vector<JournalRow> open_journal(const std::string& out, const Sweep& s, const Shard& shard, bool resume) {
  shard.validate();
  const std::string journal = out + "/" + kJournalFile;
  std::vector<JournalRow> rows;
  if (fs::exists(journal)) {
    if (!resume)
      throw InputError(out + ": already holds a sweep (" + kJournalFile +
                       "); pass --resume to continue it or choose another --out");
    if (load_json_file(out + "/sweep.json") != s.source)
      throw InputError(out + "/sweep.json: a different sweep is stored there; cannot resume");
    const json stored = load_json_file(out + "/shard.json");
    if (stored != shard.to_json())
      throw InputError(out + "/shard.json: stored shard " + stored.dump() + " differs from --shard");
    rows = read_journal(journal, s);
  }
  fs::create_directories(out);
  write_file_atomic(out + "/sweep.json", s.source.dump(2) + "\n");
  write_file_atomic(out + "/shard.json", shard.to_json().dump() + "\n");
  write_file_atomic(journal, journal_text(s, rows));  // exactly the complete rows
  return rows;
}

JournalAppender::JournalAppender(const std::string& path) : path_(path), f_(open_for_writing(path, "ab")) {}

JournalAppender::~JournalAppender() {
  if (f_) std::fclose(f_);
}

// Each row reaches the operating system before the sweep counts it (a killed
// process loses no counted row); a full disk is an IoError with its reason.
void JournalAppender::append(const JournalRow& row) {
  const std::string text = row.line + "\n";
  write_all(f_, text, path_);
  if (std::fflush(f_) != 0) throw_io_error("cannot flush", path_, errno);
}

void JournalAppender::close() { close_file(f_, path_); }

MergedJournal read_shards(const std::vector<std::string>& dirs) {
  if (dirs.empty()) throw InputError("merge: give at least one shard folder");
  MergedJournal m;
  m.source = load_json_file(dirs[0] + "/sweep.json");
  m.sweep = sweep_from_json(m.source, dirs[0]);
  for (const auto& d : dirs) {
    if (load_json_file(d + "/sweep.json") != m.source) throw InputError(d + ": holds a different sweep than " + dirs[0]);
    auto r = read_journal(d + "/" + kJournalFile, m.sweep);
    m.rows.insert(m.rows.end(), std::make_move_iterator(r.begin()), std::make_move_iterator(r.end()));
  }
  sort_unique(m.rows);
  const long total = m.sweep.runs * static_cast<long>(m.sweep.configs.size());
  if (static_cast<long>(m.rows.size()) != total)
    throw InputError("merge: " + std::to_string(m.rows.size()) + " of " + std::to_string(total) +
                     " (run, configuration) rows present; a shard is missing or unfinished");
  return m;
}

void write_merged_journal(const std::string& out, const MergedJournal& m) {
  fs::create_directories(out);
  write_file_atomic(out + "/sweep.json", m.source.dump(2) + "\n");
  write_file_atomic(out + "/shard.json", Shard{}.to_json().dump() + "\n");
  write_file_atomic(out + "/" + std::string(kJournalFile), journal_text(m.sweep, m.rows));
}

}  // namespace usv
