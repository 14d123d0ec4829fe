// Internals of the suite reader shared by suite.cpp (the file) and
// suite_tasks.cpp (the tasks and their draws). Not a public interface.
#pragma once

#include <string>

#include "experiments/benchmark/suite.hpp"

namespace usv {
namespace benchmark_detail {

// A task or controller name: 1 to 64 letters, digits and _, not "overall".
void check_name(const std::string& name, const std::string& path, const char* what);
// Task i of the suite with its draws (profile sizes); shared_vars come before the task's own.
SuiteTask read_task(const json& e, std::size_t i, const json& shared_vars, const std::string& base_dir,
                    const SuiteProfile& prof, std::uint64_t seed);
// No held-out draw of any task runs the scenario (or the seed) of a training draw.
void check_disjoint(const std::vector<SuiteTask>& tasks);

}  // namespace benchmark_detail
}  // namespace usv
