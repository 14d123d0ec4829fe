// The conformance checks every controller and observer plug-in passes
// (tests/conformance_test.cpp runs them on every registered type; `usvbench
// check-plugin PATH.so` and a plug-in author's own test run them on theirs).
// Each plug-in runs in the paper_straight scenario of the data folder:
//  - a controller with its own defaults ({"type": name}) and the ideal observer;
//  - an observer with its own defaults and the scenario's binn_ntsm gains.
// The checks:
//  channels            the controller's diagnostic channels are unique, non-empty
//                      names (at most ControlDiagnostics::kMaxChannels), its
//                      divergence quantities among them, and compute() at 10
//                      random states writes exactly them: every declared slot
//                      of a NaN-filled ControlDiagnostics, no slot past them;
//  finite_control      finite command, derivative, estimate and divergence
//                      quantities on the reference and at 50 random states; no
//                      sway force; a controller on the virtual law (eq. 11) has
//                      ue = ve = 0 and alpha_u = c xd' + s yd' on the reference;
//  repeatable          three 5 s runs (the same scenario twice, a rebuilt one) bit for bit;
//  round_trip          the resolved parameters rebuild the same parameters;
//  unknown_key         an unknown key is an InputError naming FAMILY.no_such_key;
//  tracks              100 s without divergence, final e_p < 5 m, steady RMS e_p < 15 m
//                      (e_p(0) = 53.9 m: acceptance bounds, a tenth of the initial error).
#pragma once

#include <string>
#include <vector>

namespace usv::conformance {

struct Failure {
  std::string check;    // one of check_names()
  std::string message;  // what failed, where
};

// The checks, in the order they run.
std::vector<std::string> check_names();

// Runs one check on the registered type `name` of `family` ("controller" or
// "observer"); its failures, empty when it passes. An exception of the plug-in
// is a failure of the check.
std::vector<Failure> run_check(const std::string& family, const std::string& name, const std::string& check);

// Every check on a registered controller / observer type.
std::vector<Failure> check_controller(const std::string& name);
std::vector<Failure> check_observer(const std::string& name);

}  // namespace usv::conformance
