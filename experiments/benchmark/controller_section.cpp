// The controller section a suite controller runs on a task (suite.hpp): a
// binn_ntsm or ntsm controller on a task whose scenario has a binn_ntsm/ntsm
// controller keeps that scenario's printed gains (ntsm with exact derivatives,
// as `usvbench reproduce` runs the ablation); any other controller gets its
// documented defaults and only the virtual law that every controller shares
// (k1, k2, D, eq38_cross_gains). The controller's fixed keys come last.
#include "experiments/benchmark/suite.hpp"
#include "experiments/sim/scenario.hpp"

namespace usv {

namespace {

bool ntsm_family(const std::string& t) { return t == "binn_ntsm" || t == "ntsm"; }

}  // namespace

json task_controller_section(const std::string& type, const json& fixed, const json& scenario) {
  const json* sc = json_at(scenario, "controller");
  const json base_section = sc && sc->is_object() ? *sc : json::object();
  const std::string bt = base_section.value("type", std::string("binn_ntsm"));
  json out;
  if (ntsm_family(bt) && ntsm_family(type)) {
    out = base_section;
    out["type"] = type;
    if (type == "ntsm") out["derivatives"] = "exact";
  } else {
    out = {{"type", type}};
    for (const char* k : {"k1", "k2", "D", "eq38_cross_gains"})
      if (base_section.contains(k)) out[k] = base_section[k];
  }
  for (auto it = fixed.begin(); it != fixed.end(); ++it) out[it.key()] = it.value();
  return out;
}

namespace benchmark_detail {

// The velocity-error metrics read the channels ue and ve: for a controller that does not
// declare them they are undefined, and an objective term or constraint on one would score
// every draw as censored, judging the controller on a metric it does not have.
void check_metrics_defined(const Suite& s, std::size_t c, const Controller& ctl) {
  if (channel_use(ctl).ue >= 0) return;
  const auto needs_velocity = [](Metric m) {
    return m == Metric::iae_ue || m == Metric::iae_ve || m == Metric::settling_time_velocity;
  };
  const TuneSpec& t = s.controllers[c].tune[0];
  for (const auto& term : t.terms)
    if (needs_velocity(term.metric))
      throw InputError("objective: the term on " + std::string(metric_name(term.metric)) + " is undefined for controller " +
                       s.controllers[c].name + " (it declares no ue and ve diagnostic channels): every draw would score "
                       "as censored; use metrics every controller has");
  for (const auto& k : t.constraints)
    if (needs_velocity(k.metric))
      throw InputError("objective: the constraint on " + std::string(metric_name(k.metric)) + " is undefined for "
                       "controller " + s.controllers[c].name + " (it declares no ue and ve diagnostic channels)");
}

}  // namespace benchmark_detail
}  // namespace usv
