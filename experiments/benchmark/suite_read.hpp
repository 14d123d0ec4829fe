// Internals of the suite reader shared by suite.cpp (the file) and
// suite_tasks.cpp (the tasks and their draws). Not a public interface.
#pragma once

#include <string>

#include "controllers/controller.hpp"
#include "experiments/benchmark/suite.hpp"

namespace usv {
namespace benchmark_detail {

// A task or controller name: 1 to 64 letters, digits and _, not "overall".
void check_name(const std::string& name, const std::string& path, const char* what);
// Task i of the suite with its draws (profile sizes); shared_vars come before the task's own.
SuiteTask read_task(const json& e, std::size_t i, const json& shared_vars, const std::string& base_dir,
                    const SuiteProfile& prof, std::uint64_t seed);
// Whether a run of this resolved scenario depends on simulation.seed: a random
// disturbance that draws (every type but none and sinusoids, plug-in types included;
// not gauss_markov with sigma 0 nor random_sinusoids with no terms), a
// Gauss-Markov current with a positive spread, or sensor noise. Nothing else
// reads the seed (controllers, observers and references get no seed).
bool seed_consumed(const json& scenario);
// A draw as the run it is: its resolved scenario, without simulation.seed when nothing consumes it.
std::string draw_identity(const RunDraw& d);
// No held-out draw of any task is the run (or has the seed) of a training draw
// of any task, and no two held-out draws of one task are the same run.
void check_disjoint(const std::vector<SuiteTask>& tasks);

// Refuses an objective term or constraint on a metric controller c cannot have (the velocity
// errors of a controller without ue and ve channels), naming the metric and the controller.
void check_metrics_defined(const Suite& s, std::size_t c, const Controller& ctl);

}  // namespace benchmark_detail
}  // namespace usv
