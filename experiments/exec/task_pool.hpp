// The run engine: runs n independent tasks (indices 0..n-1) on OpenMP threads
// and collects their results. Shared by `montecarlo` (and meant for `tune`,
// `benchmark` and a later MPI engine, which only need another scheduler with the
// same contract):
//   * scheduling: OpenMP `schedule(dynamic, 1)`: a free thread takes the next
//     index, so long and short runs balance;
//   * a task is a pure function of its index (its seed derives from the index),
//     so every result is the same bits whatever the thread count and order;
//   * consume(i, result), if given, is called once per finished task, in
//     completion order, under one lock (one caller at a time): the place for a
//     journal writer and a progress bar;
//   * the returned vector holds the results ORDERED by index (for_each_task:
//     the same without keeping them, for results that go straight to a file);
//   * an exception in a task does not stop the others; after all tasks ran,
//     the exception of the lowest failing index is rethrown (its type kept),
//     and the failed indices have no result and no consume() call;
//   * once SIGINT/SIGTERM arrived (core/interrupt.hpp) no further task starts,
//     and Interrupted is thrown when the running ones have finished: otherwise
//     every remaining task of a large sweep would start only to stop at its
//     first check, outlasting the grace period of the forced exit.
#pragma once

#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

#include "core/interrupt.hpp"

namespace usv {

// The largest accepted --threads.
constexpr int kMaxThreads = 1024;

// The thread count to use: `requested` in [1, kMaxThreads], or 0 for the OpenMP
// default (all cores, or OMP_NUM_THREADS). Anything else throws InputError
// naming --threads.
int resolve_threads(int requested);

// Runs body(i) for i in [0, n) on resolve_threads(threads) OpenMP threads
// (dynamic schedule, chunk 1). body must not throw (run_tasks wraps it).
void parallel_for_dynamic(long n, int threads, const std::function<void(long)>& body);

// Runs task(i) for i in [0, n) and hands each result to consume(i, result)
// (moved), under one lock, in completion order; nothing is kept, so memory
// does not grow with n (the Monte Carlo journal writer). Errors as run_tasks:
// a task or consume() that throws does not stop the others, and the exception
// of the lowest failing index is rethrown at the end.
template <class Result>
void for_each_task(long n, int threads, const std::function<Result(long)>& task,
                   const std::function<void(long, Result&&)>& consume) {
  std::vector<std::pair<long, std::exception_ptr>> errors;
  std::mutex lock;
  parallel_for_dynamic(n, threads, [&](long i) {
    if (interrupted()) return;
    try {
      Result r = task(i);
      std::lock_guard<std::mutex> g(lock);
      consume(i, std::move(r));
    } catch (...) {
      std::lock_guard<std::mutex> g(lock);
      errors.emplace_back(i, std::current_exception());
    }
  });
  throw_if_interrupted();
  if (!errors.empty()) {
    auto first = errors.front();
    for (const auto& e : errors)
      if (e.first < first.first) first = e;
    std::rethrow_exception(first.second);
  }
}

template <class Result>
std::vector<Result> run_tasks(long n, int threads, const std::function<Result(long)>& task,
                              const std::function<void(long, const Result&)>& consume = {}) {
  std::vector<std::optional<Result>> slots(static_cast<std::size_t>(n > 0 ? n : 0));
  for_each_task<Result>(n, threads, task, [&](long i, Result&& r) {
    if (consume) consume(i, r);
    slots[static_cast<std::size_t>(i)] = std::move(r);
  });
  std::vector<Result> out;
  out.reserve(slots.size());
  for (auto& s : slots) out.push_back(std::move(*s));
  return out;
}

}  // namespace usv
