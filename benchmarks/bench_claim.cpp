#include "benchmarks/bench_claim.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "benchmarks/bench_states.hpp"

namespace usv {

namespace {

struct Timed {
  BenchConfig cfg;
  std::unique_ptr<BenchLoop> bl;
  RecordedStates states;
  std::vector<double> ns;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// ns per control update over `passes` passes through the recorded states.
double time_passes(const Timed& c, int passes, StateVec& dx) {
  const ClosedLoop& loop = *c.bl->loop;
  const std::size_t n = c.states.size();
  double sink = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int p = 0; p < passes; ++p)
    for (std::size_t i = 0; i < n; ++i) sink += loop.control(c.states.t[i], c.states.x[i], dx)[0];
  const auto t1 = std::chrono::steady_clock::now();
  volatile double keep = sink;  // the calls cannot be dropped
  (void)keep;
  return std::chrono::duration<double, std::nano>(t1 - t0).count() / (static_cast<double>(passes) * n);
}

ControlCost summary(const Timed& c) {
  ControlCost r;
  r.label = c.cfg.label();
  r.median_ns = median(c.ns);
  r.min_ns = *std::min_element(c.ns.begin(), c.ns.end());
  r.max_ns = *std::max_element(c.ns.begin(), c.ns.end());
  r.states = static_cast<int>(c.states.size());
  r.repetitions = static_cast<int>(c.ns.size());
  return r;
}

std::string num(double v, const char* f = "%.0f") {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

ControlCosts measure_control_costs(const ControlCostOptions& opt) {
  if (opt.repetitions < 1 || opt.passes < 1 || opt.states < 1) throw std::invalid_argument("control costs: bad options");
  json base = paper_scenario_json("paper_straight");
  base["simulation"]["t_final"] = opt.t_final;
  std::vector<Timed> cs(3);
  cs[0].cfg = {"binn_ntsm", "binn", "neso"};
  cs[1].cfg = {"ntsm", "exact", "neso"};
  cs[2].cfg = {"binn_ntsm", "filtered", "neso"};
  for (auto& c : cs) {
    c.bl = std::make_unique<BenchLoop>(bench_scenario_json(c.cfg, base));
    c.states = record_states(*c.bl->loop, opt.states);
    if (c.states.size() == 0) throw std::runtime_error("control costs: " + c.cfg.label() + " recorded no state");
  }
  StateVec dx = StateVec::Zero(cs[0].bl->loop->size());
  for (auto& c : cs) {  // warm-up
    dx = StateVec::Zero(c.bl->loop->size());
    time_passes(c, 1, dx);
  }
  // Interleaved, in a rotating order, so that slow phases of the machine hit all three alike.
  for (int r = 0; r < opt.repetitions; ++r)
    for (int k = 0; k < 3; ++k) {
      Timed& c = cs[(r + k) % 3];
      dx = StateVec::Zero(c.bl->loop->size());
      c.ns.push_back(time_passes(c, opt.passes, dx));
    }
  return {summary(cs[0]), summary(cs[1]), summary(cs[2])};
}

std::string binn_cost_verdict(double binn_ns, double exact_ns, double margin) {
  if (!(binn_ns > 0) || !(exact_ns > 0) || !std::isfinite(binn_ns) || !std::isfinite(exact_ns)) return "not testable";
  const double r = binn_ns / exact_ns;
  if (r < 1.0 - margin) return "holds";
  if (r > 1.0 + margin) return "does not hold";
  return "inconclusive";
}

ClaimResult binn_cost_claim(const ControlCosts& c, const DerivativeInstructions& ins, double margin) {
  ClaimResult r;
  r.id = "C10";
  r.claim =
      "Conclusion (2), section 5: the BINN simplifies the controller design, \"resulting in faster derivation and "
      "smaller computational requirements\" (than differentiating the virtual control analytically)";
  const std::string rule = " Holds if BINN is cheaper than exact by more than " + num(100 * margin) +
                           " %, does not hold if dearer by more than " + num(100 * margin) + " %, inconclusive otherwise.";
  r.measurement =
      "binn_ntsm with BINN derivatives against ntsm (same law, exact analytic derivatives) and binn_ntsm with "
      "filtered derivatives, all with NESO: instructions per closed-loop derivative (plant + controller + observer) "
      "counted by callgrind over paper_straight with RK4, when valgrind is installed; beside them the median time "
      "of one control update (ClosedLoop::control) cycled over " + std::to_string(c.binn.states) +
      " closed-loop states recorded from each configuration's paper_straight run, " +
      std::to_string(c.binn.repetitions) + " interleaved repetitions (std::chrono). The verdict uses the " +
      (ins.measured ? "instruction counts (stable on a shared machine)." : "median times (valgrind not available).") +
      rule;
  r.verdict = ins.measured ? binn_cost_verdict(ins.binn, ins.exact, margin)
                           : binn_cost_verdict(c.binn.median_ns, c.exact.median_ns, margin);
  auto show = [](const ControlCost& k) {
    return k.label + " " + num(k.median_ns) + " ns [" + num(k.min_ns) + "–" + num(k.max_ns) + "]";
  };
  std::string counted;
  if (ins.measured)
    counted = "instructions per derivative: " + c.binn.label + " " + num(ins.binn) + ", " + c.exact.label + " " +
              num(ins.exact) + ", " + c.filtered.label + " " + num(ins.filtered) + ", BINN/exact = " +
              num(ins.binn / ins.exact, "%.3f") + "; ";
  else
    counted = "instructions not counted (" + (ins.note.empty() ? std::string("valgrind not installed") : ins.note) + "); ";
  r.numbers = counted + "control update: " + show(c.binn) + "; " + show(c.exact) + "; " + show(c.filtered) +
              "; BINN/exact = " + num(c.binn.median_ns / c.exact.median_ns, "%.3f") + ", BINN/filtered = " +
              num(c.binn.median_ns / c.filtered.median_ns, "%.3f");
  return r;
}

}  // namespace usv
