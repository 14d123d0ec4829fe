#include "benchmarks/bench_suite.hpp"

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <mutex>

#include "benchmarks/bench_states.hpp"
#include "experiments/run/run.hpp"
#include "integrators/rk4.hpp"

namespace usv::bench {

namespace {

// A closed loop and the states recorded from its paper_straight run.
struct Prepared {
  explicit Prepared(const BenchConfig& c) : bl(bench_scenario_json(c, paper_scenario_json("paper_straight"))) {
    states = record_states(*bl.loop, 1000);
  }
  BenchLoop bl;
  RecordedStates states;
};

// Recorded the first time a benchmark of the configuration runs (registration stays cheap).
std::shared_ptr<const Prepared> prepared(const BenchConfig& c) {
  static std::mutex m;
  static std::map<std::string, std::shared_ptr<const Prepared>> cache;
  std::lock_guard<std::mutex> lock(m);
  auto& p = cache[c.label()];
  if (!p) p = std::make_shared<const Prepared>(c);
  return p;
}

bool usable(benchmark::State& state, const Prepared& p) {
  if (p.states.size() == 0) {
    state.SkipWithError("the paper_straight run diverged before the first recorded state");
    return false;
  }
  return true;
}

void counters(benchmark::State& state, const Prepared& p) {
  state.counters["states"] = static_cast<double>(p.states.size());
  state.counters["state_size"] = p.bl.loop->size();
}

void bm_control(benchmark::State& state, const BenchConfig& c) {
  const auto p = prepared(c);
  if (!usable(state, *p)) return;
  const ClosedLoop& loop = *p->bl.loop;
  const auto& xs = p->states.x;
  const auto& ts = p->states.t;
  const std::size_t n = xs.size();
  StateVec dx = StateVec::Zero(loop.size());
  std::size_t i = 0;
  for (auto _ : state) {
    Vec3 tau = loop.control(ts[i], xs[i], dx);
    benchmark::DoNotOptimize(tau);
    benchmark::DoNotOptimize(dx.data());
    benchmark::ClobberMemory();
    if (++i == n) i = 0;
  }
  counters(state, *p);
}

void bm_derivative(benchmark::State& state, const BenchConfig& c) {
  const auto p = prepared(c);
  if (!usable(state, *p)) return;
  const ClosedLoop& loop = *p->bl.loop;
  const auto& xs = p->states.x;
  const auto& ts = p->states.t;
  const std::size_t n = xs.size();
  StateVec dx(loop.size());
  std::size_t i = 0;
  for (auto _ : state) {
    loop.derivative(ts[i], xs[i], dx);
    benchmark::DoNotOptimize(dx.data());
    benchmark::ClobberMemory();
    if (++i == n) i = 0;
  }
  counters(state, *p);
}

void bm_rk4_step(benchmark::State& state, const BenchConfig& c) {
  const auto p = prepared(c);
  if (!usable(state, *p)) return;
  const ClosedLoop& loop = *p->bl.loop;
  const auto& xs = p->states.x;
  const auto& ts = p->states.t;
  const std::size_t n = xs.size();
  const double dt = p->bl.scenario->sim.dt;
  StateVec x(loop.size()), k1(loop.size());
  Rk4Workspace<StateVec> ws(loop.size());
  auto f = [&loop](double t, const StateVec& y, StateVec& dy) { loop.derivative(t, y, dy); };
  std::size_t i = 0;
  for (auto _ : state) {
    x = xs[i];
    f(ts[i], x, k1);
    rk4_step(f, ts[i], dt, x, k1, ws);
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
    if (++i == n) i = 0;
  }
  counters(state, *p);
}

// A whole run of `scenario` with `sets` applied (metrics only, no files).
void bm_run(benchmark::State& state, const std::string& scenario, const std::vector<std::string>& sets) {
  json j = paper_scenario_json(scenario);
  apply_overrides(j, sets);
  const Scenario s = build_scenario(j);
  long steps = 0, rejected = 0;
  bool diverged = false;
  for (auto _ : state) {
    const RunOutcome r = run_in_memory(s);
    benchmark::DoNotOptimize(r.metrics);
    steps = r.status.steps;
    rejected = r.status.rejected_steps;
    diverged = r.status.diverged;
  }
  state.counters["steps"] = static_cast<double>(steps);
  if (s.sim.integrator == "dp5") state.counters["rejected_steps"] = static_cast<double>(rejected);
  state.counters["simulated_s"] = s.sim.t_final;
  if (diverged) state.SkipWithError("the run diverged");
}

}  // namespace

const std::vector<std::string>& per_state_kinds() {
  static const std::vector<std::string> k = {"control", "derivative", "rk4_step"};
  return k;
}

const std::vector<BenchInfo>& register_all() {
  static const std::vector<BenchInfo> list = [] {
    std::vector<BenchInfo> out;
    for (const BenchConfig& c : bench_configs()) {
      for (const std::string& kind : per_state_kinds()) {
        const std::string name = kind + "/" + c.label();
        auto* fn = kind == "control" ? &bm_control : kind == "derivative" ? &bm_derivative : &bm_rk4_step;
        benchmark::RegisterBenchmark(name.c_str(), [fn, c](benchmark::State& st) { fn(st, c); });
        out.push_back({name, c.controller, c.derivatives, c.observer, kind});
      }
    }
    // Whole runs, the scenarios' own configuration (binn_ntsm, BINN derivatives, NESO).
    const std::vector<std::string> dp5 = {"simulation.integrator=dp5", "simulation.rtol=1e-3",
                                          "simulation.atol=1e-6"};  // ode45's defaults
    for (const std::string sc : {"paper_straight", "paper_circle"}) {
      for (const std::string integ : {"rk4", "dp5"}) {
        const std::string name = "run/" + sc + "/" + integ;
        const std::vector<std::string> sets =
            integ == "rk4" ? std::vector<std::string>{"simulation.integrator=rk4", "simulation.dt=1e-3"} : dp5;
        benchmark::RegisterBenchmark(name.c_str(), [sc, sets](benchmark::State& st) { bm_run(st, sc, sets); })
            ->Unit(benchmark::kMillisecond);
        out.push_back({name, "binn_ntsm", "binn", "neso", "run:" + sc + ":" + integ});
      }
    }
    // Cost scaling of paper_straight with RK4: horizon at dt 1e-3, step at a 10 s horizon.
    for (const std::string T : {"10", "20", "40"}) {
      const std::string name = "scaling/horizon:" + T + "s";
      const std::vector<std::string> sets = {"simulation.t_final=" + T, "simulation.dt=1e-3"};
      benchmark::RegisterBenchmark(name.c_str(), [sets](benchmark::State& st) { bm_run(st, "paper_straight", sets); })
          ->Unit(benchmark::kMillisecond);
      out.push_back({name, "binn_ntsm", "binn", "neso", "horizon:" + T + "s"});
    }
    for (const std::string dt : {"1e-3", "5e-4"}) {
      const std::string name = "scaling/dt:" + dt;
      const std::vector<std::string> sets = {"simulation.t_final=10", "simulation.dt=" + dt};
      benchmark::RegisterBenchmark(name.c_str(), [sets](benchmark::State& st) { bm_run(st, "paper_straight", sets); })
          ->Unit(benchmark::kMillisecond);
      out.push_back({name, "binn_ntsm", "binn", "neso", "dt:" + dt});
    }
    register_montecarlo(out);
    return out;
  }();
  return list;
}

}  // namespace usv::bench
