// docs/mathematics.md section 5: with exact derivatives and the ideal observer the closed loop
// obeys s1' = -beta1 (p1/q1) |ue|^(p1/q1-1) lambda1 sat(s1) / m11 and
// s2' = -beta2 (p2/q2) |ve'|^(p2/q2-1) b lambda2 sat(s2) / (m22 m33).
// Checked by central finite differences along the flow at random states: the
// strongest test of the controller algebra (eq. 27-43).
#include <gtest/gtest.h>

#include <cmath>

#include "controllers/virtual_law_controller.hpp"
#include "controllers/binn_ntsm.hpp"
#include "core/math.hpp"
#include "experiments/sim/closed_loop.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

struct SurfaceValues {
  double s1, s2, ue, ve_dot, b;
};

// s1, s2 and the factors of the identities at (t, x), from the controller itself.
SurfaceValues surfaces(const ClosedLoop& loop, double t, const StateVec& x) {
  StateVec dx(x.size());
  Sample smp;
  loop.derivative(t, x, dx, &smp);
  const auto& sc = loop.scenario();
  const auto& m = sc.nominal;
  const auto* c = dynamic_cast<const BinnNtsm*>(sc.controller.get());
  const VesselState vs = vessel_state(x);
  const RefPoint ref = sc.reference->eval(t);
  const VirtualLaw w = virtual_law(virtual_law_of(*c)->virtual_law_gains(), vs, ref);
  const Vec3 d = sc.disturbance->eval(t);
  const double u = vs.nu[0], v = vs.nu[1], r = vs.nu[2];
  const double v_dot = (-m.m11 * u * r - m.d22 * v + d[1]) / m.m22;
  SurfaceValues out;
  out.s1 = smp.diag[kChS1];
  out.s2 = smp.diag[kChS2];
  out.ue = smp.diag[kChUe];
  out.ve_dot = v_dot - w.alpha_v_dot;
  out.b = m.m22 * w.alpha_u - m.m11 * u;
  return out;
}

void check_identities(const std::string& scenario_name, const std::vector<std::string>& extra, std::uint64_t seed,
                      bool (*select)(const SurfaceValues&, double, double)) {
  std::vector<std::string> sets = {"controller.derivatives=exact", "observer.type=ideal"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  const Scenario sc = build_scenario(test::with(test::paper_scenario(scenario_name), sets));
  const auto* c = dynamic_cast<const BinnNtsm*>(sc.controller.get());
  ASSERT_NE(c, nullptr);
  const auto& P = c->params();
  const auto& m = sc.nominal;
  ClosedLoop loop(sc);
  auto gen = test::rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 4000 && checked < 200; ++trial) {
    const double t = 50.0 + 40.0 * U(gen);
    StateVec x = loop.initial_state();
    const RefPoint ref = sc.reference->eval(t);
    test::scatter_vessel_state(x, ref, gen);
    x[6] = 0.2 * U(gen);
    x[7] = 2 * U(gen);
    x[8] = 2 * U(gen);
    const SurfaceValues sv = surfaces(loop, t, x);
    if (!select(sv, P.sat_delta, P.b_min)) continue;
    StateVec dx(x.size());
    loop.derivative(t, x, dx);
    const double h = 1e-5;
    const StateVec xp = x + h * dx, xm = x - h * dx;
    const SurfaceValues sp = surfaces(loop, t + h, xp), sm = surfaces(loop, t - h, xm);
    const double s1_fd = (sp.s1 - sm.s1) / (2 * h);
    const double s2_fd = (sp.s2 - sm.s2) / (2 * h);
    const double r1 = double(P.p1) / P.q1, r2 = double(P.p2) / P.q2;
    const double s1_law = -P.beta1 * r1 * abs_pow(sv.ue, r1 - 1) * P.lambda1 * sat(sv.s1, P.sat_delta) / m.m11;
    const double s2_law =
        -P.beta2 * r2 * abs_pow(sv.ve_dot, r2 - 1) * sv.b * P.lambda2 * sat(sv.s2, P.sat_delta) / (m.m22 * m.m33);
    EXPECT_NEAR(s1_fd, s1_law, 1e-5 * (1 + std::fabs(s1_law))) << "t=" << t << " trial " << trial;
    EXPECT_NEAR(s2_fd, s2_law, 1e-5 * (1 + std::fabs(s2_law))) << "t=" << t << " trial " << trial;
    ++checked;
  }
  EXPECT_EQ(checked, 200) << "not enough admissible random states";
}

// Away from the kinks of sat (|s| = delta) and from the b guard.
bool smooth_region(const SurfaceValues& sv, double delta, double b_min) {
  auto away = [delta](double s) { return std::fabs(std::fabs(s) - delta) > 0.05 * delta; };
  return away(sv.s1) && away(sv.s2) && std::fabs(sv.b) > 10 * b_min && std::fabs(sv.ve_dot) > 1e-3 &&
         std::fabs(sv.ue) > 1e-3;
}

// Inside the boundary layer, where sat is linear and the identity is most sensitive.
bool boundary_layer(const SurfaceValues& sv, double delta, double b_min) {
  return smooth_region(sv, delta, b_min) && std::fabs(sv.s1) < 0.95 * delta;
}

TEST(SlidingIdentity, StraightScenarioSurfaceDerivativesMatchReachingLawsByFiniteDifferences) {
  check_identities("paper_straight", {}, 11, smooth_region);
}

TEST(SlidingIdentity, CircleScenarioWithUnequalGainsMatchesReachingLaws) {
  // k1 != k2 here: this would fail with the printed cross gains of eq. 38.
  check_identities("paper_circle", {}, 12, smooth_region);
}

TEST(SlidingIdentity, HoldsInsideTheSatBoundaryLayer) {
  check_identities("paper_straight", {"controller.lambda1=10", "controller.sat_delta=100"}, 13, boundary_layer);
}

TEST(SlidingIdentity, HoldsWithBeta2NotOneUsingCorrectedEq42Coefficient) {
  check_identities("paper_circle", {"controller.beta2=3"}, 14, smooth_region);
}

TEST(SlidingIdentity, PrintedEq42CoefficientBreaksTheIdentityWhenBeta2IsNotOne) {
  // The paper-literal option exists for reproduction; this proves it differs.
  const Scenario sc = build_scenario(test::with(
      test::paper_scenario("paper_circle"),
      {"controller.derivatives=exact", "observer.type=ideal", "controller.beta2=3", "controller.eq42_coefficient=paper"}));
  const auto* c = dynamic_cast<const BinnNtsm*>(sc.controller.get());
  const auto& P = c->params();
  ClosedLoop loop(sc);
  StateVec x = loop.initial_state();
  const double t = 30;
  const RefPoint ref = sc.reference->eval(t);
  x[0] = ref.xd + 5; x[1] = ref.yd - 7; x[2] = 0.3; x[3] = 7; x[4] = 0.4; x[5] = 0.05;
  const SurfaceValues sv = surfaces(loop, t, x);
  StateVec dx(x.size());
  loop.derivative(t, x, dx);
  const double h = 1e-5;
  const double s2_fd = (surfaces(loop, t + h, x + h * dx).s2 - surfaces(loop, t - h, x - h * dx).s2) / (2 * h);
  const double r2 = double(P.p2) / P.q2;
  const auto& m = sc.nominal;
  const double s2_law =
      -P.beta2 * r2 * abs_pow(sv.ve_dot, r2 - 1) * sv.b * P.lambda2 * sat(sv.s2, P.sat_delta) / (m.m22 * m.m33);
  EXPECT_GT(std::fabs(s2_fd - s2_law), 1e-3 * (1 + std::fabs(s2_law)));
}

}  // namespace
}  // namespace usv
