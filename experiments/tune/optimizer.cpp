#include "experiments/tune/optimizer.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

#include <nlopt.h>

#include "core/params.hpp"

namespace usv {

double to_unit(const TuneParam& p, double x) {
  if (p.high <= p.low) return 0.0;
  const double u = p.log ? (std::log10(x) - std::log10(p.low)) / (std::log10(p.high) - std::log10(p.low))
                         : (x - p.low) / (p.high - p.low);
  return std::clamp(u, 0.0, 1.0);
}

double from_unit(const TuneParam& p, double u) {
  u = std::clamp(u, 0.0, 1.0);
  const double x = p.log ? std::pow(10.0, std::log10(p.low) + u * (std::log10(p.high) - std::log10(p.low)))
                         : p.low + u * (p.high - p.low);
  return std::clamp(x, p.low, p.high);
}

const std::vector<std::string>& supported_algorithms() {
  static const std::vector<std::string> names = {"GN_CRS2_LM",  "GN_ISRES",   "GN_DIRECT_L",   "GN_ESCH",
                                                 "GN_MLSL_LDS", "LN_BOBYQA",  "LN_SBPLX",      "LN_NELDERMEAD",
                                                 "LN_COBYLA"};
  return names;
}

std::string supported_algorithms_joined() {
  std::string s;
  for (const auto& n : supported_algorithms()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

void check_algorithm(const std::string& name, const std::string& key) {
  const auto& all = supported_algorithms();
  if (std::find(all.begin(), all.end(), name) == all.end() ||
      nlopt_algorithm_from_string(name.c_str()) == static_cast<nlopt_algorithm>(-1))
    throw InputError(key + ": unknown algorithm \"" + name + "\" (valid: " + supported_algorithms_joined() + ")");
}

bool is_global_algorithm(const std::string& name) { return name.rfind("GN_", 0) == 0; }

namespace {

const char* result_name(nlopt_result r) {
  const char* s = nlopt_result_to_string(r);
  return s ? s : "UNKNOWN";
}

// State shared with the C callback of one stage.
struct StageState {
  const std::vector<TuneParam>* params;
  const OptimizerObjective* f;
  const std::function<bool()>* should_stop;
  std::string phase;
  long limit = 0;     // evaluations this stage may use
  long used = 0;
  nlopt_opt opt = nullptr;
  OptimizeResult* result;
  std::exception_ptr error;
};

double stage_callback(unsigned n, const double* u, double* grad, void* data) {
  (void)grad;  // derivative-free algorithms only
  auto* st = static_cast<StageState*>(data);
  if (st->error || st->used >= st->limit || st->result->stopped) {
    nlopt_force_stop(st->opt);
    return st->result->evaluations > 0 ? st->result->best_value : std::numeric_limits<double>::max();
  }
  std::vector<double> x(n);
  for (unsigned i = 0; i < n; ++i) x[i] = from_unit((*st->params)[i], u[i]);
  double v = 0;
  try {
    v = (*st->f)(x, st->phase);
  } catch (...) {
    st->error = std::current_exception();
    nlopt_force_stop(st->opt);
    return std::numeric_limits<double>::max();
  }
  if (std::isnan(v)) v = std::numeric_limits<double>::max();
  ++st->used;
  OptimizeResult& r = *st->result;
  if (r.evaluations == 0 || v < r.best_value) {
    r.best_value = v;
    r.best = x;
  }
  ++r.evaluations;
  if (*st->should_stop && (*st->should_stop)()) {
    r.stopped = true;
    nlopt_force_stop(st->opt);
  }
  if (st->used >= st->limit) nlopt_force_stop(st->opt);
  return v;
}

nlopt_opt make_opt(const std::string& name, unsigned n, const OptimizerSettings& s, bool for_local) {
  nlopt_opt o = nlopt_create(nlopt_algorithm_from_string(name.c_str()), n);
  if (!o) throw std::runtime_error("nlopt_create(" + name + ") failed");
  nlopt_set_xtol_rel(o, s.xtol_rel);
  nlopt_set_ftol_rel(o, s.ftol_rel);
  if (!is_global_algorithm(name)) {
    std::vector<double> step(n, s.initial_step);
    nlopt_set_initial_step(o, step.data());
  }
  if (for_local) {
    // MLSL's local searches stop on looser tolerances so that several basins get a look.
    nlopt_set_xtol_rel(o, std::max(s.xtol_rel, 1e-4));
    nlopt_set_ftol_rel(o, std::max(s.ftol_rel, 1e-6));
  }
  return o;
}

// One stage from `x0` (unit coordinates); returns NLopt's result.
nlopt_result run_stage(const std::string& name, const std::vector<TuneParam>& params, const OptimizerSettings& s,
                       std::uint64_t seed, long limit, std::vector<double> x0, const OptimizerObjective& f,
                       const std::function<bool()>& should_stop, OptimizeResult& r) {
  const unsigned n = static_cast<unsigned>(params.size());
  nlopt_srand(static_cast<unsigned long>(seed));
  nlopt_opt o = make_opt(name, n, s, false);
  std::vector<double> lo(n, 0.0), hi(n, 1.0);
  nlopt_set_lower_bounds(o, lo.data());
  nlopt_set_upper_bounds(o, hi.data());
  nlopt_set_maxeval(o, static_cast<int>(std::min<long>(limit, std::numeric_limits<int>::max())));
  if (s.population > 0) nlopt_set_population(o, static_cast<unsigned>(s.population));
  nlopt_opt local = nullptr;
  if (name == "GN_MLSL_LDS") {
    local = make_opt(s.local_algorithm, n, s, true);
    nlopt_set_local_optimizer(o, local);
  }
  StageState st{&params, &f, &should_stop, name, limit, 0, o, &r, nullptr};
  nlopt_set_min_objective(o, stage_callback, &st);
  double fx = 0;
  const nlopt_result res = nlopt_optimize(o, x0.data(), &fx);
  if (local) nlopt_destroy(local);
  nlopt_destroy(o);
  if (st.error) std::rethrow_exception(st.error);
  return res;
}

}  // namespace

OptimizeResult optimize(const std::vector<TuneParam>& params, const OptimizerSettings& s, const OptimizerObjective& f,
                        const std::function<bool()>& should_stop) {
  check_algorithm(s.algorithm, "algorithm");
  if (!s.polish.empty()) check_algorithm(s.polish, "polish");
  if (s.polish.rfind("GN_", 0) == 0) throw InputError("polish: must be a local algorithm (LN_...), got " + s.polish);
  if (s.budget <= 0) throw InputError("budget: must be > 0");
  OptimizeResult r;
  std::vector<double> x0(params.size());
  for (std::size_t i = 0; i < params.size(); ++i) x0[i] = to_unit(params[i], params[i].start);
  if (params.empty()) {  // nothing continuous: one evaluation
    std::vector<double> none;
    r.best_value = f(none, s.algorithm);
    r.evaluations = 1;
    r.stopped = should_stop && should_stop();
    return r;
  }
  const long polish_budget =
      s.polish.empty() ? 0 : std::min(s.budget - 1, static_cast<long>(std::floor(s.budget * s.polish_fraction)));
  const long first_budget = s.budget - polish_budget;
  const nlopt_result first = run_stage(s.algorithm, params, s, s.seed, first_budget, x0, f, should_stop, r);
  r.stage_results.push_back(result_name(first));
  // A stage that failed before its first evaluation (NLopt out of memory, say)
  // leaves no best point for the polish or the report.
  if (r.best.size() != params.size())
    throw std::runtime_error("optimizer: " + s.algorithm + " stopped before its first evaluation (NLopt: " +
                             result_name(first) + ")");
  if (!s.polish.empty() && !r.stopped && r.evaluations < s.budget) {
    std::vector<double> xb(params.size());
    for (std::size_t i = 0; i < params.size(); ++i) xb[i] = to_unit(params[i], r.best[i]);
    r.stage_results.push_back(result_name(
        run_stage(s.polish, params, s, s.seed + 1, s.budget - r.evaluations, xb, f, should_stop, r)));
  }
  return r;
}

}  // namespace usv
