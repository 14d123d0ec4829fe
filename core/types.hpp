// Plain data shared by every plug-in family. Fixed-size Eigen types keep the
// closed-loop hot path free of heap allocation.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include <Eigen/Core>

#include "core/kernels/sincos.hpp"

namespace usv {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// Capacity of the closed-loop state [vessel | controller | observer]: the vessel
// has 6 entries, the largest controller state 3 (binn_ntsm: the integral of ue
// and the two BINN activities) and the largest observer state 9 (neso, leso:
// z1^, z2^, z3^), 18 in all; 48 leaves headroom for richer plug-ins (filters,
// adaptive gains) without touching this type. A fixed capacity keeps the state
// on the stack, so the RK stages never allocate; build_scenario rejects a
// plug-in combination that does not fit.
constexpr int kMaxStateSize = 48;
using StateVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxStateSize, 1>;

// cos psi and sin psi of a heading psi.
struct CosSin {
  double c = 1.0, s = 0.0;
};

// eta = [x, y, psi] (earth frame), nu = [u, v, r] (body frame), eq. 1-3.
// In one closed-loop stage the plant, the virtual law and the observer all
// rotate by the measured heading, so the state carries cos psi, sin psi with
// it: vessel_state() (experiments/sim/closed_loop.hpp) forms them once per
// stage by cache_heading(), and heading() hands them out. heading() checks the
// pair against the bits of the psi it was formed for and forms it afresh when
// eta[2] has changed since (a state built field by field), so the pair never
// disagrees with eta. fast_sincos (core/kernels/sincos.hpp): within ~1 ulp of
// the exact values, not bit for bit std::cos, std::sin.
struct VesselState {
  Vec3 eta = Vec3::Zero();
  Vec3 nu = Vec3::Zero();

  VesselState() = default;
  VesselState(const Vec3& eta_in, const Vec3& nu_in) : eta(eta_in), nu(nu_in) { cache_heading(); }

  CosSin heading() const {
    if (bits_of(eta[2]) != psi_bits_) return heading_uncached(eta[2]);
    return cs_;
  }
  void cache_heading() {
    cs_ = heading_of(eta[2]);
    psi_bits_ = bits_of(eta[2]);
  }
  [[gnu::always_inline]] static CosSin heading_of(double psi) {
    const SinCos sc = fast_sincos(psi);
    return CosSin{sc.c, sc.s};
  }
  // Out of line: the closed loop's stages always find the pair formed.
  [[gnu::noinline]] static CosSin heading_uncached(double psi) { return heading_of(psi); }

 private:
  static std::uint64_t bits_of(double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
  }
  CosSin cs_;                   // of the heading whose bits are psi_bits_ (default: psi = +0)
  std::uint64_t psi_bits_ = 0;
};

// Reference position and its first three time derivatives (the third is needed
// only by the exact omega' of the yaw law).
struct RefPoint {
  double xd = 0, yd = 0;
  double xd1 = 0, yd1 = 0;
  double xd2 = 0, yd2 = 0;
  double xd3 = 0, yd3 = 0;
};

// What an observer hands to a controller: tau_d^ and its time derivative.
struct DisturbanceEstimate {
  Vec3 tau_d_hat = Vec3::Zero();
  Vec3 tau_d_hat_dot = Vec3::Zero();
};

// The values of a controller's named diagnostic channels: value[i] is channel
// i of Controller::diagnostic_channels(), the names it declares once. compute()
// writes exactly those slots; the trajectory has one column per channel and
// the run loop finds what it reads (the divergence quantities, ue, ve,
// b_guarded) by name, resolved once per run. The capacity is fixed (no
// std::vector, no map) because compute() fills it at every node and must not
// allocate; 12 covers binn_ntsm's 10 (the virtual law's 7, Xu, Xv, b).
struct ControlDiagnostics {
  static constexpr int kMaxChannels = 12;
  std::array<double, kMaxChannels> value{};
  double& operator[](int i) { return value[static_cast<std::size_t>(i)]; }
  double operator[](int i) const { return value[static_cast<std::size_t>(i)]; }
};

}  // namespace usv
