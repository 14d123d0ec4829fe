// MpiDistributor::check_same_setup and report_start_failure: every rank's
// set-up items reach every rank (MPI_Allgatherv), and every rank draws the same
// verdict from the same bytes, so that all of them refuse together or go on
// together (experiments/exec/task_distributor.hpp).
#include <mpi.h>

#include <cstdint>
#include <cstring>
#include <string>

#include "core/params.hpp"
#include "experiments/exec/mpi/mpi_distributor.hpp"

namespace usv {

namespace {

// The one item of a rank that left the command before its check: "exit code, message".
const char* const kStartFailure = "\x01start failure";
constexpr std::size_t kShown = 200;  // characters of a value shown in a message

void put(std::string& b, const std::string& s) {
  const std::uint64_t n = s.size();
  b.append(reinterpret_cast<const char*>(&n), sizeof n);
  b += s;
}

// [count][name length][name][value length][value]..., native byte order (one binary on every rank).
std::string encode(const TaskDistributor::SetupItems& items) {
  std::string b;
  put(b, std::to_string(items.size()));
  for (const auto& [k, v] : items) {
    put(b, k);
    put(b, v);
  }
  return b;
}

TaskDistributor::SetupItems decode(const char* p, std::size_t n) {
  std::size_t pos = 0;
  auto get = [&]() {
    std::uint64_t len = 0;
    if (pos + sizeof len > n) throw std::runtime_error("usvbench-mpi: truncated set-up message");
    std::memcpy(&len, p + pos, sizeof len);
    pos += sizeof len;
    if (len > n - pos) throw std::runtime_error("usvbench-mpi: truncated set-up message");
    std::string s(p + pos, static_cast<std::size_t>(len));
    pos += static_cast<std::size_t>(len);
    return s;
  };
  const unsigned long count = std::stoul(get());
  TaskDistributor::SetupItems items;
  for (unsigned long i = 0; i < count; ++i) {
    std::string k = get();
    items.emplace_back(std::move(k), get());
  }
  return items;
}

// Every rank's bytes, in rank order.
std::vector<TaskDistributor::SetupItems> exchange(const std::string& mine, int size) {
  if (mine.size() > static_cast<std::size_t>(INT32_MAX / 64)) throw InputError("usvbench-mpi: the set-up exceeds 32 MB");
  const int len = static_cast<int>(mine.size());
  std::vector<int> lens(static_cast<std::size_t>(size)), offs(static_cast<std::size_t>(size));
  MPI_Allgather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, MPI_COMM_WORLD);
  long total = 0;
  for (int r = 0; r < size; ++r) {
    offs[static_cast<std::size_t>(r)] = static_cast<int>(total);
    total += lens[static_cast<std::size_t>(r)];
  }
  std::string all(static_cast<std::size_t>(total), '\0');
  MPI_Allgatherv(mine.data(), len, MPI_BYTE, all.data(), lens.data(), offs.data(), MPI_BYTE, MPI_COMM_WORLD);
  std::vector<TaskDistributor::SetupItems> out;
  for (int r = 0; r < size; ++r)
    out.push_back(decode(all.data() + offs[static_cast<std::size_t>(r)], static_cast<std::size_t>(lens[static_cast<std::size_t>(r)])));
  return out;
}

bool failed(const TaskDistributor::SetupItems& items) { return items.size() == 1 && items[0].first == kStartFailure; }

std::string shown(const std::string& v) {
  if (v.size() <= kShown) return "\"" + v + "\"";
  return "\"" + v.substr(0, kShown) + "\"... (" + std::to_string(v.size()) + " characters)";
}

// The first rank that could not start or whose items differ from rank 0's, as an InputError.
void verdict(const std::vector<TaskDistributor::SetupItems>& all) {
  const std::string why = ": every rank of an MPI job must run the same command on the same inputs";
  if (failed(all[0])) throw InputError("rank 0 could not start (see its message)");
  const auto& ref = all[0];
  for (std::size_t r = 1; r < all.size(); ++r) {
    const std::string rank = "rank " + std::to_string(r);
    const auto& mine = all[r];
    if (failed(mine)) {
      std::string m = mine[0].second;  // "<exit code> <message>"
      const auto sp = m.find(' ');
      const std::string code = m.substr(0, sp);
      m = sp == std::string::npos ? "" : m.substr(sp + 1);
      throw InputError(rank + " could not start (exit " + code + ")" + (m.empty() ? std::string() : ": " + m));
    }
    for (std::size_t i = 0; i < ref.size() || i < mine.size(); ++i) {
      if (i >= mine.size()) throw InputError(rank + " has no " + ref[i].first + " where rank 0 has " + shown(ref[i].second) + why);
      if (i >= ref.size() || mine[i].first != ref[i].first)
        throw InputError(rank + " has " + mine[i].first + " where rank 0 has " +
                         (i < ref.size() ? ref[i].first : std::string("nothing")) + why);
      if (mine[i].second != ref[i].second)
        throw InputError(rank + " differs from rank 0 in " + ref[i].first + " (rank 0: " + shown(ref[i].second) +
                         ", " + rank + ": " + shown(mine[i].second) + ")" + why);
    }
  }
}

}  // namespace

void MpiDistributor::check_same_setup(const SetupItems& items) {
  setup_checked_ = true;
  if (size_ > 1) verdict(exchange(encode(items), size_));
  if (after_check_) after_check_();
}

void MpiDistributor::report_start_failure(int exit_code, const std::string& message) {
  setup_checked_ = true;
  if (size_ > 1) exchange(encode({{kStartFailure, std::to_string(exit_code) + " " + message}}), size_);
}

}  // namespace usv
