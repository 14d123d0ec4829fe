// Running one candidate of `usvbench tune` on its draws. In one process the
// draws are tasks of the run engine (experiments/exec/task_pool.hpp), typed; in an
// MPI job (usvbench-mpi) they are spread over the ranks by the installed
// TaskDistributor, and map_all hands every rank every draw's metrics in draw
// order, so that every rank scores the same numbers and the optimiser takes
// the same path on every rank. Between processes RunMetrics travels as its
// exact bits. Either way the result is a pure function of (x, draws).
#include <cstring>
#include <stdexcept>

#include "experiments/run/run.hpp"
#include "experiments/exec/task_pool.hpp"
#include "experiments/sim/scenario.hpp"
#include "experiments/exec/task_distributor.hpp"
#include "experiments/tune/internal.hpp"

namespace usv {

namespace tune_detail {

// [kMetricCount doubles][diverged: 1 byte][diverged_time: double], native byte order
// (every rank runs the same binary).
std::string encode_metrics(const RunMetrics& m) {
  std::string b(sizeof(double) * kMetricCount + 1 + sizeof(double), '\0');
  std::memcpy(b.data(), m.v.data(), sizeof(double) * kMetricCount);
  b[sizeof(double) * kMetricCount] = m.diverged ? 1 : 0;
  std::memcpy(b.data() + sizeof(double) * kMetricCount + 1, &m.diverged_time, sizeof(double));
  return b;
}

RunMetrics decode_metrics(const std::string& b) {
  if (b.size() != sizeof(double) * kMetricCount + 1 + sizeof(double))
    throw std::runtime_error("tune: a metrics message of the wrong size (" + std::to_string(b.size()) + " bytes)");
  RunMetrics m;
  std::memcpy(m.v.data(), b.data(), sizeof(double) * kMetricCount);
  m.diverged = b[sizeof(double) * kMetricCount] != 0;
  std::memcpy(&m.diverged_time, b.data() + sizeof(double) * kMetricCount + 1, sizeof(double));
  return m;
}

}  // namespace tune_detail

std::vector<RunMetrics> run_metrics(long n, int threads, const std::function<json(long)>& scenario) {
  auto task = [&](long i) { return run_in_memory(build_scenario(scenario(i))).metrics; };
  TaskDistributor& dist = task_distributor(threads);
  if (dist.processes() == 1) return run_tasks<RunMetrics>(n, threads, task);
  const std::vector<std::string> all = dist.map_all(n, [&](long i) { return tune_detail::encode_metrics(task(i)); });
  std::vector<RunMetrics> out;
  out.reserve(all.size());
  for (const auto& b : all) out.push_back(tune_detail::decode_metrics(b));
  return out;
}

std::vector<RunMetrics> run_draws(const TuneSpec& s, const std::vector<TuneDraw>& draws, const std::vector<double>& x,
                                  int threads) {
  return run_metrics(static_cast<long>(draws.size()), threads,
                     [&](long i) { return candidate_scenario(s, draws[static_cast<std::size_t>(i)].scenario, x); });
}

}  // namespace usv
