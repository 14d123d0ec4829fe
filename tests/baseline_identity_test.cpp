// Finite-difference checks of the baselines' sliding identities along the
// closed-loop flow (exact derivatives, ideal observer), as in
// sliding_identity_test.cpp for the proposed law:
//  smc   (controllers/smc.hpp):   s1' = -k1s sw(s1) / m11,
//                                 s2' = -b k2s sw(s2) / (m22 m33);
//  nftsm (controllers/nftsm.hpp): s1' = -kb1 (p1/q1) |ue|^(p1/q1-1) lambda1 sat(s1) / m11,
//                                 s2' = -kb2 (p2/q2) |ve'|^(p2/q2-1) b lambda2 sat(s2) / (m22 m33);
// plus nftsm with ka1 = ka2 = 0 reproducing ntsm (binn_ntsm, exact) exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "controllers/virtual_law_controller.hpp"
#include "controllers/binn_ntsm.hpp"
#include "controllers/nftsm.hpp"
#include "controllers/smc.hpp"
#include "core/math.hpp"
#include "experiments/sim/closed_loop.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

struct BaselineSurfaces {
  double s1, s2, ue, ve_dot, b;
};

// s1, s2 from the controller itself; ve' and b recomputed from the model.
BaselineSurfaces baseline_surfaces(const ClosedLoop& loop, double t, const StateVec& x) {
  StateVec dx(x.size());
  Sample smp;
  loop.derivative(t, x, dx, &smp);
  const auto& sc = loop.scenario();
  const auto& m = sc.nominal;
  const VesselState vs = vessel_state(x);
  const VirtualLaw w = virtual_law(virtual_law_of(*sc.controller)->virtual_law_gains(), vs, sc.reference->eval(t));
  const Vec3 d = sc.disturbance->eval(t);
  const double u = vs.nu[0], v = vs.nu[1], r = vs.nu[2];
  const double v_dot = (-m.m11 * u * r - m.d22 * v + d[1]) / m.m22;
  return {smp.diag[kChS1], smp.diag[kChS2], smp.diag[kChUe], v_dot - w.alpha_v_dot, m.m22 * w.alpha_u - m.m11 * u};
}

using Law = std::function<void(const BaselineSurfaces&, double& s1_law, double& s2_law)>;
using Select = std::function<bool(const BaselineSurfaces&)>;

// Random states around the reference; central differences along the flow.
// h: the central-difference step (truncation error O(h^2) times the third
// derivative of s along the flow).
void check_identities(const Scenario& sc, std::uint64_t seed, const Select& select, const Law& law,
                      double h = 1e-5, int want = 200) {
  ClosedLoop loop(sc);
  auto gen = test::rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 20000 && checked < want; ++trial) {
    const double t = 50.0 + 40.0 * U(gen);
    StateVec x = loop.initial_state();
    const RefPoint ref = sc.reference->eval(t);
    test::scatter_vessel_state(x, ref, gen);
    x[6] = 2.0 * U(gen);  // ∫ue
    const BaselineSurfaces sv = baseline_surfaces(loop, t, x);
    if (!select(sv)) continue;
    StateVec dx(x.size());
    loop.derivative(t, x, dx);
    const BaselineSurfaces sp = baseline_surfaces(loop, t + h, x + h * dx), sm = baseline_surfaces(loop, t - h, x - h * dx);
    const double s1_fd = (sp.s1 - sm.s1) / (2 * h), s2_fd = (sp.s2 - sm.s2) / (2 * h);
    double s1_law, s2_law;
    law(sv, s1_law, s2_law);
    EXPECT_NEAR(s1_fd, s1_law, 1e-5 * (1 + std::fabs(s1_law))) << "t=" << t << " trial " << trial;
    EXPECT_NEAR(s2_fd, s2_law, 1e-5 * (1 + std::fabs(s2_law))) << "t=" << t << " trial " << trial;
    ++checked;
  }
  EXPECT_EQ(checked, want) << "not enough admissible random states";
}

Scenario baseline(const std::string& scenario, const std::string& type, std::vector<std::string> sets) {
  sets.push_back("controller.type=" + type);
  sets.push_back("observer.type=ideal");
  return build_scenario(test::with(test::paper_scenario(scenario), sets));
}

// ---------------------------------------------------------------- smc

void check_smc(const Scenario& sc, std::uint64_t seed, double min_abs_s, double max_abs_s1 = 1e300) {
  const auto* c = dynamic_cast<const Smc*>(sc.controller.get());
  ASSERT_NE(c, nullptr);
  const auto& P = c->params();
  const auto& m = sc.nominal;
  check_identities(
      sc, seed,
      [&](const BaselineSurfaces& sv) {
        // Away from the switching surfaces (sign flips, sat kinks) and the b guard.
        auto away = [&](double s) {
          return std::fabs(s) > min_abs_s && std::fabs(std::fabs(s) - P.sat_delta) > 0.05 * P.sat_delta;
        };
        return away(sv.s1) && away(sv.s2) && std::fabs(sv.s1) < max_abs_s1 && std::fabs(sv.b) > 10 * P.b_min;
      },
      [&](const BaselineSurfaces& sv, double& s1_law, double& s2_law) {
        s1_law = -P.k1s * c->switching(sv.s1) / m.m11;
        s2_law = -sv.b * P.k2s * c->switching(sv.s2) / (m.m22 * m.m33);
      });
}

TEST(BaselineIdentity, SmcSignSwitchingStraight) {
  check_smc(baseline("paper_straight", "smc", {}), 21, 1e-3);
}

TEST(BaselineIdentity, SmcSignSwitchingUnequalVirtualGains) {
  // k1 != k2: checks the corrected cross gains of eq. 38 through omega'.
  check_smc(baseline("paper_circle", "smc", {"controller.k1=1.6", "controller.k2=2.0", "controller.D=10"}), 22,
            1e-3);
}

TEST(BaselineIdentity, SmcSatSwitchingInsideTheBoundaryLayer) {
  check_smc(baseline("paper_straight", "smc",
                     {"controller.switching=sat", "controller.sat_delta=5", "controller.c1=0.3", "controller.c2=0.7"}),
            23, 0.0, 0.95 * 5);
}

// ---------------------------------------------------------------- nftsm

void check_nftsm(const Scenario& sc, std::uint64_t seed, bool boundary_layer = false, double h = 1e-5) {
  const auto* c = dynamic_cast<const Nftsm*>(sc.controller.get());
  ASSERT_NE(c, nullptr);
  const auto& P = c->params();
  const auto& m = sc.nominal;
  const double r1 = double(P.p1) / P.q1, r2 = double(P.p2) / P.q2;
  check_identities(
      sc, seed,
      [&](const BaselineSurfaces& sv) {
        auto away = [&](double s) { return std::fabs(std::fabs(s) - P.sat_delta) > 0.05 * P.sat_delta; };
        return away(sv.s1) && away(sv.s2) && std::fabs(sv.b) > 10 * P.b_min && std::fabs(sv.ve_dot) > 1e-3 &&
               std::fabs(sv.ue) > 1e-3 && (!boundary_layer || std::fabs(sv.s1) < 0.95 * P.sat_delta);
      },
      [&](const BaselineSurfaces& sv, double& s1_law, double& s2_law) {
        s1_law = -P.kb1 * r1 * abs_pow(sv.ue, r1 - 1) * P.lambda1 * sat(sv.s1, P.sat_delta) / m.m11;
        s2_law = -P.kb2 * r2 * abs_pow(sv.ve_dot, r2 - 1) * sv.b * P.lambda2 * sat(sv.s2, P.sat_delta) /
                 (m.m22 * m.m33);
      },
      h);
}

TEST(BaselineIdentity, NftsmDefaultsStraight) { check_nftsm(baseline("paper_straight", "nftsm", {}), 31); }

TEST(BaselineIdentity, NftsmOtherExponentsAndGainsUnequalVirtualGains) {
  check_nftsm(baseline("paper_circle", "nftsm",
                       {"controller.k1=1.6", "controller.k2=2.0", "controller.D=10", "controller.ka1=3",
                        "controller.kb1=2", "controller.ka2=0.5", "controller.kb2=4", "controller.g1=2",
                        "controller.h1=1", "controller.p1=7", "controller.q1=5", "controller.g2=11",
                        "controller.h2=3", "controller.p2=9", "controller.q2=7"}),
              32, false, 1e-6);  // g2/h2 = 11/3: |s2| reaches ~1e4 at the random states, h = 1e-5 leaves ~3e-5
}

TEST(BaselineIdentity, NftsmInsideTheSatBoundaryLayer) {
  check_nftsm(baseline("paper_straight", "nftsm", {"controller.lambda1=10", "controller.sat_delta=100"}), 33,
              true);
}

TEST(BaselineIdentity, NftsmWithoutFastTermsIsNtsm) {
  // ka1 = ka2 = 0 turns the NFTSM surfaces into eq. 27 / 36 (kb = beta) and the
  // laws into eq. 31 / 43 with exact derivatives: same tau as "ntsm".
  const Scenario a = baseline("paper_straight", "nftsm", {"controller.ka1=0", "controller.ka2=0"});
  const Scenario b = baseline("paper_straight", "ntsm", {});
  ClosedLoop la(a), lb(b);
  auto gen = test::rng(34);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const double t = 50.0 + 40.0 * U(gen);
    const RefPoint ref = a.reference->eval(t);
    StateVec xa = la.initial_state(), xb = lb.initial_state();
    xa.head<6>() << ref.xd + 30 * U(gen), ref.yd + 30 * U(gen), 3.0 * U(gen), 8 + 6 * U(gen), 1.5 * U(gen),
        0.2 * U(gen);
    xa[6] = 2.0 * U(gen);
    xb.head<7>() = xa.head<7>();  // ntsm's BINN states do not enter its exact-mode law
    StateVec dxa(xa.size()), dxb(xb.size());
    Sample sa, sb;
    la.derivative(t, xa, dxa, &sa);
    lb.derivative(t, xb, dxb, &sb);
    for (int i : {0, 2})
      EXPECT_NEAR(sa.tau_cmd[i], sb.tau_cmd[i], 1e-9 * (1 + std::fabs(sb.tau_cmd[i]))) << "k=" << k << " i=" << i;
    EXPECT_NEAR(sa.diag[kChS1], sb.diag[kChS1], 1e-12 * (1 + std::fabs(sb.diag[kChS1])));
    EXPECT_NEAR(sa.diag[kChS2], sb.diag[kChS2], 1e-12 * (1 + std::fabs(sb.diag[kChS2])));
  }
}

// ---------------------------------------------------------------- validation

void expect_rejected(const std::string& type, const std::string& set, const std::string& key_in_message) {
  try {
    baseline("paper_straight", type, {set});
    FAIL() << set << " accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(key_in_message), std::string::npos) << e.what();
  }
}

TEST(BaselineValidation, BadParametersNameTheKey) {
  expect_rejected("smc", "controller.switching=tanh", "controller.switching");
  expect_rejected("smc", "controller.k2s=0", "controller.k2s");
  expect_rejected("smc", "controller.c1=-1", "controller.c1");
  expect_rejected("nftsm", "controller.p1=7", "controller.p1");  // 7/3 > 2
  expect_rejected("nftsm", "controller.q2=4", "controller.q2");  // even
  expect_rejected("nftsm", "controller.g1=3", "controller.g1");  // 3/5 < 5/3
  expect_rejected("nftsm", "controller.h2=0", "controller.h2");
  expect_rejected("nftsm", "controller.kb1=0", "controller.kb1");
  expect_rejected("ntsm", "controller.derivatives=binn", "controller.derivatives");
  expect_rejected("ntsm", "controller.derivatives=filtered", "controller.derivatives");
}

TEST(BaselineValidation, NtsmIsBinnNtsmWithExactDerivatives) {
  const Scenario s = baseline("paper_straight", "ntsm", {"controller.derivatives=exact"});
  const json j = s.controller->to_json();
  EXPECT_EQ(j.at("type"), "ntsm");
  EXPECT_EQ(j.at("derivatives"), "exact");
  json keys_ntsm = j, keys_binn = baseline("paper_straight", "binn_ntsm", {}).controller->to_json();
  keys_ntsm.erase("type");
  keys_binn.erase("type");
  for (auto it = keys_binn.begin(); it != keys_binn.end(); ++it) EXPECT_TRUE(keys_ntsm.contains(it.key())) << it.key();
  EXPECT_EQ(keys_ntsm.size(), keys_binn.size());
}

}  // namespace
}  // namespace usv
