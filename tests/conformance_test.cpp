// Conformance of every registered controller and observer plug-in: one
// parameterised suite instantiated over controller_registry().list() and
// observer_registry().list(), so a newly registered plug-in is picked up
// without touching this file. Each plug-in is run in paper_straight:
//  - a controller with its own defaults ({"type": name}) and the ideal observer;
//  - an observer with its own defaults and the binn_ntsm paper gains.
// Checks: finite control on the reference and at random states, bit-identical
// repeated runs, JSON round-trip, unknown-key rejection, and tracking without
// divergence.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "experiments/sim/closed_loop.hpp"
#include "experiments/run/run.hpp"
#include "experiments/sim/simulation.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

struct Plugin {
  std::string family;  // "controller" or "observer"
  std::string name;
};

void PrintTo(const Plugin& p, std::ostream* os) { *os << p.family << " " << p.name; }

std::vector<Plugin> all_plugins() {
  std::vector<Plugin> out;
  for (const auto& [name, desc] : controller_registry().list()) out.push_back({"controller", name});
  for (const auto& [name, desc] : observer_registry().list()) out.push_back({"observer", name});
  return out;
}

json plugin_scenario(const Plugin& p, double t_final = 100.0) {
  json j = test::paper_scenario("paper_straight");
  if (p.family == "controller") {
    j["controller"] = json{{"type", p.name}};
    j["observer"] = json{{"type", "ideal"}};
  } else {
    j["observer"] = json{{"type", p.name}};
  }
  j["simulation"]["t_final"] = t_final;
  return j;
}

// Keeps every sample of a run.
class Collect final : public SampleSink {
 public:
  void on_sample(const Sample& s) override { samples.push_back(s); }
  std::vector<Sample> samples;
};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const Vec3& a, const Vec3& b) {
  return same_bits(a[0], b[0]) && same_bits(a[1], b[1]) && same_bits(a[2], b[2]);
}
bool same_sample(const Sample& a, const Sample& b) {
  return same_bits(a.t, b.t) && same_bits(a.x.eta, b.x.eta) && same_bits(a.x.nu, b.x.nu) &&
         same_bits(a.tau, b.tau) && same_bits(a.tau_cmd, b.tau_cmd) && same_bits(a.tau_d, b.tau_d) &&
         same_bits(a.tau_d_hat, b.tau_d_hat) && same_bits(a.diag.s1, b.diag.s1) &&
         same_bits(a.diag.s2, b.diag.s2) && same_bits(a.diag.ue, b.diag.ue) && same_bits(a.diag.ve, b.diag.ve) &&
         a.diag.b_guarded == b.diag.b_guarded && same_bits(a.eta_hat, b.eta_hat) && same_bits(a.nu_hat, b.nu_hat);
}

// Controller and observer states initialised for the vessel state written in x.
void init_internal(const Scenario& sc, const ClosedLoop& loop, double t, StateVec& x) {
  const VesselState vs = vessel_state(x);
  sc.controller->init_state(vs, sc.reference->eval(t), x.data() + loop.controller_offset());
  sc.observer->init_state(vs, x.data() + loop.observer_offset());
}

void expect_finite_output(const ClosedLoop& loop, double t, const StateVec& x, const std::string& where) {
  StateVec dx(x.size());
  Sample smp;
  loop.derivative(t, x, dx, &smp);
  EXPECT_TRUE(smp.tau_cmd.allFinite()) << where << ": tau = " << smp.tau_cmd.transpose();
  EXPECT_TRUE(dx.allFinite()) << where << ": state derivative not finite";
  EXPECT_TRUE(smp.tau_d_hat.allFinite()) << where;
  EXPECT_TRUE(std::isfinite(smp.diag.s1) && std::isfinite(smp.diag.s2)) << where;
  EXPECT_EQ(smp.tau_cmd[1], 0.0) << where << ": no sway actuator";
}

class Conformance : public ::testing::TestWithParam<Plugin> {};

TEST_P(Conformance, FiniteControlOnTheReferenceAndAtRandomStates) {
  const Scenario sc = build_scenario(plugin_scenario(GetParam()));
  ClosedLoop loop(sc);
  // Exactly on the reference with nu = the virtual law's (alpha_u, alpha_v, 0):
  // at xe = ye = 0, alpha_u = c xd' + s yd', alpha_v = -s xd' + c yd' whatever k1, k2, D.
  for (double t : {0.0, 10.0, 37.5}) {
    for (double psi : {0.0, std::atan2(1.0, 10.0), 2.0, -3.0}) {
      const RefPoint ref = sc.reference->eval(t);
      StateVec x = loop.initial_state();
      const double c = std::cos(psi), s = std::sin(psi);
      x.head<6>() << ref.xd, ref.yd, psi, c * ref.xd1 + s * ref.yd1, -s * ref.xd1 + c * ref.yd1, 0.0;
      init_internal(sc, loop, t, x);
      const std::string where = "on reference, t=" + std::to_string(t) + " psi=" + std::to_string(psi);
      expect_finite_output(loop, t, x, where);
      StateVec dx(x.size());
      Sample smp;
      loop.derivative(t, x, dx, &smp);
      // Ground: eq. 11 at zero position error, written out above (alpha = J(psi)^T [xd', yd']);
      // a controller whose virtual law differs there (another rotation, a gain
      // multiplying the reference velocity, a different guidance section) fails.
      EXPECT_NEAR(smp.diag.ue, 0.0, 1e-12) << where;
      EXPECT_NEAR(smp.diag.ve, 0.0, 1e-12) << where;
      EXPECT_NEAR(smp.diag.alpha_u, c * ref.xd1 + s * ref.yd1, 1e-12 * (1 + std::fabs(ref.xd1) + std::fabs(ref.yd1)));
    }
  }
  auto gen = test::rng(2024);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int k = 0; k < 50; ++k) {
    const double t = 50.0 + 40.0 * U(gen);
    const RefPoint ref = sc.reference->eval(t);
    StateVec x = loop.initial_state();
    x.head<6>() << ref.xd + 50 * U(gen), ref.yd + 50 * U(gen), 3.0 * U(gen), 8 + 8 * U(gen), 2 * U(gen),
        0.3 * U(gen);
    init_internal(sc, loop, t, x);
    for (int i = 6; i < x.size(); ++i) x[i] += 0.1 * U(gen);  // internal states off their initial values
    expect_finite_output(loop, t, x, "random state " + std::to_string(k));
  }
}

TEST_P(Conformance, RepeatedRunsAreBitIdentical) {
  const json j = plugin_scenario(GetParam(), 5.0);
  const Scenario a = build_scenario(j);
  Collect r1, r2, r3;
  run_simulation(a, r1);
  run_simulation(a, r2);  // the same (const) scenario again
  const Scenario b = build_scenario(j);
  run_simulation(b, r3);  // a freshly built one
  ASSERT_EQ(r1.samples.size(), 501u);
  ASSERT_EQ(r2.samples.size(), r1.samples.size());
  ASSERT_EQ(r3.samples.size(), r1.samples.size());
  for (std::size_t i = 0; i < r1.samples.size(); ++i) {
    ASSERT_TRUE(same_sample(r1.samples[i], r2.samples[i])) << "sample " << i;
    ASSERT_TRUE(same_sample(r1.samples[i], r3.samples[i])) << "sample " << i;
  }
}

TEST_P(Conformance, ResolvedParametersRoundTrip) {
  const Plugin& p = GetParam();
  const Scenario a = build_scenario(plugin_scenario(p));
  const json ja = p.family == "controller" ? a.controller->to_json() : a.observer->to_json();
  EXPECT_EQ(ja.at("type"), p.name);
  json j2 = plugin_scenario(p);
  j2[p.family] = ja;
  const Scenario b = build_scenario(j2);
  const json jb = p.family == "controller" ? b.controller->to_json() : b.observer->to_json();
  EXPECT_EQ(ja, jb);
  EXPECT_EQ(a.resolved(), build_scenario(a.resolved()).resolved());
}

TEST_P(Conformance, UnknownKeyIsRejectedByName) {
  const Plugin& p = GetParam();
  json j = plugin_scenario(p);
  j[p.family]["no_such_key"] = 1;
  try {
    build_scenario(j);
    FAIL() << "unknown key accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(p.family + ".no_such_key"), std::string::npos) << e.what();
  }
}

TEST_P(Conformance, TracksPaperStraightWithDefaultsWithoutDiverging) {
  const Scenario sc = build_scenario(plugin_scenario(GetParam()));
  const RunOutcome r = run_in_memory(sc);
  ASSERT_FALSE(r.status.diverged) << r.status.diverged_reason << " at t = " << r.status.diverged_time;
  EXPECT_DOUBLE_EQ(r.status.t_end, 100.0);
  // e_p(0) = 53.9 m; every plug-in's documented defaults must bring it down to
  // under 10 % by t = 100 s. The steady-state bound (RMS over 75-100 s) admits
  // the slowest default, ntsm with the paper's gains (11.2 m, final 2.4 m).
  // No independent value exists for a nonlinear closed loop under disturbance:
  // these are acceptance bounds (a tenth of the initial error), not regression
  // values; the exact properties are tested by the finite-difference identities.
  EXPECT_LT(r.metrics[Metric::final_ep], 5.0);
  EXPECT_LT(r.metrics[Metric::rms_ep_steady], 15.0);
}

INSTANTIATE_TEST_SUITE_P(AllRegistered, Conformance, ::testing::ValuesIn(all_plugins()),
                         [](const ::testing::TestParamInfo<Plugin>& info) {
                           return info.param.family + "_" + info.param.name;
                         });

}  // namespace
}  // namespace usv
