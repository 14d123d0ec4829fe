// The conformance checks (experiments/run/conformance.hpp).
#include "experiments/run/conformance.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <memory>
#include <random>
#include <sstream>

#include "controllers/virtual_law_controller.hpp"
#include "experiments/run/run.hpp"
#include "experiments/sim/closed_loop.hpp"
#include "experiments/sim/simulation.hpp"

namespace usv::conformance {
namespace {

struct Ctx {
  std::string family, name, check;
  std::vector<Failure> out;
  void fail(const std::string& m) { out.push_back({check, family + " " + name + ": " + m}); }
  void expect(bool ok, const std::string& m) {
    if (!ok) fail(m);
  }
};

json plugin_scenario(const Ctx& c, double t_final = 100.0) {
  json j = paper_scenario_json("paper_straight");
  if (c.family == "controller") {
    j["controller"] = json{{"type", c.name}};
    j["observer"] = json{{"type", "ideal"}};
  } else {
    j["observer"] = json{{"type", c.name}};
  }
  j["simulation"]["t_final"] = t_final;
  return j;
}

class Collect final : public SampleSink {
 public:
  void on_sample(const Sample& s) override { samples.push_back(s); }
  std::vector<Sample> samples;
};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const Vec3& a, const Vec3& b) { return same_bits(a[0], b[0]) && same_bits(a[1], b[1]) && same_bits(a[2], b[2]); }
bool same_sample(const Sample& a, const Sample& b) {
  bool diag = true;
  for (int i = 0; i < ControlDiagnostics::kMaxChannels; ++i) diag = diag && same_bits(a.diag[i], b.diag[i]);
  return diag && same_bits(a.t, b.t) && same_bits(a.x.eta, b.x.eta) && same_bits(a.x.nu, b.x.nu) &&
         same_bits(a.tau, b.tau) && same_bits(a.tau_cmd, b.tau_cmd) && same_bits(a.tau_d, b.tau_d) &&
         same_bits(a.tau_d_hat, b.tau_d_hat) && same_bits(a.eta_hat, b.eta_hat) && same_bits(a.nu_hat, b.nu_hat);
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// The value of the named channel in a sample; NaN (a failed check) when not declared.
double channel_value(const Sample& s, const std::vector<std::string>& channels, const std::string& name) {
  for (std::size_t i = 0; i < channels.size(); ++i)
    if (channels[i] == name) return s.diag[static_cast<int>(i)];
  return std::nan("");
}

// Controller and observer states initialised for the vessel state written in x.
void init_internal(const Scenario& sc, const ClosedLoop& loop, double t, StateVec& x) {
  const VesselState vs = vessel_state(x);
  sc.controller->init_state(vs, sc.reference->eval(t), x.data() + loop.controller_offset());
  sc.observer->init_state(vs, x.data() + loop.observer_offset());
}

// Returns the recorded sample at (t, x) after checking that it is finite.
Sample expect_finite_output(Ctx& c, const ClosedLoop& loop, double t, const StateVec& x, const std::string& where) {
  StateVec dx(x.size());
  Sample smp;
  loop.derivative(t, x, dx, &smp);
  c.expect(smp.tau_cmd.allFinite(), where + ": the command is not finite");
  c.expect(dx.allFinite(), where + ": the state derivative is not finite");
  c.expect(smp.tau_d_hat.allFinite(), where + ": the disturbance estimate is not finite");
  c.expect(loop.quantities_finite(smp.diag), where + ": a divergence quantity is not finite");
  c.expect(smp.tau_cmd[1] == 0.0, where + ": a sway force (the vessel has no sway actuator)");
  return smp;
}

void finite_control(Ctx& c) {
  const Scenario sc = build_scenario(plugin_scenario(c));
  const ClosedLoop loop(sc);
  const VirtualLawQueries* law = virtual_law_of(*sc.controller);
  const std::vector<std::string> channels = sc.controller->diagnostic_channels();
  // Exactly on the reference with nu = J(psi)^T [xd', yd'] (eq. 11 at zero position error:
  // alpha_u = c xd' + s yd', alpha_v = -s xd' + c yd' whatever k1, k2, D).
  for (double t : {0.0, 10.0, 37.5}) {
    for (double psi : {0.0, std::atan2(1.0, 10.0), 2.0, -3.0}) {
      const RefPoint ref = sc.reference->eval(t);
      StateVec x = loop.initial_state();
      const double cs = std::cos(psi), sn = std::sin(psi);
      x.head<6>() << ref.xd, ref.yd, psi, cs * ref.xd1 + sn * ref.yd1, -sn * ref.xd1 + cs * ref.yd1, 0.0;
      init_internal(sc, loop, t, x);
      const std::string where = "on the reference, t=" + num(t) + " psi=" + num(psi);
      const Sample smp = expect_finite_output(c, loop, t, x, where);
      if (!law) continue;  // the rest is eq. 11, of the controllers on the virtual law
      const double au = cs * ref.xd1 + sn * ref.yd1;
      const double ue = channel_value(smp, channels, "ue"), ve = channel_value(smp, channels, "ve");
      const double alpha_u = channel_value(smp, channels, "alpha_u");
      c.expect(std::fabs(ue) <= 1e-12, where + ": ue = " + num(ue) + ", eq. 11 gives 0");
      c.expect(std::fabs(ve) <= 1e-12, where + ": ve = " + num(ve) + ", eq. 11 gives 0");
      c.expect(std::fabs(alpha_u - au) <= 1e-12 * (1 + std::fabs(ref.xd1) + std::fabs(ref.yd1)),
               where + ": alpha_u = " + num(alpha_u) + ", eq. 11 gives " + num(au));
    }
  }
  std::mt19937_64 gen(2024);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int k = 0; k < 50; ++k) {
    const double t = 50.0 + 40.0 * U(gen);
    const RefPoint ref = sc.reference->eval(t);
    StateVec x = loop.initial_state();
    x.head<6>() << ref.xd + 50 * U(gen), ref.yd + 50 * U(gen), 3.0 * U(gen), 8 + 8 * U(gen), 2 * U(gen), 0.3 * U(gen);
    init_internal(sc, loop, t, x);
    for (int i = 6; i < x.size(); ++i) x[i] += 0.1 * U(gen);  // internal states off their initial values
    expect_finite_output(c, loop, t, x, "random state " + std::to_string(k));
  }
}

// The declared channels are unique, non-empty and fit ControlDiagnostics; compute()
// writes every one of them (a NaN-initialised slot left NaN fails) and no slot past them.
void channels_written(Ctx& c) {
  if (c.family != "controller") return;
  // build_scenario checks the declarations (channel_use): unique, non-empty,
  // not a harness column, at most kMaxChannels, divergence quantities among them.
  std::unique_ptr<Scenario> built;
  try {
    built = std::make_unique<Scenario>(build_scenario(plugin_scenario(c)));
  } catch (const InputError& e) {
    return c.fail(e.what());
  }
  const Scenario& sc = *built;
  const Controller& ctl = *sc.controller;
  const std::vector<std::string> names = ctl.diagnostic_channels();
  const int n = static_cast<int>(names.size());
  const ClosedLoop loop(sc);
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int k = 0; k < 10; ++k) {
    const double t = 50.0 + 40.0 * U(gen);
    const RefPoint ref = sc.reference->eval(t);
    StateVec x = loop.initial_state();
    x.head<6>() << ref.xd + 20 * U(gen), ref.yd + 20 * U(gen), 3.0 * U(gen), 8 + 4 * U(gen), U(gen), 0.2 * U(gen);
    init_internal(sc, loop, t, x);
    const VesselState vs = vessel_state(x);
    std::vector<double> xc_dot(static_cast<std::size_t>(std::max(1, ctl.state_size())));
    ControlDiagnostics d;
    d.value.fill(std::nan(""));
    ctl.compute(t, vs, ref, DisturbanceEstimate{}, x.data() + loop.controller_offset(), xc_dot.data(), d);
    const std::string where = "state " + std::to_string(k) + ": ";
    for (int i = 0; i < ControlDiagnostics::kMaxChannels; ++i) {
      if (i < n) c.expect(!std::isnan(d[i]), where + "channel \"" + names[i] + "\" (slot " + std::to_string(i) + ") not written");
      else c.expect(std::isnan(d[i]), where + "slot " + std::to_string(i) + " written, but only " + std::to_string(n) + " channels are declared");
    }
  }
}

void repeatable(Ctx& c) {
  const json j = plugin_scenario(c, 5.0);
  const Scenario a = build_scenario(j);
  Collect r1, r2, r3;
  run_simulation(a, r1);
  run_simulation(a, r2);  // the same (const) scenario again
  const Scenario b = build_scenario(j);
  run_simulation(b, r3);  // a freshly built one
  if (r1.samples.size() != 501u) return c.fail("a 5 s run gave " + std::to_string(r1.samples.size()) + " samples, not 501");
  if (r2.samples.size() != r1.samples.size() || r3.samples.size() != r1.samples.size())
    return c.fail("repeated runs gave different numbers of samples");
  for (std::size_t i = 0; i < r1.samples.size(); ++i)
    if (!same_sample(r1.samples[i], r2.samples[i]) || !same_sample(r1.samples[i], r3.samples[i]))
      return c.fail("repeated runs differ at sample " + std::to_string(i) + " (a hidden or mutable state?)");
}

void round_trip(Ctx& c) {
  const Scenario a = build_scenario(plugin_scenario(c));
  const json ja = c.family == "controller" ? a.controller->to_json() : a.observer->to_json();
  c.expect(ja.value("type", std::string()) == c.name, "to_json() has \"type\" " + ja.value("type", json()).dump());
  json j2 = plugin_scenario(c);
  j2[c.family] = ja;
  const Scenario b = build_scenario(j2);
  const json jb = c.family == "controller" ? b.controller->to_json() : b.observer->to_json();
  c.expect(ja == jb, "resolved parameters do not round-trip: " + ja.dump() + " became " + jb.dump());
  c.expect(a.resolved() == build_scenario(a.resolved()).resolved(), "the resolved scenario does not round-trip");
}

void unknown_key(Ctx& c) {
  json j = plugin_scenario(c);
  j[c.family]["no_such_key"] = 1;
  try {
    build_scenario(j);
    c.fail("an unknown key no_such_key was accepted");
  } catch (const InputError& e) {
    c.expect(std::string(e.what()).find(c.family + ".no_such_key") != std::string::npos,
             "the error does not name " + c.family + ".no_such_key: " + e.what());
  }
}

void tracks(Ctx& c) {
  const Scenario sc = build_scenario(plugin_scenario(c));
  const RunOutcome r = run_in_memory(sc);
  if (r.status.diverged)
    return c.fail("diverged at t = " + num(r.status.diverged_time) + ": " + r.status.diverged_reason);
  c.expect(r.status.t_end == 100.0, "ended at t = " + num(r.status.t_end) + ", not 100 s");
  c.expect(r.metrics[Metric::final_ep] < 5.0, "final e_p = " + num(r.metrics[Metric::final_ep]) + " m, not < 5 m");
  c.expect(r.metrics[Metric::rms_ep_steady] < 15.0,
           "steady RMS e_p = " + num(r.metrics[Metric::rms_ep_steady]) + " m, not < 15 m");
}

}  // namespace

std::vector<std::string> check_names() {
  return {"channels", "finite_control", "repeatable", "round_trip", "unknown_key", "tracks"};
}

std::vector<Failure> run_check(const std::string& family, const std::string& name, const std::string& check) {
  Ctx c{family, name, check, {}};
  if (family != "controller" && family != "observer") {
    c.fail("no conformance checks for family \"" + family + "\"");
    return c.out;
  }
  try {
    if (check == "channels") channels_written(c);
    else if (check == "finite_control") finite_control(c);
    else if (check == "repeatable") repeatable(c);
    else if (check == "round_trip") round_trip(c);
    else if (check == "unknown_key") unknown_key(c);
    else if (check == "tracks") tracks(c);
    else c.fail("no check \"" + check + "\"");
  } catch (const std::exception& e) {
    c.fail(std::string("threw: ") + e.what());
  }
  return c.out;
}

namespace {
std::vector<Failure> all_checks(const std::string& family, const std::string& name) {
  std::vector<Failure> out;
  for (const auto& k : check_names())
    for (auto& f : run_check(family, name, k)) out.push_back(std::move(f));
  return out;
}
}  // namespace

std::vector<Failure> check_controller(const std::string& name) { return all_checks("controller", name); }
std::vector<Failure> check_observer(const std::string& name) { return all_checks("observer", name); }

}  // namespace usv::conformance
