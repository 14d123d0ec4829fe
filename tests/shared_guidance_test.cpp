// Fairness of the comparisons: within one scenario every configuration's
// controller tracks the same virtual law (eq. 8-11, 38), so that the
// comparison isolates the sliding-mode design. Checked on the reproduction
// plan and on both shipped sweeps by evaluating every controller at the same
// random states: alpha_u, alpha_v (its diagnostics) and omega (the law it
// holds) must agree exactly. The law itself is checked against eq. 11 written
// out here with k1, k2, D read straight from the scenario file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "controllers/virtual_law_controller.hpp"
#include "experiments/reproduce/reproduce.hpp"
#include "experiments/sim/scenario.hpp"
#include "experiments/sweep/sweep.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

constexpr int kStates = 50;

struct Point {
  double t;
  VesselState x;
  RefPoint ref;
};

// The same seeded states and reference points for every controller of a scenario.
std::vector<Point> points(const Scenario& sc, std::uint64_t seed) {
  auto gen = test::rng(seed);
  std::uniform_real_distribution<double> T(0.0, 60.0);
  std::vector<Point> out;
  for (int k = 0; k < kStates; ++k) {
    Point p;
    p.t = T(gen);
    p.ref = sc.reference->eval(p.t);
    double s[6];
    test::scatter_vessel_state(s, p.ref, gen);
    p.x.eta = {s[0], s[1], s[2]};
    p.x.nu = {s[3], s[4], s[5]};
    out.push_back(p);
  }
  return out;
}

struct Probe {
  std::vector<double> alpha_u, alpha_v, omega;
};

Probe probe(const Scenario& sc, const std::vector<Point>& pts) {
  Probe pr;
  const Controller& c = *sc.controller;
  std::vector<double> xc(static_cast<std::size_t>(c.state_size()), 0.1), xc_dot(xc.size());
  for (const Point& p : pts) {
    DisturbanceEstimate est;
    est.tau_d_hat = {500.0, 50.0, 5e3};
    ControlDiagnostics d;
    c.compute(p.t, p.x, p.ref, est, xc.data(), xc_dot.data(), d);
    pr.alpha_u.push_back(d[kChAlphaU]);
    pr.alpha_v.push_back(d[kChAlphaV]);
    pr.omega.push_back(virtual_law(virtual_law_of(c)->virtual_law_gains(), p.x, p.ref).omega);
  }
  return pr;
}

// Names of the quantities that differ (exact comparison).
std::vector<std::string> differences(const Probe& a, const Probe& b) {
  std::vector<std::string> out;
  if (a.alpha_u != b.alpha_u) out.emplace_back("alpha_u");
  if (a.alpha_v != b.alpha_v) out.emplace_back("alpha_v");
  if (a.omega != b.omega) out.emplace_back("omega");
  return out;
}

// Eq. 11 written out: alpha = R(psi)^T (xd' - k1 xe / Lambda, yd' - k2 ye / Lambda).
void expect_eq11(const Probe& pr, const std::vector<Point>& pts, const json& guidance, const std::string& what) {
  const double k1 = guidance.at("k1").get<double>(), k2 = guidance.at("k2").get<double>();
  const double D = guidance.at("D").get<double>();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Point& p = pts[i];
    const double xe = p.x.eta[0] - p.ref.xd, ye = p.x.eta[1] - p.ref.yd;
    const double L = std::sqrt(xe * xe + ye * ye + D);
    const double ax = p.ref.xd1 - k1 * xe / L, ay = p.ref.yd1 - k2 * ye / L;
    const double c = std::cos(p.x.eta[2]), s = std::sin(p.x.eta[2]);
    EXPECT_NEAR(pr.alpha_u[i], c * ax + s * ay, 1e-12 * (1 + std::fabs(c * ax + s * ay))) << what << " state " << i;
    EXPECT_NEAR(pr.alpha_v[i], -s * ax + c * ay, 1e-12 * (1 + std::fabs(s * ax - c * ay))) << what << " state " << i;
  }
}

TEST(SharedGuidance, EveryReproductionConfigurationOfAScenarioTracksTheSameVirtualLaw) {
  std::map<std::string, std::vector<ReproductionRun>> by_scenario;
  for (const auto& r : reproduction_plan(ReproduceOptions{})) by_scenario[r.scenario].push_back(r);
  ASSERT_EQ(by_scenario.size(), 5u);
  const std::map<std::string, std::string> file = {{"straight", "paper_straight"}, {"straight_limited", "paper_straight"},
                                                   {"circle", "paper_circle"}, {"circle_limited", "paper_circle"},
                                                   {"circle_heading", "paper_circle_heading"}};
  for (const auto& [name, runs] : by_scenario) {
    const Scenario ref_sc = build_scenario(runs.front().spec);
    ASSERT_EQ(runs.front().config, "binn_ntsm") << name;
    const auto pts = points(ref_sc, 7);
    const Probe ref = probe(ref_sc, pts);
    expect_eq11(ref, pts, test::paper_scenario(file.at(name))["guidance"], name);
    for (const auto& r : runs) {
      const Scenario sc = build_scenario(r.spec);
      EXPECT_FALSE(virtual_law_of(*sc.controller)->overrides_guidance()) << name << "/" << r.config;
      const Probe pr = probe(sc, pts);
      if (r.config == "binn_ntsm-paper_literal") {
        // The one intended variant: the printed eq. 38 (k1, k2 swapped in the
        // cross terms of omega), same k1, k2, D, hence the same alpha_u, alpha_v.
        EXPECT_EQ(sc.guidance.eq38_cross_gains, "paper");
        EXPECT_EQ(pr.alpha_u, ref.alpha_u) << name;
        EXPECT_EQ(pr.alpha_v, ref.alpha_v) << name;
        if (sc.guidance.k1 != sc.guidance.k2) {
          EXPECT_NE(pr.omega, ref.omega) << name;
        }
        continue;
      }
      EXPECT_EQ(differences(pr, ref), std::vector<std::string>{}) << name << "/" << r.config;
    }
  }
}

// Every configuration of every run-r draw of a sweep against configuration 0.
std::vector<std::string> sweep_mismatches(const Sweep& sw) {
  std::vector<std::string> out;
  for (long run = 0; run < 3; ++run) {
    const RunDraw d = draw_run(sw, run);
    const Scenario first = build_scenario(configured_scenario(sw, d, 0));
    const auto pts = points(first, 100 + static_cast<std::uint64_t>(run));
    const Probe ref = probe(first, pts);
    for (std::size_t c = 1; c < sw.configs.size(); ++c) {
      const Probe pr = probe(build_scenario(configured_scenario(sw, d, c)), pts);
      for (const auto& q : differences(pr, ref)) out.push_back(sw.configs[c].name + "." + q);
    }
  }
  return out;
}

TEST(SharedGuidance, EveryConfigurationOfBothShippedSweepsTracksTheSameVirtualLaw) {
  for (const char* f : {"sweeps/paper_straight_mc.json", "sweeps/paper_circle_mc.json"}) {
    const Sweep sw = load_sweep(test::source_path(f));
    ASSERT_GE(sw.configs.size(), 4u) << f;
    EXPECT_EQ(sweep_mismatches(sw), std::vector<std::string>{}) << f;
    for (std::size_t c = 0; c < sw.configs.size(); ++c)
      EXPECT_FALSE(virtual_law_of(*build_scenario(configured_scenario(sw, draw_run(sw, 0), c)).controller)->overrides_guidance())
          << f << " " << sw.configs[c].name;
  }
}

TEST(SharedGuidance, AConfigurationWithAnExplicitOverrideIsDetectedAsDiffering) {
  const std::string f = test::source_path("sweeps/paper_circle_mc.json");
  json j = load_json_file(f);
  j["configurations"].push_back({{"name", "smc_own_k1"}, {"controller", {{"type", "smc"}, {"k1", 2.5}}}});
  const Sweep sw = sweep_from_json(j, test::source_path("sweeps"));
  const auto mism = sweep_mismatches(sw);
  EXPECT_NE(std::find(mism.begin(), mism.end(), "smc_own_k1.alpha_u"), mism.end());
  EXPECT_NE(std::find(mism.begin(), mism.end(), "smc_own_k1.omega"), mism.end());
  for (const auto& m : mism) EXPECT_EQ(m.rfind("smc_own_k1.", 0), 0u) << m;  // only the overriding one
  const Scenario sc = build_scenario(configured_scenario(sw, draw_run(sw, 0), sw.configs.size() - 1));
  EXPECT_EQ(virtual_law_of(*sc.controller)->guidance_overrides(), std::vector<std::string>{"k1"});
}

}  // namespace
}  // namespace usv
