// The tasks of a sweep (shards, task space, the done set) and the journal
// file of a sweep folder: opening it for a fresh or resumed sweep, appending
// rows through the journal primitive (experiments/io/journal_file.hpp).
#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "core/io.hpp"
#include "core/json_file.hpp"
#include "experiments/io/journal_file.hpp"
#include "experiments/io/output_dir.hpp"
#include "experiments/montecarlo/journal.hpp"

namespace usv {

namespace fs = std::filesystem;

void Shard::validate() const {
  if (n < 1 || k < 1 || k > n) throw InputError("--shard: expected k/n with 1 <= k <= n");
}

TaskSpace task_space(const Sweep& s, const Shard& shard) {
  TaskSpace ts;
  ts.runs = s.runs;
  ts.configs = s.configs.size();
  ts.shard = shard;
  return ts;
}

DoneSet::DoneSet(std::size_t size) : size_(size), words_((size + 63) / 64, 0) {}

bool DoneSet::insert(std::size_t slot) {
  std::uint64_t& w = words_[slot / 64];
  const std::uint64_t bit = std::uint64_t{1} << (slot % 64);
  if (w & bit) return false;
  w |= bit;
  ++count_;
  return true;
}

void DoneSet::freeze() {
  todo_before_.assign(words_.size() + 1, 0);
  for (std::size_t w = 0; w < words_.size(); ++w) todo_before_[w + 1] = todo_before_[w] + free_bits(w);
}

std::size_t DoneSet::free_bits(std::size_t w) const {
  const std::size_t valid = std::min<std::size_t>(64, size_ - w * 64);
  const std::uint64_t mask = valid == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << valid) - 1;
  return static_cast<std::size_t>(__builtin_popcountll(~words_[w] & mask));
}

std::size_t DoneSet::todo(std::size_t t) const {
  if (t >= todo_count() || todo_before_.empty())
    throw std::out_of_range("DoneSet::todo: task " + std::to_string(t) + " of " + std::to_string(todo_count()));
  // The word holding the t-th free bit, then that bit within the word.
  const auto it = std::upper_bound(todo_before_.begin(), todo_before_.end(), t);
  const std::size_t w = static_cast<std::size_t>(it - todo_before_.begin()) - 1;
  std::uint64_t free = ~words_[w];
  for (std::size_t k = t - todo_before_[w]; k > 0; --k) free &= free - 1;  // drop the lower free bits
  return w * 64 + static_cast<std::size_t>(__builtin_ctzll(free));
}

namespace {

// Marks the rows of a journal done; a row of a run outside the shard is an InputError.
JournalScan mark_done(const std::string& path, const Sweep& s, const TaskSpace& ts, DoneSet& done) {
  return scan_journal(path, s, [&](const JournalEntry& e) {
    if (!ts.shard.holds(e.record.run))
      throw InputError(path + ":" + std::to_string(e.lineno) + ": run " + std::to_string(e.record.run) +
                       " does not belong to shard " + std::to_string(ts.shard.k) + "/" + std::to_string(ts.shard.n));
    done.insert(ts.slot(e.record.run, e.record.config));
  });
}

}  // namespace

DoneSet read_done(const std::string& path, const Sweep& s, const Shard& shard) {
  const TaskSpace ts = task_space(s, shard);
  DoneSet done(ts.size());
  mark_done(path, s, ts, done);
  return done;
}

DoneSet open_journal(const std::string& out, const Sweep& s, const Shard& shard, bool resume, const json& plugins) {
  shard.validate();
  const std::string journal = out + "/" + kJournalFile;
  const TaskSpace ts = task_space(s, shard);
  DoneSet done(ts.size());
  JournalScan js;
  if (fs::exists(journal)) {
    if (!resume)
      throw InputError(out + ": already holds a sweep (" + kJournalFile +
                       "); pass --resume to continue it or choose another --out");
    if (load_json_file(out + "/sweep.json") != s.source)
      throw InputError(out + "/sweep.json: a different sweep is stored there; cannot resume");
    const json stored = load_json_file(out + "/shard.json");
    if (stored != shard.to_json())
      throw InputError(out + "/shard.json: stored shard " + stored.dump() + " differs from --shard");
    // A plug-in rebuilt since would mix its runs with the old file's: its bytes must match.
    const json ran_with = fs::exists(out + "/plugins.json") ? load_json_file(out + "/plugins.json") : json::array();
    if (ran_with != plugins)
      throw InputError("--resume: " + out + " was run with the plug-ins " + ran_with.dump() + " (file digests), not " +
                       plugins.dump() + "; cannot resume (a plug-in file has changed, or another one is loaded)");
    js = mark_done(journal, s, ts, done);
  }
  fs::create_directories(out);
  try {
    write_file_atomic(out + "/sweep.json", s.source.dump(2) + "\n");
    write_file_atomic(out + "/shard.json", shard.to_json().dump() + "\n");
    if (!plugins.empty()) write_file_atomic(out + "/plugins.json", plugins.dump() + "\n");
    // The journal holds exactly the complete rows: a new one its header; an
    // interrupted one loses its torn last line (cut off in place, not copied).
    if (!js.exists || js.complete == 0) {
      create_journal(journal, journal_header(s) + "\n");
    } else if (js.complete < js.size) {
      truncate_journal(journal, js.complete);
    }
  } catch (...) {
    // A new sweep that could not start (a full disk) leaves nothing: the folder
    // is then no unfinished montecarlo, and the lock removes it if it made it.
    if (!js.exists) {
      std::error_code ec;
      for (const char* f : {"sweep.json", "shard.json", "plugins.json", kJournalFile}) fs::remove(out + "/" + f, ec);
    }
    throw;
  }
  return done;
}

}  // namespace usv
