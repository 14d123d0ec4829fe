// observers/neso: pointwise identities on fixed states, with no closed loop:
// the corrected tau_d^ form inverts d exactly and the paper's form differs from
// it when psi != 0; the model term F1^ + F2 tau is the true eta'' when the
// estimate is exact.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "observers/neso.hpp"
#include "plants/vessel.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

// z3^ holding d = J M^-1 tau_d exactly, for a given tau_d.
void set_z3(double* z, double psi, const VesselParams& m, const Vec3& tau_d) {
  const Vec3 d = test::rotation(psi) * Vec3(tau_d[0] / m.m11, tau_d[1] / m.m22, tau_d[2] / m.m33);
  for (int i = 0; i < 3; ++i) z[6 + i] = d[i];
}

TEST(Neso, CorrectedFormInvertsDExactlyAndPaperFormDiffersWhenPsiNonzero) {
  const VesselParams m;
  NesoParams pc, pp;
  pp.tau_d_hat_form = "paper";
  const Neso corrected(pc, m), paper(pp, m);
  const Vec3 tau_d{1e3, 2e2, 1e4};
  for (double psi : {0.0, 0.3, 1.2, -2.5}) {
    VesselState x;
    x.eta = {1, 2, psi};
    x.nu = {3, 0.2, 0.01};
    double z[9] = {1, 2, psi, 0, 0, 0, 0, 0, 0};
    set_z3(z, psi, m, tau_d);
    double dz[9];
    DisturbanceEstimate ec, ep;
    corrected.evaluate(0, x, z, ec, dz);
    paper.evaluate(0, x, z, ep, dz);
    // tau_d^ = M J^T z3^ recovers tau_d for any heading.
    EXPECT_LT((ec.tau_d_hat - tau_d).norm(), 1e-9 * tau_d.norm()) << "psi=" << psi;
    // tau_d^ = J^T M z3^ (the paper) agrees only at psi = 0 (m11 != m22).
    EXPECT_EQ(ep.tau_d_hat[2], ec.tau_d_hat[2]);
    if (psi == 0.0) {
      EXPECT_LT((ep.tau_d_hat - ec.tau_d_hat).norm(), 1e-9 * tau_d.norm());
    } else {
      EXPECT_GT((ep.tau_d_hat - ec.tau_d_hat).norm(), 1e-2 * tau_d.norm()) << "psi=" << psi;
    }
    // The paper form's own formula, written out.
    const Mat3 J = test::rotation(psi);
    const Vec3 z3(z[6], z[7], z[8]);
    const Vec3 paper_expected = J.transpose() * Vec3(m.m11, m.m22, m.m33).asDiagonal() * z3;
    EXPECT_LT((ep.tau_d_hat - paper_expected).norm(), 1e-9 * tau_d.norm());
  }
}

TEST(Neso, ModelTermEqualsTrueEtaSecondDerivativeWhenEstimateIsExact) {
  // With z1^ = eta, z2^ = J nu and z3^ = J M^-1 tau_d, eq. 17 gives
  // z1^' = eta' and z2^' = F1^ + F2 tau + d = eta'' of the plant (eq. 3).
  const VesselParams m;
  const Neso neso(NesoParams{}, m);
  const Vessel ves(m);
  auto g = test::rng(32);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    VesselState x;
    x.eta = {50 * U(g), 50 * U(g), 3 * U(g)};
    x.nu = {8 * U(g), 2 * U(g), 0.4 * U(g)};
    const Vec3 tau{1e5 * U(g), 0, 1e6 * U(g)};
    const Vec3 tau_d{1e4 * U(g), 1e3 * U(g), 1e5 * U(g)};
    double z[9];
    neso.init_state(x, z);
    set_z3(z, x.eta[2], m, tau_d);
    double dz[9];
    DisturbanceEstimate e;
    neso.evaluate(0, x, z, e, dz);
    neso.add_input(x, tau, z, dz);
    Vec3 eta_dot, nu_dot;
    ves.derivative(x, tau, tau_d, eta_dot, nu_dot);
    const double psi = x.eta[2], r = x.nu[2];
    Mat3 S;
    S << 0, -1, 0, 1, 0, 0, 0, 0, 0;
    const Vec3 eta_dd = r * S * test::rotation(psi) * x.nu + test::rotation(psi) * nu_dot;
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(dz[i], eta_dot[i], 1e-12 * (1 + std::fabs(eta_dot[i]))) << "z1' " << i;
      EXPECT_NEAR(dz[3 + i], eta_dd[i], 1e-10 * (1 + std::fabs(eta_dd[i]))) << "z2' " << i;
      EXPECT_EQ(dz[6 + i], 0.0) << "z3' with e1 = 0";
    }
    Vec3 eh, nh;
    ASSERT_TRUE(neso.state_estimate(x, z, eh, nh));
    EXPECT_LT((eh - x.eta).norm(), 1e-12);
    EXPECT_LT((nh - x.nu).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace usv
