// Tuning throughput: objective evaluations per second of `usvbench tune` for a
// single-scenario objective (paper_straight) and an 8-draw objective (8 Monte
// Carlo draws of sweeps/paper_straight_mc.json), at 1 and 2 threads. Horizon
// 20 s (simulation.t_final=20) so that an iteration stays short; an evaluation
// of the full 100 s horizon costs about 5x as much.
#include <benchmark/benchmark.h>

#include <string>

#include "core/data_dir.hpp"
#include "experiments/tune/tune.hpp"

namespace {

usv::TuneSpec spec(bool eight_draws) {
  usv::json j = {
      {"base", usv::data_path("scenarios/paper_straight.json")},
      {"parameters",
       {{{"key", "controller.lambda1"}, {"low", 1e2}, {"high", 1e8}, {"scale", "log"}},
        {{"key", "controller.lambda2"}, {"low", 1e2}, {"high", 1e9}, {"scale", "log"}}}},
      {"objective", {{"terms", {{{"metric", usv::metric_name(usv::Metric::itae)}, {"weight", 1.0}}, {{"metric", usv::metric_name(usv::Metric::effort_tau_u)}, {"weight", 0.1}}}}}}};
  if (eight_draws)
    j["train"] = {{"sweep", usv::data_path("sweeps/paper_straight_mc.json")}, {"seed", 5}, {"draws", 8}};
  return usv::tune_from_json(j, ".", {"simulation.t_final=20"});
}

void run(benchmark::State& state, bool eight) {
  const int threads = static_cast<int>(state.range(0));
  const usv::TuneSpec s = spec(eight);
  const std::vector<double> x = {3e4, 2e4};
  const std::vector<double> norm(s.terms.size(), 1.0);
  std::vector<double> tf;
  for (const auto& d : s.train) tf.push_back(d.scenario["simulation"]["t_final"].get<double>());
  long evals = 0;
  for (auto _ : state) {
    const auto m = usv::run_draws(s, s.train, x, threads);
    benchmark::DoNotOptimize(usv::score_metrics(s, norm, m, tf).objective);
    ++evals;
  }
  state.counters["evaluations_per_second"] = benchmark::Counter(static_cast<double>(evals), benchmark::Counter::kIsRate);
}

void BM_TuneEvaluationSingleScenario(benchmark::State& state) { run(state, false); }
void BM_TuneEvaluation8Draws(benchmark::State& state) { run(state, true); }

BENCHMARK(BM_TuneEvaluationSingleScenario)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TuneEvaluation8Draws)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
