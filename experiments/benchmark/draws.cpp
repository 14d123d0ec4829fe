// The draws of a benchmark as one flat list, a controller's runs on them and
// the per-draw score. The score is tune's J_d (docs/tuning.md "What an
// evaluation is") with the normalisers of the draw's task, so that tasks
// weigh alike; the training objective is the task-weighted mean of the
// per-task mean scores.
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "core/interrupt.hpp"
#include "experiments/benchmark/internal.hpp"
#include "experiments/exec/task_distributor.hpp"
#include "experiments/exec/task_pool.hpp"
#include "experiments/run/run.hpp"
#include "experiments/sim/scenario.hpp"
#include "experiments/tune/internal.hpp"

namespace usv {
namespace benchmark_detail {

std::vector<DrawRef> train_refs(const Suite& s) {
  std::vector<DrawRef> r;
  for (std::size_t t = 0; t < s.tasks.size(); ++t)
    for (std::size_t d = 0; d < s.tasks[t].train.size(); ++d) r.push_back({t, false, d});
  return r;
}

std::vector<DrawRef> all_refs(const Suite& s) {
  std::vector<DrawRef> r;
  for (std::size_t t = 0; t < s.tasks.size(); ++t) {
    for (std::size_t d = 0; d < s.tasks[t].train.size(); ++d) r.push_back({t, false, d});
    for (std::size_t d = 0; d < s.tasks[t].heldout.size(); ++d) r.push_back({t, true, d});
  }
  return r;
}

const RunDraw& draw_of(const Suite& s, const DrawRef& r) {
  const SuiteTask& t = s.tasks[r.task];
  return r.heldout ? t.heldout[r.index] : t.train[r.index];
}

namespace {
std::string draw_label(const Suite& s, const DrawRef& r) {
  return "task " + s.tasks[r.task].name + ", " + (r.heldout ? "held-out" : "training") + " draw " +
         std::to_string(r.index) + " (seed " + std::to_string(draw_of(s, r).seed) + ")";
}
}  // namespace

std::vector<RunMetrics> run_refs(const Suite& s, std::size_t c, const std::vector<double>* gains,
                                 const std::vector<DrawRef>& refs, int threads, const std::function<void()>& on_draw) {
  // A failure inside a run (a plug-in's compute that throws) names the draw and the controller.
  auto task = [&](long i) {
    const DrawRef& r = refs[static_cast<std::size_t>(i)];
    RunMetrics m;
    try {
      m = run_in_memory(build_scenario(controller_scenario(s, c, r.task, draw_of(s, r).scenario, gains))).metrics;
    } catch (const Interrupted&) {
      throw;
    } catch (const InputError& e) {
      throw InputError(draw_label(s, r) + ", controller " + s.controllers[c].name + ": " + e.what());
    } catch (const std::exception& e) {
      throw std::runtime_error(draw_label(s, r) + ", controller " + s.controllers[c].name + ": " + e.what());
    }
    return m;
  };
  const long n = static_cast<long>(refs.size());
  TaskDistributor& dist = task_distributor(threads);
  if (dist.processes() == 1)  // consume runs under one lock: on_draw one call at a time
    return run_tasks<RunMetrics>(n, threads, task, [&](long, const RunMetrics&) {
      if (on_draw) on_draw();
    });
  // Every rank receives every draw's metrics in draw order (run_metrics of experiments/tune/tune.hpp).
  const std::vector<std::string> all = dist.map_all(n, [&](long i) { return tune_detail::encode_metrics(task(i)); });
  std::vector<RunMetrics> out;
  out.reserve(all.size());
  for (const auto& b : all) {
    out.push_back(tune_detail::decode_metrics(b));
    if (on_draw) on_draw();
  }
  return out;
}

double draw_score(const Suite& s, const Norms& n, std::size_t t, const RunMetrics& m) {
  const TuneSpec& spec = s.controllers[0].tune[t];
  const double tf = json_at(s.tasks[t].scenario, "simulation.t_final")->get<double>();
  return score_metrics(spec, n[t], {m}, {tf}).objective;
}

Objective weighted_objective(const Suite& s, const Norms& n, const std::vector<DrawRef>& refs,
                             const std::vector<RunMetrics>& m) {
  Objective o;
  o.per_task.assign(s.tasks.size(), 0.0);
  std::vector<double> count(s.tasks.size(), 0.0);
  for (std::size_t i = 0; i < refs.size(); ++i) {
    o.per_task[refs[i].task] += draw_score(s, n, refs[i].task, m[i]);
    count[refs[i].task] += 1;
  }
  double wsum = 0, total = 0;
  for (std::size_t t = 0; t < s.tasks.size(); ++t) {
    if (count[t] > 0) o.per_task[t] /= count[t];
    total += s.tasks[t].weight * o.per_task[t];
    wsum += s.tasks[t].weight;
  }
  o.value = total / wsum;
  return o;
}

std::string hex_bits(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  char h[17];
  std::snprintf(h, sizeof h, "%016llx", static_cast<unsigned long long>(b));
  return h;
}

double from_hex_bits(const std::string& h) {
  if (h.size() != 16 || h.find_first_not_of("0123456789abcdef") != std::string::npos)
    throw std::runtime_error("not 16 hex digits: \"" + h.substr(0, 32) + "\"");
  const std::uint64_t b = std::stoull(h, nullptr, 16);
  double v = 0;
  std::memcpy(&v, &b, sizeof v);
  return v;
}

std::string fnv_hex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char ch : text) {
    h ^= ch;
    h *= 1099511628211ULL;
  }
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

}  // namespace benchmark_detail
}  // namespace usv
