// Virtual control law of section 3.1 (eq. 8-11) and its derivatives (eq. 38),
// shared by every controller so that a comparison isolates the sliding design.
#pragma once

#include <cmath>
#include <string>

#include "controllers/guidance.hpp"
#include "core/math.hpp"
#include "core/types.hpp"

namespace usv {

// Which gain multiplies the cross terms of eq. 38. "corrected": the derivation
// of d/dt(k1 xe / Lambda) gives k1 in the x-bracket and k2 in the y-bracket;
// "paper": the printed eq. 38 swaps them (identical when k1 = k2).
enum class CrossGains { corrected, paper };

// The virtual law ready for evaluation: the resolved guidance with the eq. 38
// option as an enum, derived once when a controller is built.
struct VirtualLawGains {
  double k1 = 1.3, k2 = 1.3, D = 5.0;
  CrossGains cross = CrossGains::corrected;
  VirtualLawGains() = default;
  explicit VirtualLawGains(const VirtualLawParams& p)
      : k1(p.k1), k2(p.k2), D(p.D),
        cross(p.eq38_cross_gains == "paper" ? CrossGains::paper : CrossGains::corrected) {}
};

// No default member initialisers: virtual_law() writes every field, and a
// VirtualLaw with them would be cleared first by a 16-word `rep stos` in every
// controller call (a microcoded store loop per stage whose zeros are all
// overwritten).
struct VirtualLaw {
  double c, s;                // cos psi, sin psi
  double xe, ye;              // eq. 8
  double xe_dot, ye_dot;      // eq. 9, from the measured state
  double L;                   // Lambda = sqrt(xe^2 + ye^2 + D)
  double ax, ay;              // xd' - k1 xe / L, yd' - k2 ye / L
  double ax_dot, ay_dot;      // time derivatives of ax, ay (eq. 38 brackets)
  double alpha_u, alpha_v;    // eq. 11
  double omega;               // eq. 38: cos(psi) ay' - sin(psi) ax'
  double alpha_u_dot;         // exact: r alpha_v + cos(psi) ax' + sin(psi) ay'
  double alpha_v_dot;         // exact: -r alpha_u + omega
};

// The brackets of eq. 38 as a template, so that the same expression gives omega
// in double and omega' by forward-mode automatic differentiation.
// Given L2 = xe^2 + ye^2 + D and L = sqrt(L2) (virtual_law has them already).
template <class T>
void eq38_brackets(const T& xe, const T& ye, const T& xe_dot, const T& ye_dot, const T& xd2,
                   const T& yd2, const VirtualLawGains& p, const T& L2, const T& L, T& ax_dot, T& ay_dot) {
  const T L3 = L2 * L;
  if (p.cross == CrossGains::corrected) {  // docs/mathematics.md section 2
    ax_dot = xd2 - p.k1 * ((1.0 / L - xe * xe / L3) * xe_dot - xe * ye / L3 * ye_dot);
    ay_dot = yd2 - p.k2 * ((1.0 / L - ye * ye / L3) * ye_dot - xe * ye / L3 * xe_dot);
  } else {  // eq. 38 as printed: k2 in the x-bracket cross term, k1 in the y-bracket
    ax_dot = xd2 - p.k1 * (1.0 / L - xe * xe / L3) * xe_dot + p.k2 * (xe * ye / L3) * ye_dot;
    ay_dot = yd2 - p.k2 * (1.0 / L - ye * ye / L3) * ye_dot + p.k1 * (xe * ye / L3) * xe_dot;
  }
}

template <class T>
void eq38_brackets(const T& xe, const T& ye, const T& xe_dot, const T& ye_dot, const T& xd2,
                   const T& yd2, const VirtualLawGains& p, T& ax_dot, T& ay_dot) {
  using std::sqrt;
  const T L2 = xe * xe + ye * ye + p.D;
  const T L = sqrt(L2);
  eq38_brackets(xe, ye, xe_dot, ye_dot, xd2, yd2, p, L2, L, ax_dot, ay_dot);
}

inline VirtualLaw virtual_law(const VirtualLawGains& p, const VesselState& x, const RefPoint& ref) {
  VirtualLaw w;
  const double u = x.nu[0], v = x.nu[1], r = x.nu[2];
  const CosSin cs = x.heading();  // formed once per stage, shared with the plant and observer
  w.c = cs.c;
  w.s = cs.s;
  w.xe = x.eta[0] - ref.xd;
  w.ye = x.eta[1] - ref.yd;
  w.xe_dot = u * w.c - v * w.s - ref.xd1;
  w.ye_dot = u * w.s + v * w.c - ref.yd1;
  const double L2 = w.xe * w.xe + w.ye * w.ye + p.D;
  w.L = std::sqrt(L2);  // one sqrt for Lambda and eq. 38 (the same value eq38_brackets would compute)
  // k1/Lambda, k2/Lambda shared by ax, ay and the corrected eq. 38, which
  // factors as ax' = xd'' - (k1/L)(xe' - xe P), ay' = yd'' - (k2/L)(ye' - ye P),
  // P = (xe xe' + ye ye')/L^2: the same function as eq38_brackets in 19
  // operations instead of 26, equal up to rounding (a few ulp, not bit for
  // bit; tests/virtual_law_test.cpp bounds it).
  const double kx = p.k1 / w.L, ky = p.k2 / w.L;
  w.ax = ref.xd1 - kx * w.xe;
  w.ay = ref.yd1 - ky * w.ye;
  w.alpha_u = w.c * w.ax + w.s * w.ay;
  w.alpha_v = -w.s * w.ax + w.c * w.ay;
  if (p.cross == CrossGains::corrected) {
    const double P = (w.xe * w.xe_dot + w.ye * w.ye_dot) / L2;
    w.ax_dot = ref.xd2 - kx * (w.xe_dot - w.xe * P);
    w.ay_dot = ref.yd2 - ky * (w.ye_dot - w.ye * P);
  } else {
    eq38_brackets(w.xe, w.ye, w.xe_dot, w.ye_dot, ref.xd2, ref.yd2, p, L2, w.L, w.ax_dot, w.ay_dot);
  }
  w.omega = w.c * w.ay_dot - w.s * w.ax_dot;
  w.alpha_u_dot = r * w.alpha_v + w.c * w.ax_dot + w.s * w.ay_dot;
  w.alpha_v_dot = -r * w.alpha_u + w.omega;
  return w;
}

// The diagnostic channels every controller on this virtual law declares
// first, in this order (VirtualLawController::diagnostic_channels): the
// sliding surfaces, the velocity errors and the virtual law of eq. 10-11, and
// the |b| >= b_min guard (1 when active). Its own channels follow them.
enum VirtualLawChannel : int { kChS1, kChS2, kChUe, kChVe, kChAlphaU, kChAlphaV, kChBGuarded, kVirtualLawChannels };
inline const char* const kVirtualLawChannelNames[kVirtualLawChannels] = {"s1",      "s2",      "ue",       "ve",
                                                                         "alpha_u", "alpha_v", "b_guarded"};

// Writes the virtual law's channels (VirtualLawChannel) into d.
inline void fill_diagnostics(ControlDiagnostics& d, const VirtualLaw& w, double ue, double ve, double s1, double s2,
                             bool b_guarded) {
  d[kChS1] = s1;
  d[kChS2] = s2;
  d[kChAlphaU] = w.alpha_u;
  d[kChAlphaV] = w.alpha_v;
  d[kChUe] = ue;
  d[kChVe] = ve;
  d[kChBGuarded] = b_guarded ? 1.0 : 0.0;
}

// omega' (exact) by forward-mode AD of eq. 38, given u' and v' (which do not
// depend on tau_r, so there is no algebraic loop) and the reference's third
// derivative.
double omega_rate(const VirtualLawGains& p, const VesselState& x, const RefPoint& ref,
                  const VirtualLaw& w, double u_dot, double v_dot);

}  // namespace usv
