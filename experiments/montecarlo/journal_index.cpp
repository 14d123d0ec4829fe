// The finalisation's passes over journals on disk (journal.hpp): the index of
// where each task's row is, runs.csv and merged journals written in sorted
// order from it, and the statistics loaded a few metric columns per pass.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <deque>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "core/io.hpp"
#include "experiments/io/atomic_file.hpp"
#include "experiments/montecarlo/journal.hpp"
#include "experiments/io/output_dir.hpp"
#include "experiments/sim/scenario.hpp"

namespace usv {

namespace fs = std::filesystem;

namespace {

// Reads the line at a byte offset of the files of an index, through one
// window per file: rows in (nearly) file order cost one pread per window.
// A window keeps its file open between refills, but at most max_open_ files
// are open at once (a merge of thousands of shards would pass the usual limit
// of 1024 descriptors, and rows in task order visit every shard in turn):
// opening one more closes the one opened longest ago, whose window stays and
// which is reopened at its next refill.
class RowReader {
 public:
  explicit RowReader(const JournalIndex& idx) : idx_(idx), windows_(idx.files.size()) {
    // 1 MiB per file, less when many shards are merged at once (at least 64 KiB).
    window_ = std::clamp<std::size_t>((std::size_t{64} << 20) / std::max<std::size_t>(1, idx.files.size()),
                                      std::size_t{64} << 10, std::size_t{1} << 20);
    // A quarter of the descriptor limit, the rest left to the process (2 to 256).
    rlimit lim{};
    const rlim_t soft = ::getrlimit(RLIMIT_NOFILE, &lim) == 0 ? lim.rlim_cur : 1024;
    max_open_ = static_cast<std::size_t>(std::clamp<rlim_t>(soft / 4, 2, 256));
  }
  ~RowReader() {
    for (auto& w : windows_)
      if (w.fd >= 0) ::close(w.fd);
  }
  RowReader(const RowReader&) = delete;
  RowReader& operator=(const RowReader&) = delete;

  std::string_view line_at(std::uint64_t global) {
    const auto it = std::upper_bound(idx_.bases.begin(), idx_.bases.end(), global);
    const std::size_t f = static_cast<std::size_t>(it - idx_.bases.begin()) - 1;
    const std::uint64_t off = global - idx_.bases[f];
    Window& w = windows_[f];
    if (off >= w.start && off < w.start + w.data.size()) {
      const std::size_t from = static_cast<std::size_t>(off - w.start);
      const std::size_t nl = w.data.find('\n', from);
      if (nl != std::string::npos) return std::string_view(w.data).substr(from, nl - from);
    }
    return refill(w, f, off);
  }

 private:
  struct Window {
    int fd = -1;
    std::uint64_t start = 0;
    std::string data;
    bool opened = false;  // opened before: dev, ino, size are the file's at that first open
    dev_t dev = 0;
    ino_t ino = 0;
    off_t size = 0;
  };
  std::string_view refill(Window& w, std::size_t f, std::uint64_t off) {
    const std::string& path = idx_.files[f];
    if (w.fd < 0) {
      if (open_.size() >= max_open_) {
        Window& oldest = windows_[open_.front()];
        open_.pop_front();
        ::close(oldest.fd);
        oldest.fd = -1;
      }
      w.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
      if (w.fd < 0) throw_io_error("cannot open", path, errno);
      open_.push_back(f);
      // A reopened journal must be the file first read (a journal only grows):
      // one replaced or truncated meanwhile would put other bytes at the
      // indexed offsets.
      struct stat st {};
      if (::fstat(w.fd, &st) != 0) throw_io_error("cannot stat", path, errno);
      if (!w.opened) {
        w.opened = true;
        w.dev = st.st_dev;
        w.ino = st.st_ino;
        w.size = st.st_size;
      } else if (st.st_dev != w.dev || st.st_ino != w.ino || st.st_size < w.size) {
        throw IoError(path + ": replaced or truncated while the merge read it");
      }
    }
    w.start = off;
    for (std::size_t size = window_;; size *= 2) {  // a line longer than the window: a larger one
      w.data.resize(size);
      const ssize_t n = ::pread(w.fd, w.data.data(), size, static_cast<off_t>(off));
      if (n < 0) throw_io_error("cannot read", path, errno);
      w.data.resize(static_cast<std::size_t>(n));
      const std::size_t nl = w.data.find('\n');
      if (nl != std::string::npos) return std::string_view(w.data).substr(0, nl);
      if (static_cast<std::size_t>(n) < size) throw IoError(path + ": changed while being read (no row at byte " +
                                                             std::to_string(off) + ")");
    }
  }
  const JournalIndex& idx_;
  std::vector<Window> windows_;
  std::size_t window_;
  std::size_t max_open_;
  std::deque<std::size_t> open_;  // the files with an open descriptor, oldest first
};

// Names the shards whose rows are missing from a merge: when the given shard
// folders agree on n, a run i belongs to shard i % n + 1, which is either given
// (unfinished: its folder and row count) or not given at all.
std::string incomplete_shards(const std::vector<std::string>& dirs, const JournalIndex& idx, const Sweep& s) {
  const std::string generic = "a shard is missing or unfinished";
  std::vector<std::string> folder_of;  // by k - 1
  long n = 0;
  for (const auto& d : dirs) {
    const std::string f = d + "/shard.json";
    if (!fs::exists(f)) return generic;
    const json j = load_json_file(f);
    if (!j.contains("k") || !j.contains("n") || !j["k"].is_number_integer() || !j["n"].is_number_integer())
      return generic;
    const long k = j["k"].get<long>(), nn = j["n"].get<long>();
    if ((n != 0 && nn != n) || nn < 1 || k < 1 || k > nn) return generic;  // shards of different n
    n = nn;
    folder_of.resize(static_cast<std::size_t>(n));
    folder_of[static_cast<std::size_t>(k - 1)] = d;
  }
  if (n == 0) return generic;
  std::vector<long> have(static_cast<std::size_t>(n), 0), want(static_cast<std::size_t>(n), 0);
  for (std::size_t slot = 0; slot < idx.offsets.size(); ++slot) {
    const std::size_t k0 = static_cast<std::size_t>(static_cast<long>(slot / s.configs.size()) % n);
    ++want[k0];
    if (idx.offsets[slot] != kNoRow) ++have[k0];
  }
  std::string absent, unfinished;
  int named = 0, more = 0;
  for (std::size_t k0 = 0; k0 < have.size(); ++k0) {
    if (have[k0] == want[k0]) continue;
    if (++named > 20) {  // a bounded message, whatever the number of shards
      ++more;
      continue;
    }
    const std::string name = std::to_string(k0 + 1) + "/" + std::to_string(n);
    if (folder_of[k0].empty()) {
      absent += (absent.empty() ? "" : ", ") + name;
    } else {
      unfinished += (unfinished.empty() ? "" : ", ") + name + " in " + folder_of[k0] + " (" +
                    std::to_string(have[k0]) + " of " + std::to_string(want[k0]) + " rows)";
    }
  }
  std::string msg;
  if (!absent.empty()) msg += "shard" + std::string(absent.find(',') == std::string::npos ? " " : "s ") + absent +
                              " not given";
  if (!unfinished.empty()) msg += (msg.empty() ? "" : "; ") + std::string("unfinished: ") + unfinished;
  if (more > 0) msg += "; and " + std::to_string(more) + " more shards";
  return msg + " (finish a shard with `usvbench montecarlo SWEEP --shard k/n --resume --out ITS_FOLDER`)";
}

}  // namespace

JournalIndex index_journals(const std::vector<std::string>& files, const Sweep& s, const TaskSpace& ts) {
  JournalIndex idx;
  idx.offsets.assign(ts.size(), kNoRow);
  idx.status.assign(ts.size(), kNoRecord);
  std::uint64_t base = 0;
  for (const auto& path : files) {
    idx.files.push_back(path);
    idx.bases.push_back(base);
    const JournalScan js = scan_journal(path, s, [&](const JournalEntry& e) {
      if (!ts.shard.holds(e.record.run))
        throw InputError(path + ":" + std::to_string(e.lineno) + ": run " + std::to_string(e.record.run) +
                         " does not belong to shard " + std::to_string(ts.shard.k) + "/" + std::to_string(ts.shard.n));
      const std::size_t slot = ts.slot(e.record.run, e.record.config);
      if (idx.offsets[slot] != kNoRow) {
        // Repeated within one journal (a task redone on resume): the first row
        // counts. In two journals (a merge of overlapping shards, or a shard
        // copied twice, whose rows need not agree): refused.
        if (idx.offsets[slot] < base) {
          const auto it = std::upper_bound(idx.bases.begin(), idx.bases.end(), idx.offsets[slot]);
          const std::string& first = idx.files[static_cast<std::size_t>(it - idx.bases.begin()) - 1];
          throw InputError(path + ":" + std::to_string(e.lineno) + ": run " + std::to_string(e.record.run) +
                           " of configuration " + s.configs[e.record.config].name + " is also in " + first +
                           ": the shards overlap (merge each run from one shard only)");
        }
        return;
      }
      idx.offsets[slot] = base + e.offset;
      idx.status[slot] = static_cast<std::int8_t>(e.record.status);
      ++idx.present;
    });
    base += js.size;
  }
  return idx;
}

void write_sorted_rows(const std::string& path, const Sweep& s, const JournalIndex& idx) {
  AtomicFileWriter out(path);
  out.write(journal_header(s) + "\n");
  RowReader rows(idx);
  for (const std::uint64_t off : idx.offsets) {
    if (off == kNoRow) continue;
    out.write(rows.line_at(off));
    out.write("\n");
  }
  out.commit();
}

SweepSummary summarise_journal(const Sweep& s, const TaskSpace& ts, const JournalIndex& idx, std::size_t budget_bytes) {
  if (idx.files.size() != 1) throw std::invalid_argument("summarise_journal: the index must be of one journal file");
  const std::string& path = idx.files[0];
  const std::size_t nc = ts.configs, nr = static_cast<std::size_t>(ts.held_runs());
  SweepColumns cols;
  cols.runs = nr;
  cols.status.assign(nc * nr, kNoRecord);
  for (std::size_t slot = 0; slot < idx.status.size(); ++slot)
    cols.status[(slot % nc) * nr + slot / nc] = idx.status[slot];
  cols.load = [&](const std::vector<Metric>& metrics, std::vector<std::vector<double>>& out) {
    for (auto& col : out) col.assign(nc * nr, std::numeric_limits<double>::quiet_NaN());
    scan_journal(path, s, [&](const JournalEntry& e) {
      const std::size_t slot = ts.slot(e.record.run, e.record.config);
      if (idx.offsets[slot] != e.offset) return;  // not the row that counts for this task
      const std::size_t cell = e.record.config * nr + slot / nc;
      for (std::size_t k = 0; k < metrics.size(); ++k) out[k][cell] = encode_outcome(e.record, metrics[k]);
    });
  };
  std::vector<std::string> names;
  for (const auto& c : s.configs) names.push_back(c.name);
  return summarise_sweep_columns(names, s.seed, s.bootstrap, cols, metrics_per_pass(nc, nr, budget_bytes));
}

MergedJournal read_shards(const std::vector<std::string>& dirs) {
  if (dirs.empty()) throw InputError("merge: give at least one shard folder");
  MergedJournal m;
  m.source = load_json_file(dirs[0] + "/sweep.json");
  m.sweep = sweep_from_json(m.source, dirs[0]);
  std::vector<std::string> files;
  for (const auto& d : dirs) {
    if (load_json_file(d + "/sweep.json") != m.source) throw InputError(d + ": holds a different sweep than " + dirs[0]);
    files.push_back(d + "/" + kJournalFile);
  }
  m.index = index_journals(files, m.sweep, task_space(m.sweep, Shard{}));
  const long total = m.sweep.runs * static_cast<long>(m.sweep.configs.size());
  if (m.index.present != total)
    throw InputError("merge: " + std::to_string(m.index.present) + " of " + std::to_string(total) +
                     " (run, configuration) rows present; " + incomplete_shards(dirs, m.index, m.sweep));
  return m;
}

void write_merged_journal(const std::string& out, const MergedJournal& m) {
  fs::create_directories(out);
  write_file_atomic(out + "/sweep.json", m.source.dump(2) + "\n");
  write_file_atomic(out + "/shard.json", Shard{}.to_json().dump() + "\n");
  write_sorted_rows(out + "/" + std::string(kJournalFile), m.sweep, m.index);
}

}  // namespace usv
