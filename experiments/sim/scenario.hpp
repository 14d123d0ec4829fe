// A scenario file: vessel, reference, disturbance, initial state, controller,
// observer, simulation and metrics settings. Every key has a documented
// default (docs/scenario.md); unknown keys and wrong types are errors that
// name the key.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "controllers/controller.hpp"
#include "core/params.hpp"
#include "disturbances/disturbance.hpp"
#include "observers/observer.hpp"
#include "plants/current.hpp"
#include "plants/sensors.hpp"
#include "plants/vessel.hpp"
#include "references/reference.hpp"

namespace usv {

struct InitialParams {
  Vec3 eta{0, 0, 0};  // [x m, y m, psi rad]
  Vec3 nu{0, 0, 0};   // [u m/s, v m/s, r rad/s]
  template <class Self, class V>
  static void visit(Self& self, V& v) { v("eta", self.eta); v("nu", self.nu); }
  void validate(const std::string&) const {}
};

struct SimulationParams {
  double t_final = 100.0;         // s
  double dt = 1e-3;               // s: RK4 step; DP5 initial step
  std::string integrator = "rk4"; // "rk4" | "dp5"
  double rtol = 1e-6, atol = 1e-8;   // dp5 only
  double max_step = 0.1;             // dp5 only, s
  double output_interval = 0.01;  // s: trajectory rows (the metrics use every node, analysis/metrics.hpp)
  double control_period = 0.0;    // s: > 0 gives sampled-data control with ZOH
  double divergence_bound = 1e8;  // any |state| beyond this counts as diverged
  std::uint64_t seed = 0;         // for random disturbance families
  template <class Self, class V>
  static void visit(Self& self, V& v) {
    v("t_final", self.t_final); v("dt", self.dt); v("integrator", self.integrator);
    v("rtol", self.rtol); v("atol", self.atol); v("max_step", self.max_step);
    v("output_interval", self.output_interval); v("control_period", self.control_period);
    v("divergence_bound", self.divergence_bound);
    seed_visit(self, v);
  }
  // `seed` is a 64-bit unsigned integer, which the generic reader does not take.
  static void seed_visit(SimulationParams& self, ParamReader& v);
  static void seed_visit(const SimulationParams& self, ParamWriter& v);
  void validate(const std::string& path) const;
  long steps() const;            // t_final / dt, rounded
  long steps_per_control() const;
};

struct MetricsParams {
  double settling_band = 1.0;     // m, docs/mathematics.md section 9
  double steady_fraction = 0.25;  // last fraction of the run for the steady-state RMS
  double velocity_band = 0.1;     // m/s, for the velocity-error settling time
  template <class Self, class V>
  static void visit(Self& self, V& v) {
    v("settling_band", self.settling_band); v("steady_fraction", self.steady_fraction); v("velocity_band", self.velocity_band);
  }
  void validate(const std::string& path) const;
};

// Relative model error of the plant: the plant uses vessel * (1 + error) while
// the controller and observer keep the nominal `vessel` (the realistic case).
struct ModelErrorParams {
  double m11 = 0, m22 = 0, m33 = 0, d11 = 0, d22 = 0, d33 = 0;
  template <class Self, class V>
  static void visit(Self& self, V& v) {
    v("m11", self.m11); v("m22", self.m22); v("m33", self.m33);
    v("d11", self.d11); v("d22", self.d22); v("d33", self.d33);
  }
  void validate(const std::string& path) const;
  VesselParams apply(const VesselParams& nominal) const;
};

// Copyable and cheap to copy: the plug-ins are immutable and thread-safe, so
// copies share them (a tuner copies a base scenario and replaces one section).
struct Scenario {
  std::string description;
  VesselParams nominal;        // section "vessel": the model the controller and observer use
  ModelErrorParams model_error;
  VesselParams vessel;         // the plant: nominal with model_error applied
  std::shared_ptr<const Reference> reference;
  std::shared_ptr<const Disturbance> disturbance;
  InitialParams initial;
  VirtualLawParams guidance;   // section "guidance": the virtual law every controller tracks
  std::shared_ptr<const Controller> controller;
  std::shared_ptr<const Observer> observer;
  SimulationParams sim;
  MetricsParams metrics;
  std::shared_ptr<const Current> current;  // section "current"
  SensorParams sensors;                    // section "sensors"

  // The sensors' sample period T_s: sensors.sample_period, else
  // simulation.control_period when > 0, else simulation.dt (plants/sensors.hpp).
  double sensor_sample_period() const;
  // The fully resolved scenario: every default filled in; building from it
  // gives the same run.
  json resolved() const;
};

// Builds and validates; throws InputError naming the key on bad input.
Scenario build_scenario(const json& j);

// What the run loop reads from a controller's diagnostic channels
// (Controller::diagnostic_channels), found by name once per run.
struct ChannelUse {
  unsigned divergence_mask = 0;  // bit i: channel i is a divergence quantity
  int ue = -1, ve = -1;          // the velocity errors' channels; both -1 unless both are declared
  int b_guarded = -1;            // the guard's channel; -1: not declared
};
// Checks the controller's declarations: at most ControlDiagnostics::kMaxChannels
// channels, unique, non-empty, none a harness column of trajectory.csv
// (core/trajectory_columns.hpp), and every divergence quantity one of them;
// an InputError naming the controller type otherwise.
ChannelUse channel_use(const Controller& c);

// Reads a JSON file; malformed JSON is an InputError with file, line and column.
json load_json_file(const std::string& path);

// scenarios/NAME.json of the data folder (core/data_dir.hpp), e.g. "paper_straight".
json paper_scenario_json(const std::string& name);

// Applies "a.b.c=value" (value parsed as JSON, else taken as a string). Setting a
// section's "type" resets that section to its new type's defaults.
void apply_override(json& scenario, const std::string& assignment);
void apply_overrides(json& scenario, const std::vector<std::string>& assignments);

}  // namespace usv
