// waypoints reference: the analytic derivatives against central finite
// differences of the position (within the Taylor bound of each difference, at
// random times and at and around knots), continuity of the third derivative
// across every knot, passage through every waypoint at its knot time, exact
// cases (uniform motion on a line, the smoothstep from rest), the numbers of
// the docs, and bad input naming the key.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "references/waypoints.hpp"
#include "reference_fd.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

using namespace reftest;

json waypoints_section(const std::string& start, const std::string& end) {
  return {{"type", "waypoints"},
          {"waypoints", {{0, 0}, {400, 30}, {420, 300}, {100, 350}, {150, 600}, {160, 610}}},
          {"leg_speeds", {8, 6, 9, 7, 3}},
          {"start", start},
          {"end", end}};
}

// Knot times from the documented rule: leg k takes L_k / V_k, once more for each rest end.
std::vector<double> expected_knot_times(const json& s) {
  const auto& P = s["waypoints"];
  const std::size_t n = P.size() - 1;
  std::vector<double> t = {0.0};
  for (std::size_t k = 0; k < n; ++k) {
    const double L = std::hypot(P[k + 1][0].get<double>() - P[k][0].get<double>(),
                                P[k + 1][1].get<double>() - P[k][1].get<double>());
    double h = L / s["leg_speeds"][k].get<double>();
    if (k == 0 && s["start"] == "rest") h += L / s["leg_speeds"][k].get<double>();
    if (k + 1 == n && s["end"] == "rest") h += L / s["leg_speeds"][k].get<double>();
    t.push_back(t.back() + h);
  }
  return t;
}

TEST(WaypointsReference, PassesEveryWaypointAtItsKnotTime) {
  for (const char* start : {"rest", "cruise"})
    for (const char* end : {"rest", "cruise"}) {
      const json s = waypoints_section(start, end);
      const auto r = make(s);
      const auto& w = dynamic_cast<const WaypointsReference&>(*r);
      const std::vector<double> t = expected_knot_times(s);
      ASSERT_EQ(w.knot_times().size(), t.size());
      for (std::size_t k = 0; k < t.size(); ++k) {
        EXPECT_NEAR(w.knot_times()[k], t[k], 1e-12 * t.back());
        const RefPoint p = r->eval(w.knot_times()[k]);
        EXPECT_NEAR(p.xd, s["waypoints"][k][0].get<double>(), 1e-9) << start << end << k;
        EXPECT_NEAR(p.yd, s["waypoints"][k][1].get<double>(), 1e-9) << start << end << k;
      }
      const RefPoint a = r->eval(0.0);
      EXPECT_EQ(std::string(start) == "rest", a.xd1 == 0 && a.yd1 == 0);
      const RefPoint e = r->eval(t.back() + 100.0);  // after the last waypoint: held or straight on
      const double ex = 160 + (std::string(end) == "rest" ? 0.0 : 3 * 10 / std::hypot(10.0, 10.0) * 100);
      EXPECT_NEAR(e.xd, ex, 1e-9) << start << end;
    }
}

TEST(WaypointsReference, DerivativesAgainstFiniteDifferencesAtRandomTimesAndKnots) {
  for (const char* start : {"rest", "cruise"})
    for (const char* end : {"rest", "cruise"}) {
      const auto r = make(waypoints_section(start, end));
      const auto& t = dynamic_cast<const WaypointsReference&>(*r).knot_times();
      const Bounds b = sampled_bounds(*r, t.front() - 20, t.back() + 20, t);
      std::mt19937_64 gen(3);
      std::uniform_real_distribution<double> T(t.front() - 20, t.back() + 20);
      for (int i = 0; i < 300; ++i) {
        const double s = T(gen);
        expect_derivatives(*r, s, 0.01, b, away_from_knots(s, 0.02, t));
        expect_derivatives(*r, s, 0.02, b, away_from_knots(s, 0.04, t));
      }
      for (double tk : t)
        for (double off : {-0.03, -0.007, 0.0, 0.007, 0.03}) expect_derivatives(*r, tk + off, 0.01, b, false);
    }
}

TEST(WaypointsReference, ThirdDerivativeHasNoJumpAtKnots) {
  const auto r = make(waypoints_section("rest", "cruise"));
  const auto& t = dynamic_cast<const WaypointsReference&>(*r).knot_times();
  const Bounds b = sampled_bounds(*r, -1, t.back() + 1, t);
  for (double tk : t) {
    // Analytic values on both sides, 1 microsecond apart: without a jump they
    // differ by at most 1e-6 times the bound of the next derivative.
    const RefPoint lo = r->eval(tk - 5e-7), hi = r->eval(tk + 5e-7);
    EXPECT_NEAR(lo.xd3, hi.xd3, 1e-6 * b.M4 + 1e-12) << tk;
    EXPECT_NEAR(lo.yd3, hi.yd3, 1e-6 * b.M4 + 1e-12) << tk;
    EXPECT_NEAR(lo.xd2, hi.xd2, 1e-6 * b.M3 + 1e-12) << tk;
    EXPECT_NEAR(lo.yd2, hi.yd2, 1e-6 * b.M3 + 1e-12) << tk;
    // Finite differences of the position whose stencils lie on one side only
    // (+-2h around tk -+ 2.5h): the jerks they see agree within their own error.
    // The true jerks 5h apart differ by at most 5 h M4, each difference errs by
    // at most 3 h M4 / 4 plus rounding: a jump J > 6.5 h M4 would show.
    const double h = 4e-3;
    const Fd L = central(*r, tk - 2.5 * h, h), R = central(*r, tk + 2.5 * h, h);
    const double jump_bound = 6.5 * h * b.M4 + 24 * 2.220446049250313e-16 * b.P / (h * h * h);
    EXPECT_NEAR(L.x3, R.x3, jump_bound) << tk;
    EXPECT_NEAR(L.y3, R.y3, jump_bound) << tk;
  }
}

TEST(WaypointsReference, ExactCasesUniformLineAndSmoothstepFromRest) {
  // Collinear waypoints at one speed, cruising through: uniform motion.
  const auto line = make({{"type", "waypoints"}, {"waypoints", {{0, 0}, {30, 40}, {90, 120}, {120, 160}}},
                          {"speed", 5}, {"start", "cruise"}, {"end", "cruise"}});
  for (double t = -10; t < 60; t += 0.37) {
    const RefPoint p = line->eval(t);
    EXPECT_NEAR(p.xd, 3 * t, 1e-9);
    EXPECT_NEAR(p.yd, 4 * t, 1e-9);
    EXPECT_NEAR(p.xd1, 3, 1e-11);
    EXPECT_NEAR(p.xd2, 0, 1e-11);
    EXPECT_NEAR(p.yd3, 0, 1e-11);
  }
  // One leg of L = 100 m from rest to cruise V = 4 m/s: h = 2 L / V and the
  // speed is V (6 s^5 - 15 s^4 + 10 s^3), s = t / h, whose integral is
  // x = V h (s^6 - 3 s^5 + 2.5 s^4).
  const auto ramp = make({{"type", "waypoints"}, {"waypoints", {{0, 0}, {100, 0}}}, {"speed", 4}, {"end", "cruise"}});
  const double h = 50;
  for (double t = 0; t <= h; t += 1.3) {
    const double s = t / h;
    const RefPoint p = ramp->eval(t);
    EXPECT_NEAR(p.xd, 4 * h * (std::pow(s, 6) - 3 * std::pow(s, 5) + 2.5 * std::pow(s, 4)), 1e-9);
    EXPECT_NEAR(p.xd1, 4 * (6 * std::pow(s, 5) - 15 * std::pow(s, 4) + 10 * std::pow(s, 3)), 1e-11);
    EXPECT_EQ(p.yd, 0.0);
  }
}

// The numbers docs/mathematics.md section 11.2 gives for the default round.
TEST(WaypointsReference, DefaultRoundNumbersOfTheDocs) {
  const auto r = make({{"type", "waypoints"}});
  const auto& t = dynamic_cast<const WaypointsReference&>(*r).knot_times();
  const double chords = 500 + std::hypot(300.0, 300.0) + 400 + std::hypot(400.0, 200.0) + 500;
  EXPECT_NEAR(t.back(), chords / 8 + 500.0 / 8, 1e-9);  // the first leg from rest
  EXPECT_NEAR(t.back(), 346.43, 0.005);
  double vmax = 0, amax = 0, rmin = 1e300;
  for (double s = 0; s <= t.back(); s += 0.01) {
    const RefPoint q = r->eval(s);
    const double v = std::hypot(q.xd1, q.yd1);
    vmax = std::max(vmax, v);
    amax = std::max(amax, std::hypot(q.xd2, q.yd2));
    if (v > 1.0) rmin = std::min(rmin, v * v * v / std::abs(q.xd1 * q.yd2 - q.yd1 * q.xd2));
  }
  EXPECT_NEAR(vmax, 10.1, 0.05);
  EXPECT_NEAR(amax, 0.28, 0.005);
  EXPECT_NEAR(rmin, 203.5, 0.5);
}

std::string error_of(const json& section) {
  try {
    make(section);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(WaypointsReference, BadInputNamesTheKey) {
  const json base = {{"type", "waypoints"}, {"waypoints", {{0, 0}, {100, 0}, {100, 100}}}};
  auto with = [&](const char* key, const json& v) {
    json s = base;
    s[key] = v;
    return error_of(s);
  };
  EXPECT_EQ(error_of(base), "no error");
  EXPECT_NE(with("waypoints", {{0, 0}}).find("reference.waypoints: needs at least 2 waypoints (got 1)"), std::string::npos);
  EXPECT_NE(with("waypoints", json::array()).find("reference.waypoints: needs at least 2"), std::string::npos);
  EXPECT_NE(with("waypoints", {{0, 0}, {5, 5}, {5, 5}}).find("reference.waypoints.2: equals waypoint 1"), std::string::npos);
  EXPECT_NE(with("waypoints", {{0, 0}, {5, "a"}}).find("reference.waypoints.1: must be [x, y]"), std::string::npos);
  EXPECT_NE(with("waypoints", {{0, 0}, {5, 5, 5}}).find("reference.waypoints.1: must be [x, y]"), std::string::npos);
  EXPECT_NE(with("waypoints", 3).find("reference.waypoints: must be an array"), std::string::npos);
  EXPECT_NE(with("speed", 0).find("reference.speed: must be > 0"), std::string::npos);
  EXPECT_NE(with("speed", -2).find("reference.speed: must be > 0"), std::string::npos);
  EXPECT_NE(with("leg_speeds", {1}).find("reference.leg_speeds: must have one entry per leg (2 legs, got 1)"),
            std::string::npos);
  EXPECT_NE(with("leg_speeds", {1, 0}).find("reference.leg_speeds.1: must be finite and > 0"), std::string::npos);
  EXPECT_NE(with("start", "stop").find("reference.start"), std::string::npos);
  EXPECT_NE(with("end", "drift").find("reference.end"), std::string::npos);
  EXPECT_NE(with("speeds", 3).find("reference.speeds: unknown key"), std::string::npos);
  WaypointsParams p;  // non-finite coordinates (JSON cannot hold them; a program can)
  p.waypoints = {{0, 0}, {std::nan(""), 1}};
  try {
    p.validate("reference");
    ADD_FAILURE() << "NaN accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("reference.waypoints.1.0: must be finite"), std::string::npos);
  }
  EXPECT_NE(error_of({{"type", "figure8"}, {"period", 0}}).find("reference.period: must be > 0"), std::string::npos);
  EXPECT_NE(error_of({{"type", "figure8"}, {"A", -1}}).find("reference.A: must be > 0"), std::string::npos);
}

TEST(WaypointsReference, ResolvedSectionReadsBackToTheSameTrajectory) {
  const auto r = make(waypoints_section("cruise", "rest"));
  const json j = r->to_json();
  EXPECT_EQ(j["waypoints"], waypoints_section("cruise", "rest")["waypoints"]);
  const auto again = make(j);
  for (double t = -5; t < 400; t += 7.1) {
    EXPECT_EQ(r->eval(t).xd, again->eval(t).xd);
    EXPECT_EQ(r->eval(t).yd3, again->eval(t).yd3);
  }
}

// A NaN time (a diverged integration) reads inside the segments, not past them.
TEST(WaypointsReference, NanTimeGivesNanNotAnOutOfRangeRead) {
  const RefPoint p = make({{"type", "waypoints"}})->eval(std::nan(""));
  EXPECT_TRUE(std::isnan(p.xd));
  EXPECT_TRUE(std::isnan(p.yd3));
}

}  // namespace
}  // namespace usv
