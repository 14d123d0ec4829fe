#pragma once

#include <array>
#include <vector>

#include "references/reference.hpp"

namespace usv {

// A trajectory through waypoints P_0 .. P_n at a cruise speed: one septic
// Hermite segment per leg, matching position, velocity, acceleration and jerk at
// both ends, so that the position is C3 everywhere (docs/mathematics.md,
// section "Figure-eight and waypoint references").
struct WaypointsParams {
  // A patrol round of five legs of 300-500 m with turns of 45-135 degrees.
  std::vector<std::array<double, 2>> waypoints = {{0, 0}, {500, 0}, {800, 300}, {800, 700}, {400, 900}, {0, 600}};
  double speed = 8.0;              // cruise speed, m/s
  std::vector<double> leg_speeds;  // empty: every leg at `speed`; else one per leg, m/s
  std::string start = "rest";      // "rest" or "cruise" at P_0
  // "cruise" (default): continue straight on; "rest": stop at P_n and hold it, which an
  // underactuated vessel cannot track (docs/scenario.md).
  std::string end = "cruise";
  // waypoints is read and written by read_waypoints_params / to_json (a list of pairs).
  template <class Self, class V>
  static void visit(Self& self, V& v) {
    v("speed", self.speed); v("leg_speeds", self.leg_speeds); v("start", self.start); v("end", self.end);
  }
  void validate(const std::string& path) const;
};

WaypointsParams read_waypoints_params(const json& section, const std::string& path);

class WaypointsReference final : public Reference {
 public:
  explicit WaypointsReference(const WaypointsParams& p);
  RefPoint eval(double t) const override;
  json to_json() const override;
  // t_i at which the trajectory passes P_i (t_0 = 0).
  const std::vector<double>& knot_times() const { return t_; }

 private:
  struct Segment {
    double h = 0, inv_h = 0;  // duration and its reciprocal
    std::array<double, 8> cx{}, cy{};  // coefficients in tau = (t - t_i) / h, lowest power first
  };
  WaypointsParams p_;
  std::vector<double> t_;         // knot times t_0 .. t_n
  std::vector<Segment> seg_;      // n segments
  double v0x_ = 0, v0y_ = 0;      // velocity before t_0 (zero at rest)
  double vnx_ = 0, vny_ = 0;      // velocity after t_n (zero at rest)
};

}  // namespace usv
