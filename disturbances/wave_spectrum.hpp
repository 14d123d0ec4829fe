// "wave_spectrum": first-order wave forces from a JONSWAP or Pierson-Moskowitz
// sea, realised as a sum of N regular waves with random phases.
//
// ---- Sea state (long-crested, deep water) ---------------------------------
// Spectra as in DNV-RP-C205 "Environmental conditions and environmental loads"
// (sec. 3.5.5), omega_p = 2 pi / tp:
//   Pierson-Moskowitz ("pm"):
//     S_PM(w) = 5/16 hs^2 omega_p^4 w^-5 exp(-5/4 (w/omega_p)^-4)
//   JONSWAP ("jonswap", Hasselmann et al. 1973):
//     S_J(w)  = A_gamma S_PM(w) gamma^exp(-(w - omega_p)^2 / (2 s^2 omega_p^2)),
//     s = 0.07 (w <= omega_p), 0.09 (w > omega_p), A_gamma = 1 - 0.287 ln(gamma)
// (A_gamma is DNV's approximate normalisation: m0 = hs^2/16 to ~1 %.)
//
// Discretisation: N equal bins of width dw on [omega_min, omega_max]; component
// i has frequency w_i = omega_min + (i + u_i) dw with u_i ~ U[0,1) ("frequencies":
// "jittered", default: avoids the 2 pi/dw repetition period of equal spacing)
// or u_i = 1/2 ("equal"), amplitude a_i = sqrt(2 S(w_i) dw), phase
// phi_i ~ U[0, 2 pi), wavenumber k_i = w_i^2 / g (deep water). Wave elevation
// at the earth origin, waves travelling toward direction beta (rad from earth x / north):
//     zeta(t) = sum_i a_i cos(w_i t + phi_i)            (elevation(t))
// Its variance (time average) is m0_realised = sum_i a_i^2 / 2 ~ hs^2 / 16,
// so hs ~ 4 sqrt(var zeta).
//
// ---- Force model: GENERIC -------------------------------------------------
// No force RAOs (or hull geometry beyond main dimensions) exist for the BAY
// CLASS vessel, so the first-order wave force is a GENERIC model: the
// Froude-Krylov force on a rectangular box L x B x T_d (undisturbed incident
// wave pressure p = rho g a e^{kz} cos(...) integrated over the box; see e.g.
// Journee & Massie, Offshore Hydromechanics, ch. 6, or Faltinsen, Sea Loads on
// Ships and Offshore Structures, ch. 3). Diffraction, radiation, second-order
// drift and the hull shape are ignored; the per-channel "gain" calibrates the
// level. Do not read vessel-specific wave response into results from it.
//
// The disturbance is a function of time only, so the vessel heading is not
// known to it: the relative wave direction is taken for a FIXED nominal heading
// psi_nom ("heading", default 0) and a fixed nominal forward speed U ("speed",
// default 0) along that heading:
//     chi     = beta - psi_nom              (chi = 0: following sea, pi: head sea)
//     w_e,i   = w_i - k_i U cos(chi)        (encounter frequency)
//     theta_i = w_e,i t + phi_i
// With kx = k L cos(chi)/2, ky = k B sin(chi)/2, depth attenuation
// D(k) = (1 - e^{-k T_d}) / (k T_d), sinc(u) = sin(u)/u, sinc'(u) = (u cos u - sin u)/u^2:
//     tau_du = -gain_u sum_i 2 rho g a_i B T_d D(k_i) sinc(ky_i) sin(kx_i) sin(theta_i)
//     tau_dv = -gain_v sum_i 2 rho g a_i L T_d D(k_i) sinc(kx_i) sin(ky_i) sin(theta_i)
//     tau_dr = -gain_r sum_i rho g a_i T_d D(k_i) [L^2 sin(ky_i) sinc'(kx_i)
//                                                  - B^2 sin(kx_i) sinc'(ky_i)] cos(theta_i)
// (body frame x forward, y starboard, yaw N = x F_y - y F_x). Long-wave limit:
// tau_du -> -rho g k a (L B T_d) cos(chi) sin(theta), the pressure gradient times the
// box volume. sin(kx) is the wavelength attenuation: the force vanishes when
// the wavelength divides the box length.
//
// ---- Defaults --------------------------------------------------------------
// spectrum "jonswap", hs 2 m, tp 7 s, gamma 3.3, beta 3 pi/4 (bow-quartering
// sea for heading 0, so all three channels are excited), heading 0, speed 0,
// N 64, omega range [0.5, 4] omega_p (omega_min/omega_max null), jittered,
// rho 1025 kg/m^3, g 9.81 m/s^2, BAY CLASS main dimensions L 38.2 m, B 7.2 m,
// T_d 2.4 m (public data: length, beam, draught), gain [0.8, 0.3, 0.7].
// gain = 1 is the bare box Froude-Krylov force: RMS 1.28e5 N, 1.28e5 N,
// 1.47e6 N m for the default sea (the box displaces 677 t against the real
// vessel's 134 t, so it overestimates). The default gains bring the RMS to
// ~1.0e5 N, ~3.8e4 N, ~1.0e6 N m: the order of eq. 50 (RMS 1e5 N, 1e4 N, 1e6 N m).
//
// ---- Evaluation: exact sum, tabulated ----------------------------------------
// The exact sum costs one sin/cos pair per component (N = 64: ~4x the rest of a
// closed-loop derivative). So, at construction, the three channel forces and
// their exact time derivatives are tabulated on the grid t_j = j h_tab over
// [0, horizon] ("horizon": null -> DisturbanceContext::horizon, else 3600 s),
// and eval(t) is the cubic Hermite interpolant of the exact values and exact
// derivatives at the nodes; rate(t) is the exact derivative of that
// interpolant (continuous, C0, and consistent with eval). Error per component
// of encounter frequency w_e: relative <= (w_e h_tab)^4 / 384 in eval and
// ~(w_e h_tab)^3 / 72 in rate. "table_step": null picks h_tab = min(0.1 s,
// 0.2 / max|w_e|) (eval error <= 4.2e-6 relative, rate <= 1.1e-4); a number sets it
// (must satisfy h_tab max|w_e| <= 0.5); 0 disables the table (every call sums
// exactly). Outside [0, t_end] (t_end > horizon, the last node) eval/rate
// sum exactly, a jump of the size of the interpolation error at t_end.
// elevation() always sums exactly. Memory: 6 doubles per node (horizon 3600 s,
// h_tab 0.055 s: 3.1 MB).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "disturbances/disturbance.hpp"

namespace usv {

struct WaveSpectrumParams {
  std::string spectrum = "jonswap";  // "jonswap" | "pm"
  double hs = 2.0;                   // m, significant wave height (> 0)
  double tp = 7.0;                   // s, peak period (> 0)
  double gamma = 3.3;                // JONSWAP peak enhancement, [1, 10]; ignored for "pm"
  double beta = 2.356194490192345;   // rad, direction the waves travel toward, from earth x (north)
  double heading = 0.0;              // rad, nominal vessel heading psi_nom
  double speed = 0.0;                // m/s, nominal forward speed (encounter frequency)
  int N = 64;                        // number of wave components
  std::optional<double> omega_min;   // rad/s; null: 0.5 omega_p
  std::optional<double> omega_max;   // rad/s; null: 4 omega_p
  std::string frequencies = "jittered";  // "jittered" | "equal"
  double rho = 1025.0;               // kg/m^3
  double g = 9.81;                   // m/s^2
  double length = 38.2;              // m, box length L
  double beam = 7.2;                 // m, box beam B
  double draft = 2.4;                // m, box draught T_d
  Vec3 gain{0.8, 0.3, 0.7};          // per-channel calibration of the generic force model
  std::optional<double> table_step;  // s; null: auto (see above); 0: no table, exact sums
  std::optional<double> horizon;     // s, tabulated span; null: DisturbanceContext::horizon, else 3600
  template <class Self, class V>
  static void visit(Self& self, V& v) {
    v("spectrum", self.spectrum);
    v("hs", self.hs);
    v("tp", self.tp);
    v("gamma", self.gamma);
    v("beta", self.beta);
    v("heading", self.heading);
    v("speed", self.speed);
    v("N", self.N);
    v("omega_min", self.omega_min);
    v("omega_max", self.omega_max);
    v("frequencies", self.frequencies);
    v("rho", self.rho);
    v("g", self.g);
    v("length", self.length);
    v("beam", self.beam);
    v("draft", self.draft);
    v("gain", self.gain);
    v("table_step", self.table_step);
    v("horizon", self.horizon);
  }
  void validate(const std::string& path) const;
  double omega_p() const;
  double omega_lo() const;  // omega_min or 0.5 omega_p
  double omega_hi() const;  // omega_max or 4 omega_p
  // One-sided spectral density S(w), m^2 s/rad.
  double density(double w) const;
};

// One regular wave and its force coefficients: the channel forces are
// cu[c] cos(theta) + su[c] sin(theta).
struct WaveComponent {
  double omega = 0;      // rad/s
  double omega_e = 0;    // rad/s, encounter frequency
  double k = 0;          // rad/m
  double amplitude = 0;  // m
  double phase = 0;      // rad
  double c[3] = {0, 0, 0};
  double s[3] = {0, 0, 0};
};

class WaveSpectrumDisturbance final : public Disturbance {
 public:
  static constexpr double kDefaultHorizon = 3600.0;  // s
  static constexpr long kMaxTableNodes = 20'000'000;

  // `context_horizon` is used when p.horizon is null (<= 0: kDefaultHorizon).
  // `path` prefixes InputError messages of the checks that need the drawn
  // frequencies (table_step, horizon).
  WaveSpectrumDisturbance(const WaveSpectrumParams& p, std::uint64_t seed, double context_horizon = 0.0,
                          const std::string& path = "disturbance");
  static std::unique_ptr<Disturbance> from_json(const json& j, const std::string& path,
                                                const DisturbanceContext& ctx);
  Vec3 eval(double t) const override;
  Vec3 rate(double t) const override;
  json to_json() const override;

  // The exact sums (no table).
  Vec3 eval_exact(double t) const;
  Vec3 rate_exact(double t) const;
  double max_encounter_frequency() const;  // max_i |w_e,i|, rad/s
  double table_step() const { return h_tab_; }  // 0: no table
  double table_end() const { return t_tab_end_; }

  // Realised wave elevation at the earth origin, m.
  double elevation(double t) const;
  // sum a_i^2 / 2: the variance of elevation() (the realised m0).
  double realised_m0() const;
  // RMS of each force channel (sum of squared component amplitudes / 2).
  Vec3 force_rms() const;

  const WaveSpectrumParams& params() const { return p_; }
  const std::vector<WaveComponent>& components() const { return comp_; }

 private:
  WaveSpectrumParams p_;
  std::vector<WaveComponent> comp_;
  double h_tab_ = 0, t_tab_end_ = -1;
  std::vector<double> tab_;  // per node j: f0 f1 f2 f0' f1' f2' (exact)
};

}  // namespace usv
