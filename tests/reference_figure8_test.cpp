// figure8: the implicit equation of the lemniscate of Gerono, the analytic
// derivatives against central finite differences of the position within the
// Taylor bound of each difference, the period, the mirror symmetry and the
// speeds and tip radius the defaults are chosen by.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "reference_fd.hpp"

namespace usv {
namespace {

using namespace reftest;

TEST(Figure8Reference, ImplicitEquationOfGeronoAndDerivatives) {
  const json s = {{"type", "figure8"}, {"cx", 40}, {"cy", -25}, {"A", 350}, {"B", 240}, {"period", 280}, {"phase", 0.7}};
  const auto r = make(s);
  const double w = 2 * 3.14159265358979323846 / 280;
  // |x'''| <= A w^3, |y'''| <= 4 B w^3; |x''''| <= A w^4, |y''''| <= 8 B w^4; |x'''''| <= A w^5, |y'''''| <= 16 B w^5.
  const double w3 = w * w * w;
  const Bounds b{40 + 350 + 240, std::max(350.0, 4 * 240.0) * w3, std::max(350.0, 8 * 240.0) * w3 * w,
                 std::max(350.0, 16 * 240.0) * w3 * w * w};
  std::mt19937_64 gen(19);
  std::uniform_real_distribution<double> T(-500.0, 1500.0);
  for (int i = 0; i < 200; ++i) {
    const double t = T(gen);
    const RefPoint p = r->eval(t);
    const double X = (p.xd - 40) / 350, Y = (p.yd + 25) / 240;
    EXPECT_NEAR(X * X * X * X, X * X - Y * Y, 1e-13) << t;  // X^4 = X^2 - Y^2
    expect_derivatives(*r, t, 0.5, b, true);
    expect_derivatives(*r, t, 0.05, b, true);
  }
  // theta = phase at t = 0: x_d = cx + A sin(phase).
  EXPECT_NEAR(r->eval(0).xd, 40 + 350 * std::sin(0.7), 1e-12);
}

TEST(Figure8Reference, PeriodAndDefaults) {
  const auto r = make({{"type", "figure8"}});
  std::mt19937_64 gen(8);
  std::uniform_real_distribution<double> T(0.0, 300.0);
  for (int i = 0; i < 100; ++i) {
    const double t = T(gen);
    const RefPoint a = r->eval(t), b = r->eval(t + 300.0), c = r->eval(t + 3000.0);
    for (const RefPoint& q : {b, c}) {
      EXPECT_NEAR(q.xd, a.xd, 1e-9);
      EXPECT_NEAR(q.yd, a.yd, 1e-9);
      EXPECT_NEAR(q.xd1, a.xd1, 1e-11);
      EXPECT_NEAR(q.yd1, a.yd1, 1e-11);
      EXPECT_NEAR(q.xd2, a.xd2, 1e-13);
      EXPECT_NEAR(q.yd2, a.yd2, 1e-13);
      EXPECT_NEAR(q.xd3, a.xd3, 1e-15);
      EXPECT_NEAR(q.yd3, a.yd3, 1e-15);
    }
  }
  // Half a period later the vessel is at the mirror point (x -> 2 cx - x, y unchanged).
  EXPECT_NEAR(r->eval(40).xd, -r->eval(190).xd, 1e-9);
  EXPECT_NEAR(r->eval(40).yd, r->eval(190).yd, 1e-9);
  // The defaults' claims: speed w sqrt(A^2 + B^2) at the centre, w B at the tips,
  // radius of curvature B^2 / A = 300 m at the tips (t = period / 4).
  const double w = 2 * 3.14159265358979323846 / 300;
  const RefPoint c = r->eval(0), tip = r->eval(75);
  EXPECT_NEAR(std::hypot(c.xd1, c.yd1), w * std::sqrt(2.0) * 300, 1e-12);
  const double v = std::hypot(tip.xd1, tip.yd1);
  EXPECT_NEAR(v, w * 300, 1e-12);
  EXPECT_NEAR(v * v * v / std::abs(tip.xd1 * tip.yd2 - tip.yd1 * tip.xd2), 300.0, 1e-9);
  EXPECT_LT(w * std::sqrt(2.0) * 300, 9.0);  // below the paper's circle speed (300 m x 0.03 rad/s)
  EXPECT_EQ(r->to_json(), json::parse(R"({"type":"figure8","cx":0.0,"cy":0.0,"A":300.0,"B":300.0,"period":300.0,"phase":0.0})"));
}

}  // namespace
}  // namespace usv
