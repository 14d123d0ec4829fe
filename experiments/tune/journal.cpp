// The rows of history.csv and the journal of `usvbench tune`
// (DIR/tune.journal.csv, docs/tuning.md "Journal, resume, interruption"):
// first line "# usvbench tune journal <fingerprint> normalisers v:source;...",
// then the history.csv header and one row per evaluation, written through the
// journal primitive (experiments/io/journal_file.hpp: each row whole or not at
// all, a full disk an IoError, exit 6). --resume reads it back exactly
// (shortest round-trip numbers).
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "core/io.hpp"
#include "experiments/io/journal_file.hpp"
#include "experiments/tune/internal.hpp"

namespace usv {
namespace tune_detail {

namespace {

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

std::string hex64(std::uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      f.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  f.push_back(cur);
  return f;
}

double parse_double(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end) throw std::runtime_error("journal: bad number \"" + s + "\"");
  return v;
}

std::string journal_head(const std::string& fingerprint, const std::vector<Normaliser>& norms,
                         const std::string& header) {
  std::string ns;
  for (const auto& z : norms) ns += (ns.empty() ? "" : ";") + format_number(z.value) + ":" + z.source;
  return "# usvbench tune journal " + fingerprint + " normalisers " + ns + "\n" + header + "\n";
}

}  // namespace

std::string tune_fingerprint(const TuneSpec& s) {
  json fp = s.source;
  const OptimizerSettings& o = s.optimizer;
  fp["optimizer"] = {{"algorithm", o.algorithm}, {"polish", o.polish},       {"polish_fraction", o.polish_fraction},
                     {"local", o.local_algorithm}, {"budget", o.budget},     {"xtol_rel", o.xtol_rel},
                     {"ftol_rel", o.ftol_rel},   {"initial_step", o.initial_step}, {"population", o.population},
                     {"seed", o.seed}};
  return hex64(fnv1a(fp.dump()));
}

std::string header_line(const TuneSpec& s) {
  std::string h = "evaluation,phase";
  for (const auto& k : tuned_keys(s)) h += "," + k;
  h += ",objective";
  for (const auto& t : s.terms) h += std::string(",term_") + metric_name(t.metric);
  for (const auto& c : s.constraints) h += std::string(",constraint_") + metric_name(c.metric);
  h += ",divergence_penalty,diverged,wall_seconds";
  return h;
}

std::string row_line(const Row& r) {
  std::string l = std::to_string(r.evaluation) + "," + r.phase;
  for (double v : r.x) l += "," + format_number(v);
  l += "," + format_number(r.score.objective);
  for (double v : r.score.terms) l += "," + format_number(v);
  for (double v : r.score.constraints) l += "," + format_number(v);
  l += "," + format_number(r.score.divergence) + "," + std::to_string(r.score.diverged);
  char w[32];
  std::snprintf(w, sizeof w, ",%.6f", r.wall);
  return l + w;
}

Row parse_row(const std::string& line, const TuneSpec& s) {
  const auto f = split_csv(line);
  const std::size_t nk = tuned_keys(s).size(), nt = s.terms.size(), nc = s.constraints.size();
  if (f.size() != 2 + nk + 1 + nt + nc + 3) throw std::runtime_error("journal: row with a wrong field count: " + line);
  Row r;
  std::size_t i = 0;
  r.evaluation = std::stol(f[i++]);
  r.phase = f[i++];
  for (std::size_t k = 0; k < nk; ++k) r.x.push_back(parse_double(f[i++]));
  r.score.objective = parse_double(f[i++]);
  for (std::size_t k = 0; k < nt; ++k) r.score.terms.push_back(parse_double(f[i++]));
  for (std::size_t k = 0; k < nc; ++k) r.score.constraints.push_back(parse_double(f[i++]));
  r.score.divergence = parse_double(f[i++]);
  r.score.diverged = std::stoi(f[i++]);
  r.wall = parse_double(f[i++]);
  return r;
}

namespace {

// The whole file (checked); a missing file is empty.
std::string read_all(const std::string& path) {
  std::string text;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return text;
  char buf[65536];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed) throw_io_error("cannot read", path, err ? err : EIO);
  return text;
}

}  // namespace

JournalContents read_tune_journal(const std::string& path, const TuneSpec& s, const std::string& fingerprint) {
  JournalContents j;
  const std::string all = read_all(path);
  // Complete lines only: a last line without '\n' was torn by a kill and is simulated again.
  std::stringstream in(all.substr(0, complete_length(all)));
  std::string l1, l2, line;
  if (!std::getline(in, l1) || !std::getline(in, l2)) return j;  // no complete head: start afresh
  const std::string want = "# usvbench tune journal " + fingerprint + " normalisers ";
  if (l1.rfind(want, 0) != 0)
    throw InputError("--resume: " + path + " was written by a different tune setup (fingerprint differs: the tune file, "
                     "its overrides, the optimizer settings or a loaded plug-in file)");
  if (l2 != header_line(s)) throw InputError("--resume: " + path + " has other columns than this tune setup");
  std::stringstream ns(l1.substr(want.size()));
  std::string tok;
  while (std::getline(ns, tok, ';')) {
    const auto colon = tok.find(':');
    j.norms.push_back({parse_double(tok.substr(0, colon)), tok.substr(colon + 1)});
  }
  if (j.norms.size() != s.terms.size()) throw InputError("--resume: the journal's normalisers do not match");
  for (std::size_t lineno = 3; std::getline(in, line); ++lineno) {
    try {
      j.rows.push_back(parse_row(line, s));
    } catch (const std::exception& e) {
      throw InputError("--resume: " + path + ":" + std::to_string(lineno) + ": " + e.what());
    }
  }
  return j;
}

// The head and the replayed rows go to the file at once (atomically: a torn row of
// the earlier run disappears); the rows that follow are appended one at a time.
void JournalWriter::open(const std::string& path, const std::string& fingerprint, const std::vector<Normaliser>& norms,
                         const std::string& header, const std::vector<Row>& replayed) {
  std::string text = journal_head(fingerprint, norms, header);
  for (const auto& r : replayed) text += row_line(r) + "\n";
  create_journal(path, text);
  file_ = std::make_unique<JournalFile>(path);
}

void JournalWriter::append(const Row& r) { file_->append(row_line(r)); }

JournalWriter::JournalWriter() = default;
JournalWriter::~JournalWriter() = default;

}  // namespace tune_detail
}  // namespace usv
