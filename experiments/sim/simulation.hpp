// Runs a scenario to the end (or to divergence): one loop over the integrator
// interface (integrators/integrator.hpp), streaming output samples and the
// per-node records (core/sample.hpp) to a sink (trajectory recorder, metrics
// accumulator, ...).
#pragma once

#include <functional>

#include "core/sample.hpp"
#include "experiments/sim/scenario.hpp"

namespace usv {

// Called with the simulated time now and then (about every 1 % of the run).
using ProgressFn = std::function<void(double t, double t_final)>;

// sink.on_step gets every accepted integration node (t = 0, then the end of
// every accepted step: RK4 step, DP5 step, or control period in sampled-data
// mode); sink.on_sample every output instant (k output_interval and t_final).
RunStatus run_simulation(const Scenario& s, SampleSink& sink, const ProgressFn& progress = {});

// The loop run_simulation takes, chosen from the integrator and the control
// mode only (never from the plug-ins or the closed-loop length):
//  rk4_inlined: RK4 on the continuous loop, the stage derivative inlined into
//    the step (Rk4Stepper::step_on with the model's final type);
//  stepper_interface: through the Stepper and OdeSystem interfaces (dp5,
//    sampled data).
enum class LoopPath { rk4_inlined, stepper_interface };
// run_simulation, with the loop it took written into `path` (tests).
RunStatus run_simulation(const Scenario& s, SampleSink& sink, const ProgressFn& progress, LoopPath& path);

}  // namespace usv
