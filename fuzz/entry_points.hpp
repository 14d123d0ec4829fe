// The fuzzing contract, shared by the libFuzzer harnesses (fuzz/fuzz_*.cpp) and
// the GoogleTest replay of fuzz/regressions/ (tests/fuzz_regressions_test.cpp):
// bytes in -> either InputError or a valid scenario out. Each check returns ""
// when the input was handled that way, or a description of what went wrong
// (another exception type, a resolved scenario that does not rebuild to
// itself). Crashes and sanitizer reports fail by themselves.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace usv::fuzz {

// The bytes as a scenario file: strict parse + build_scenario (+ resolved() round trip).
std::string check_scenario_bytes(const std::uint8_t* data, std::size_t size);
// The bytes as a sweep file (base/fragment paths are pinned to the shipped
// scenarios so that inputs cannot read arbitrary files): sweep_from_json, then
// the scenarios of runs 0 and 1 for every configuration.
std::string check_sweep_bytes(const std::uint8_t* data, std::size_t size);
// The bytes as a tune file (tune_from_json; base, sweep and fragment paths pinned
// to shipped files, and at most 16 draws per sweep section so that one input
// costs milliseconds): the tune spec, whose base must be a valid scenario.
std::string check_tune_bytes(const std::uint8_t* data, std::size_t size);
// The bytes as --set assignments, one per line (at most 16), on scenarios/paper_straight.json.
std::string check_override_bytes(const std::uint8_t* data, std::size_t size);

}  // namespace usv::fuzz
