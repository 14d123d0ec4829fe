// The text of runs.journal.csv: the header, one row per task, the parser of
// journal text and the chunked reader of journal files (journal.hpp).
#include <cerrno>
#include <charconv>
#include <cmath>
#include <map>
#include <memory>

#include "core/io.hpp"
#include "experiments/montecarlo/journal.hpp"
#include "experiments/sim/scenario.hpp"

namespace usv {

namespace {

std::string field(double v) { return std::isfinite(v) ? format_number(v) : ""; }

// Where a parse error is: "file:line: column <name>".
struct Where {
  const std::string& path;
  std::size_t line;
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path + ":" + std::to_string(line) + ": " + what);
  }
};

double parse_double(std::string_view f, const Where& w, const std::string& column) {
  if (f.empty()) return std::nan("");
  double v = 0;
  const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
  if (ec != std::errc() || ptr != f.data() + f.size() || !std::isfinite(v))
    w.fail("column " + column + ": \"" + std::string(f) + "\" is not a finite number");
  return v;
}

template <class Int>
Int parse_int(std::string_view f, const Where& w, const std::string& column) {
  Int v = 0;
  const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
  if (f.empty() || ec != std::errc() || ptr != f.data() + f.size())
    w.fail("column " + column + ": \"" + std::string(f) + "\" is not an integer");
  return v;
}

RowStatus parse_status(std::string_view f, const Where& w) {
  for (RowStatus s : {RowStatus::ok, RowStatus::diverged, RowStatus::invalid})
    if (f == row_status_name(s)) return s;
  w.fail("column status: \"" + std::string(f) + "\" is not ok, diverged or invalid");
}

// Parses the lines of one journal: the header, then rows (fields split in place, no copies).
class LineParser {
 public:
  LineParser(const std::string& path, const Sweep& s)
      : path_(path), s_(s), hdr_(journal_header(s)), nvar_(s.variables.size()),
        ncol_(5 + nvar_ + journal_metrics().size()) {
    for (std::size_t i = 0; i < s.configs.size(); ++i) config_index_[s.configs[i].name] = i;
  }
  std::size_t lines() const { return lineno_; }
  // The next complete line; false for the header (checked), true with `r` filled for a row.
  bool line(std::string_view line, RunRecord& r) {
    const Where w{path_, ++lineno_};
    if (lineno_ == 1) {
      if (line != hdr_) w.fail("header does not match this sweep");
      return false;
    }
    split(line);
    if (f_.size() != ncol_) w.fail(std::to_string(f_.size()) + " fields, expected " + std::to_string(ncol_));
    r = RunRecord{};
    r.run = parse_int<long>(f_[0], w, "run");
    if (r.run < 0 || r.run >= s_.runs)
      w.fail("column run: " + std::string(f_[0]) + " is outside [0, " + std::to_string(s_.runs) + ")");
    const auto ci = config_index_.find(f_[1]);
    if (ci == config_index_.end())
      w.fail("column config: no configuration named \"" + std::string(f_[1]) + "\" in this sweep");
    r.config = ci->second;
    parse_int<std::uint64_t>(f_[2], w, "seed");
    r.status = parse_status(f_[3 + nvar_], w);
    r.metrics.diverged = r.status == RowStatus::diverged;
    r.metrics.diverged_time = parse_double(f_[4 + nvar_], w, "diverged_time");
    for (std::size_t k = 0; k < journal_metrics().size(); ++k) {
      const Metric m = journal_metrics()[k];
      r.metrics[m] = parse_double(f_[5 + nvar_ + k], w, metric_name(m));
    }
    return true;
  }
  // After the last complete line: a non-empty text without one complete line has a torn header.
  void finish(std::uint64_t bytes) const {
    if (lineno_ == 0 && bytes > 0) Where{path_, 1}.fail("torn header");
  }

 private:
  void split(std::string_view line) {
    f_.clear();
    std::size_t start = 0;
    for (std::size_t i = 0; i < line.size(); ++i)
      if (line[i] == ',') {
        f_.push_back(line.substr(start, i - start));
        start = i + 1;
      }
    f_.push_back(line.substr(start));
  }
  const std::string& path_;
  const Sweep& s_;
  std::string hdr_;
  std::size_t nvar_, ncol_, lineno_ = 0;
  std::map<std::string, std::size_t, std::less<>> config_index_;
  std::vector<std::string_view> f_;
};

constexpr std::size_t kReadChunk = std::size_t{4} << 20;

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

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
  LineParser parser(path, s);
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // torn last line
    const std::string_view line(text.data() + pos, nl - pos);
    pos = nl + 1;
    JournalRow row;
    if (!parser.line(line, row.record)) continue;
    row.line = std::string(line);
    rows.push_back(std::move(row));
  }
  parser.finish(text.size());
  return rows;
}

JournalScan scan_journal(const std::string& path, const Sweep& s, const JournalVisitor& visit) {
  JournalScan js;
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (!f) return js;
  js.exists = true;
  LineParser parser(path, s);
  std::string buf;            // unparsed text; buf[0] is at file offset `at`
  std::uint64_t at = 0;
  std::vector<char> chunk(kReadChunk);
  RunRecord r;
  for (bool eof = false; !eof;) {
    const std::size_t n = std::fread(chunk.data(), 1, chunk.size(), f.get());
    if (n < chunk.size()) {
      if (std::ferror(f.get())) throw_io_error("cannot read", path, errno ? errno : EIO);
      eof = true;
    }
    js.size += n;
    buf.append(chunk.data(), n);
    std::size_t pos = 0;
    for (;;) {
      const std::size_t nl = buf.find('\n', pos);
      if (nl == std::string::npos) break;
      const std::string_view line(buf.data() + pos, nl - pos);
      const std::uint64_t offset = at + pos;
      pos = nl + 1;
      if (!parser.line(line, r)) continue;
      ++js.rows;
      visit(JournalEntry{r, offset, line, parser.lines()});
    }
    buf.erase(0, pos);
    at += pos;
  }
  js.complete = at;  // what is left in buf is a torn last line
  parser.finish(js.size);
  return js;
}

std::string journal_text(const Sweep& s, const std::vector<JournalRow>& rows) {
  std::string text = journal_header(s) + "\n";
  for (const auto& r : rows) text += r.line + "\n";
  return text;
}

}  // namespace usv
