#include "experiments/sim/scenario.hpp"

#include <algorithm>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/data_dir.hpp"
#include "core/json_file.hpp"
#include "integrators/integrator.hpp"

namespace usv {

void SimulationParams::seed_visit(const SimulationParams& self, ParamWriter& v) { v("seed", self.seed); }

void SimulationParams::seed_visit(SimulationParams& self, ParamReader& v) {
  if (const json* j = v.find("seed")) self.seed = seed_from_json(*j, v.key_path("seed"));
}

namespace {
bool is_multiple(double a, double b) {
  const double k = std::round(a / b);
  return k >= 1 && std::fabs(k * b - a) <= 1e-9 * std::max(1.0, std::fabs(a));
}
}  // namespace

void SimulationParams::validate(const std::string& path) const {
  require_positive(path, "t_final", t_final);
  require_positive(path, "dt", dt);
  if (!integrator_registry().contains(integrator))
    fail_key(path, "integrator", "unknown integrator \"" + integrator + "\" (known: " +
                                     integrator_registry().names_joined() + ")");
  require_positive(path, "rtol", rtol);
  if (rtol < 100 * std::numeric_limits<double>::epsilon())
    fail_key(path, "rtol", "must be at least 100 machine epsilons, 2.2e-14 (got " + format_number(rtol) + ")");
  require_positive(path, "atol", atol);
  require_positive(path, "max_step", max_step);
  require_positive(path, "output_interval", output_interval);
  require_nonnegative(path, "control_period", control_period);
  require_positive(path, "divergence_bound", divergence_bound);
  if (dt > t_final) fail_key(path, "dt", "must not exceed t_final");
  if (output_interval > t_final)
    fail_key(path, "output_interval", "must not exceed t_final (got " + format_number(output_interval) +
                                          ", t_final " + format_number(t_final) + ")");
  if (t_final / dt > 1e9)
    fail_key(path, "t_final", "gives more than 1e9 steps of dt (t_final " + format_number(t_final) + ", dt " +
                                  format_number(dt) + "): shorten t_final or raise dt");
  if (integrator != "rk4" && t_final / max_step > 1e9)
    fail_key(path, "max_step", "gives more than 1e9 steps of max_step (t_final " + format_number(t_final) +
                                   ", max_step " + format_number(max_step) + "): raise max_step");
  if (control_period > t_final)
    fail_key(path, "control_period", "must not exceed t_final (got " + format_number(control_period) +
                                         ", t_final " + format_number(t_final) + ")");
  if (!is_multiple(t_final, dt) && integrator == "rk4")
    fail_key(path, "t_final", "must be a whole multiple of dt for rk4 (got t_final " + format_number(t_final) +
                                  ", dt " + format_number(dt) + ")");
  if (integrator == "rk4" && !is_multiple(output_interval, dt))
    fail_key(path, "output_interval", "must be a whole multiple of dt for rk4 (got " +
                                          format_number(output_interval) + ", dt " + format_number(dt) + ")");
  if (control_period > 0 && !is_multiple(control_period, dt))
    fail_key(path, "control_period", "must be a whole multiple of dt (got " + format_number(control_period) +
                                         ", dt " + format_number(dt) + ")");
  // The sampled-data stepper keeps every dt state of one period (integrators/sampled_data.hpp):
  // 1e5 of them are ~40 MB.
  if (control_period / dt > 1e5)
    fail_key(path, "control_period", "gives more than 1e5 steps of dt per control period (control_period " +
                                         format_number(control_period) + ", dt " + format_number(dt) + ")");
  if (control_period > 0 && integrator != "rk4")
    fail_key(path, "control_period", "sampled-data control runs with integrator \"rk4\"");
}

long SimulationParams::steps() const { return std::lround(t_final / dt); }
long SimulationParams::steps_per_control() const {
  return control_period > 0 ? std::max(1L, std::lround(control_period / dt)) : 0;
}

void MetricsParams::validate(const std::string& path) const {
  require_positive(path, "settling_band", settling_band);
  require_positive(path, "steady_fraction", steady_fraction);
  if (steady_fraction > 1) fail_key(path, "steady_fraction", "must be <= 1");
  require_positive(path, "velocity_band", velocity_band);
}

void ModelErrorParams::validate(const std::string& path) const {
  const double* v[] = {&m11, &m22, &m33, &d11, &d22, &d33};
  const char* k[] = {"m11", "m22", "m33", "d11", "d22", "d33"};
  for (int i = 0; i < 6; ++i)
    if (!(*v[i] > -1.0)) fail_key(path, k[i], "relative error must be > -1 (got " + format_number(*v[i]) + ")");
}

VesselParams ModelErrorParams::apply(const VesselParams& n) const {
  VesselParams p = n;
  p.m11 = n.m11 * (1 + m11);
  p.m22 = n.m22 * (1 + m22);
  p.m33 = n.m33 * (1 + m33);
  p.d11 = n.d11 * (1 + d11);
  p.d22 = n.d22 * (1 + d22);
  p.d33 = n.d33 * (1 + d33);
  return p;
}

namespace {
const json& section(const json& j, const char* key, const json& empty) {
  auto it = j.find(key);
  return it == j.end() ? empty : *it;
}

// The lag's explicit integration (RK4 with dt) is stable for T >= dt
// (h lambda = -dt/T >= -1, inside RK4's interval (-2.78, 0)).
void check_actuator_lag(const VesselParams& v, const SimulationParams& sim) {
  if (v.actuator_time_constant > 0 && v.actuator_time_constant < sim.dt)
    fail_key("vessel", "actuator_time_constant",
             "must be 0 (no lag) or at least simulation.dt (got " + format_number(v.actuator_time_constant) +
                 ", dt " + format_number(sim.dt) + ")");
}
// Sensor noise drawn faster than the integration step is not seen by the loop,
// and its sample index t / T_s must stay an exact integer count.
void check_sensor_period(const SensorParams& p, const SimulationParams& sim) {
  if (p.sample_period && *p.sample_period < sim.dt)
    fail_key("sensors", "sample_period",
             "must be at least simulation.dt (got " + format_number(*p.sample_period) + ", dt " + format_number(sim.dt) +
                 ")");
}

// A rate limit without a lag acts through a lag of one integration step
// (plants/actuator.hpp), which only rk4 has; under dp5 it would depend on the
// initial step simulation.dt.
void check_rate_limit_integrator(const VesselParams& v, const SimulationParams& sim) {
  if ((v.tau_u_rate_max > 0 || v.tau_r_rate_max > 0) && v.actuator_time_constant == 0 && sim.integrator != "rk4")
    fail_key("vessel", "actuator_time_constant",
             "must be > 0 with a rate limit under integrator \"" + sim.integrator +
                 "\" (a rate limit alone acts through one rk4 step)");
}

// A reference whose position or derivatives overflow (extreme sizes, speeds
// or periods), or grow so large that the squares the guidance forms of them
// overflow (kMaxReferenceValue), is bad input, not a divergence of the
// controller at t = 0. Each reference checks its keys (naming the key); this
// catches what only the combination or the horizon gives.
void check_reference_finite(const Reference& ref, double t_final) {
  constexpr int kPoints = 256;
  for (int k = 0; k <= kPoints; ++k) {
    const double t = t_final * k / kPoints;
    const RefPoint p = ref.eval(t);
    const double v[] = {p.xd, p.yd, p.xd1, p.yd1, p.xd2, p.yd2, p.xd3, p.yd3};
    for (double x : v) {
      if (!std::isfinite(x))
        throw InputError("reference: its position or a derivative is not finite at t = " + format_number(t) +
                         " s (sizes, speeds or periods out of range)");
      if (std::fabs(x) > kMaxReferenceValue)
        throw InputError("reference: its position or a derivative reaches " + format_number(x) + " at t = " +
                         format_number(t) + " s, beyond " + format_number(kMaxReferenceValue) +
                         " (sizes, speeds or periods out of range, or simulation.t_final too long)");
    }
  }
}
}  // namespace

Scenario build_scenario(const json& j) {
  if (!j.is_object()) throw InputError("scenario: must be a JSON object");
  static const char* kSections[] = {"description", "vessel",   "reference",  "disturbance", "initial",
                                    "guidance",    "controller", "observer", "simulation",  "metrics",
                                    "model_error", "current",  "sensors"};
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const char* s : kSections) ok = ok || it.key() == s;
    if (!ok)
      throw InputError(it.key() + ": unknown scenario section (known: description, vessel, reference, "
                                  "disturbance, initial, guidance, controller, observer, simulation, metrics, "
                                  "model_error, current, sensors)");
  }
  const json empty = json::object();
  Scenario s;
  if (auto it = j.find("description"); it != j.end()) {
    if (!it->is_string()) throw InputError("description: must be a string");
    s.description = it->get<std::string>();
  }
  s.nominal = read_params<VesselParams>(section(j, "vessel", empty), "vessel", false);
  s.model_error = read_params<ModelErrorParams>(section(j, "model_error", empty), "model_error", false);
  s.vessel = s.model_error.apply(s.nominal);
  try {  // the perturbed plant within the same bounds as vessel
    s.vessel.validate("vessel");
  } catch (const InputError& e) {
    throw InputError(std::string("model_error: the plant's vessel * (1 + error) is out of bounds: ") + e.what());
  }
  s.initial = read_params<InitialParams>(section(j, "initial", empty), "initial", false);
  s.sim = read_params<SimulationParams>(section(j, "simulation", empty), "simulation", false);
  s.metrics = read_params<MetricsParams>(section(j, "metrics", empty), "metrics", false);
  s.reference = reference_registry().create(section(j, "reference", empty), "reference", NoContext{}, "straight");
  s.disturbance = disturbance_registry().create(section(j, "disturbance", empty), "disturbance",
                                                DisturbanceContext{s.sim.seed, s.sim.t_final}, "none");
  s.guidance = read_params<VirtualLawParams>(section(j, "guidance", empty), "guidance", false);
  s.controller = controller_registry().create(section(j, "controller", empty), "controller",
                                              ControllerContext{s.nominal, s.guidance}, "binn_ntsm");
  s.observer = observer_registry().create(section(j, "observer", empty), "observer",
                                          ObserverContext{s.nominal, s.disturbance}, "neso");
  check_actuator_lag(s.nominal, s.sim);
  s.current = std::make_shared<const Current>(read_current(section(j, "current", empty), "current"), s.sim.seed,
                                              s.sim.t_final);
  s.sensors = read_params<SensorParams>(section(j, "sensors", empty), "sensors", false);
  check_sensor_period(s.sensors, s.sim);
  check_rate_limit_integrator(s.nominal, s.sim);
  check_reference_finite(*s.reference, s.sim.t_final);
  if (s.sensors.on() && s.sim.integrator != "rk4")  // dp5's error control would shrink its step to every jump
    fail_key("simulation", "integrator", "must be \"rk4\" with sensor noise, which jumps every sample period (got \"" +
                                             s.sim.integrator + "\")");
  const int actuator_states = s.vessel.actuator_dynamics() ? 2 : 0;
  if (6 + s.controller->state_size() + s.observer->state_size() + actuator_states > kMaxStateSize)
    throw InputError("controller/observer: closed-loop state exceeds " + std::to_string(kMaxStateSize));
  channel_use(*s.controller);  // the controller's declarations are consistent
  return s;
}

json Scenario::resolved() const {
  json j;
  if (!description.empty()) j["description"] = description;
  j["vessel"] = write_params(nominal);
  j["model_error"] = write_params(model_error);
  j["reference"] = reference->to_json();
  j["disturbance"] = disturbance->to_json();
  j["initial"] = write_params(initial);
  j["guidance"] = write_params(guidance);
  j["controller"] = controller->to_json();
  j["observer"] = observer->to_json();
  j["simulation"] = write_params(sim);
  j["metrics"] = write_params(metrics);
  j["current"] = write_current(current->params());
  j["sensors"] = write_params(sensors);
  return j;
}

double Scenario::sensor_sample_period() const {
  if (sensors.sample_period) return *sensors.sample_period;
  return sim.control_period > 0 ? sim.control_period : sim.dt;
}

void apply_override(json& scenario, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set " + assignment + ": expected key=value (e.g. controller.lambda2=2e8)");
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  if (!valid_utf8(key)) throw InputError("--set " + key + ": the key is not valid UTF-8");
  if (!scenario.is_object()) throw InputError("--set " + key + ": the scenario must be a JSON object");
  json value;
  try {
    value = parse_json_strict(text, "--set " + key);  // depth, duplicate keys, 1e309: InputError
  } catch (const JsonSyntaxError&) {
    if (!valid_utf8(text)) throw InputError("--set " + key + ": the value is not valid UTF-8");
    value = text;  // a bare word such as ideal
  }
  const auto parts = split_dotted(key);
  for (const auto& p : parts)
    if (p.empty()) throw InputError("--set " + key + ": empty path segment");
  if (parts.size() == 2 && parts[1] == "type" && scenario.is_object()) {
    // A new type starts from its own defaults: the old type's keys would be unknown.
    scenario[parts[0]] = json::object();
  }
  json_set(scenario, key, value, "--set " + key);
}

static bool is_type_assignment(const std::string& a) {
  const std::string key = a.substr(0, a.find('='));
  const auto dot = key.find('.');
  return dot != std::string::npos && key.substr(dot + 1) == "type";
}

void apply_overrides(json& scenario, const std::vector<std::string>& assignments) {
  // Type changes first, so that later keys of the same section apply to the new type.
  for (const auto& a : assignments)
    if (is_type_assignment(a)) apply_override(scenario, a);
  for (const auto& a : assignments)
    if (!is_type_assignment(a)) apply_override(scenario, a);
}

json paper_scenario_json(const std::string& name) { return load_json_file(data_path("scenarios/" + name + ".json")); }

}  // namespace usv
