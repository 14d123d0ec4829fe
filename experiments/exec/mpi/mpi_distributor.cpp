#include "experiments/exec/mpi/mpi_distributor.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>

#include "core/interrupt.hpp"

namespace usv {

namespace {

constexpr int kTagResult = 1;  // worker -> 0: results of the last block (empty: first request)
constexpr int kTagAssign = 2;  // 0 -> worker: {start, count}; count 0 = no more work
constexpr int kTagError = 3;   // worker -> 0: the message of an exception

using Item = std::pair<long, std::string>;

// [count][index, length, bytes]... in native byte order (all ranks run the same binary).
std::string pack(const std::vector<Item>& items) {
  std::string b;
  auto put = [&b](std::int64_t v) { b.append(reinterpret_cast<const char*>(&v), sizeof v); };
  put(static_cast<std::int64_t>(items.size()));
  for (const auto& [i, s] : items) {
    put(i);
    put(static_cast<std::int64_t>(s.size()));
    b += s;
  }
  return b;
}

std::vector<Item> unpack(const char* p, std::size_t n) {
  std::vector<Item> out;
  std::size_t pos = 0;
  auto get = [&]() {
    if (pos + sizeof(std::int64_t) > n) throw std::runtime_error("usvbench-mpi: truncated message");
    std::int64_t v;
    std::memcpy(&v, p + pos, sizeof v);
    pos += sizeof v;
    return v;
  };
  const std::int64_t count = get();
  for (std::int64_t k = 0; k < count; ++k) {
    const long i = static_cast<long>(get());
    const std::size_t len = static_cast<std::size_t>(get());
    if (pos + len > n) throw std::runtime_error("usvbench-mpi: truncated message");
    out.emplace_back(i, std::string(p + pos, len));
    pos += len;
  }
  return out;
}

int g_diagnostic_fd = 2;

// MPI_Abort ends every process without unwinding: the lock file and the
// temporaries of this rank are removed first (on a signal the next run finds
// the folder as after any interrupt), and the job's code is 128 + the signal
// when it ends because of one (mpirun forwards SIGINT and SIGTERM to the ranks).
[[noreturn]] void abort_job(const std::string& what) {
  dprintf(g_diagnostic_fd, "usvbench-mpi: %s; ending the job\n", what.c_str());
  remove_registered_temporaries();
  const int sig = interrupt_signal();
  MPI_Abort(MPI_COMM_WORLD, sig > 0 ? 128 + sig : 1);
  std::abort();
}

void send_bytes(const std::string& b, int dest, int tag) {
  if (b.size() > static_cast<std::size_t>(INT32_MAX)) abort_job("a result message exceeds 2 GB");
  MPI_Send(b.data(), static_cast<int>(b.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD);
}

// Blocks shrink as the work runs out (guided scheduling), so the last blocks
// of a sweep finish close together.
class BlockQueue {
 public:
  BlockQueue(long n, int ranks) : n_(n), ranks_(std::max(1, ranks)) {}
  std::pair<long, long> next() {
    std::lock_guard<std::mutex> g(m_);
    const long left = n_ - next_;
    const long count = std::min(left, std::max(1L, std::min(64L, left / (4L * ranks_))));
    const std::pair<long, long> b{next_, count};
    next_ += count;
    return b;
  }

 private:
  std::mutex m_;
  long n_, next_ = 0;
  int ranks_;
};

std::vector<Item> compute_block(LocalDistributor& local, long start, long count,
                                const TaskDistributor::Compute& compute) {
  std::vector<Item> out;
  out.reserve(static_cast<std::size_t>(count));
  local.run(count, [&](long k) { return compute(start + k); },
            [&out, start](long k, std::string&& s) { out.emplace_back(start + k, std::move(s)); });
  return out;
}

}  // namespace

void set_mpi_diagnostic_fd(int fd) {
  if (fd >= 0) g_diagnostic_fd = fd;
}

MpiDistributor::MpiDistributor() {
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

void MpiDistributor::barrier() { MPI_Barrier(MPI_COMM_WORLD); }

void MpiDistributor::run(long n, const Compute& compute, const Consume& consume) {
  idle_seconds_ = 0;
  if (size_ == 1) {
    local_.run(n, compute, consume);
    return;
  }
  const auto t0 = std::chrono::steady_clock::now();
  if (rank_ == 0)
    coordinate(n, compute, consume);
  else
    work(compute);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Rank 0's own thread never waits for work; its idle share is 0 by construction.
  const double mine = rank_ == 0 || wall <= 0 ? 0.0 : idle_seconds_ / wall;
  idle_fractions_.assign(static_cast<std::size_t>(size_), 0.0);
  MPI_Gather(&mine, 1, MPI_DOUBLE, idle_fractions_.data(), 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
}

void MpiDistributor::coordinate(long n, const Compute& compute, const Consume& consume) {
  BlockQueue queue(n, size_);
  std::mutex done_lock;
  std::vector<Item> done;  // results of rank 0's own thread, consumed by the main thread
  std::string local_error;
  bool local_finished = false;
  std::thread own([&] {
    try {
      for (;;) {
        const auto [start, count] = queue.next();
        if (count == 0) break;
        auto items = compute_block(local_, start, count, compute);
        std::lock_guard<std::mutex> g(done_lock);
        for (auto& it : items) done.push_back(std::move(it));
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> g(done_lock);
      local_error = e.what();
    }
    std::lock_guard<std::mutex> g(done_lock);
    local_finished = true;
  });
  int active = size_ - 1;
  std::string buffer;
  for (;;) {
    std::vector<Item> mine;
    bool finished = false;
    {
      std::lock_guard<std::mutex> g(done_lock);
      mine.swap(done);
      finished = local_finished;
      if (!local_error.empty()) {
        own.detach();
        abort_job("rank 0: " + local_error);
      }
    }
    for (auto& [i, s] : mine) consume(i, std::move(s));
    if (finished && active == 0 && mine.empty()) break;
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (!flag) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      continue;
    }
    int bytes = 0;
    MPI_Get_count(&st, MPI_BYTE, &bytes);
    buffer.resize(static_cast<std::size_t>(bytes));
    MPI_Recv(buffer.data(), bytes, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (st.MPI_TAG == kTagError) abort_job("rank " + std::to_string(st.MPI_SOURCE) + ": " + buffer);
    for (auto& [i, s] : unpack(buffer.data(), buffer.size())) consume(i, std::move(s));
    const auto [start, count] = queue.next();
    const std::int64_t assign[2] = {start, count};
    MPI_Send(assign, 2, MPI_INT64_T, st.MPI_SOURCE, kTagAssign, MPI_COMM_WORLD);
    if (count == 0) --active;
  }
  own.join();
}

void MpiDistributor::work(const Compute& compute) {
  std::string result = pack({});
  for (;;) {
    send_bytes(result, 0, kTagResult);
    std::int64_t assign[2];
    const auto wait = std::chrono::steady_clock::now();
    MPI_Recv(assign, 2, MPI_INT64_T, 0, kTagAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    idle_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - wait).count();
    if (assign[1] == 0) return;
    try {
      result = pack(compute_block(local_, static_cast<long>(assign[0]), static_cast<long>(assign[1]), compute));
    } catch (const std::exception& e) {
      send_bytes(e.what(), 0, kTagError);
      // The coordinator ends the job; wait for that.
      for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
    }
  }
}

std::vector<std::string> MpiDistributor::map_all(long n, const Compute& compute) {
  if (size_ == 1) return local_.map_all(n, compute);
  // This rank's share: i = rank, rank + size, ...
  const long mine = n > rank_ ? (n - rank_ + size_ - 1) / size_ : 0;
  std::vector<Item> items;
  std::string error;
  try {
    local_.run(mine, [&](long k) { return compute(rank_ + k * size_); },
               [&items, this](long k, std::string&& s) { items.emplace_back(rank_ + k * size_, std::move(s)); });
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (!error.empty()) abort_job("rank " + std::to_string(rank_) + ": " + error);
  const std::string packed = pack(items);
  if (packed.size() > static_cast<std::size_t>(INT32_MAX)) abort_job("a result message exceeds 2 GB");
  const int len = static_cast<int>(packed.size());
  std::vector<int> lens(static_cast<std::size_t>(size_)), offs(static_cast<std::size_t>(size_));
  MPI_Allgather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, MPI_COMM_WORLD);
  long total = 0;
  for (int r = 0; r < size_; ++r) {
    offs[static_cast<std::size_t>(r)] = static_cast<int>(total);
    total += lens[static_cast<std::size_t>(r)];
  }
  if (total > INT32_MAX) abort_job("gathered results exceed 2 GB");
  std::string all(static_cast<std::size_t>(total), '\0');
  MPI_Allgatherv(packed.data(), len, MPI_BYTE, all.data(), lens.data(), offs.data(), MPI_BYTE, MPI_COMM_WORLD);
  std::vector<std::string> out(static_cast<std::size_t>(n));
  for (int r = 0; r < size_; ++r)
    for (auto& [i, s] : unpack(all.data() + offs[static_cast<std::size_t>(r)], static_cast<std::size_t>(lens[static_cast<std::size_t>(r)])))
      out[static_cast<std::size_t>(i)] = std::move(s);
  return out;
}

}  // namespace usv
