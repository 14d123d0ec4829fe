// Shared helpers for the test suite.
#pragma once

#include "test_paths.hpp"
#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "experiments/sim/scenario.hpp"

namespace usv::test {

inline std::string source_path(const std::string& rel) { return std::string(USVBENCH_SOURCE_DIR) + "/" + rel; }

// |a - b| / |b|, with |b| at least 1e-300.
inline double rel(double a, double b) { return std::fabs(a - b) / std::max(std::fabs(b), 1e-300); }

// s without leading and trailing spaces.
inline std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(' '), b = s.find_last_not_of(' ');
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// J(psi), the planar rotation of eq. 1, from std::cos, std::sin.
inline Mat3 rotation(double psi) {
  const double c = std::cos(psi), s = std::sin(psi);
  Mat3 J;
  J << c, -s, 0, s, c, 0, 0, 0, 1;
  return J;
}

inline json paper_scenario(const std::string& name) { return load_json_file(source_path("scenarios/" + name + ".json")); }

inline json with(json j, const std::vector<std::string>& sets) {
  apply_overrides(j, sets);
  return j;
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A vessel state scattered around the reference point: x[0..5] = eta, nu
// (within 30 m, 3 rad, u in 8 +- 6 m/s, |v| < 1.5 m/s, |r| < 0.2 rad/s).
template <class Vec, class Gen>
void scatter_vessel_state(Vec& x, const RefPoint& ref, Gen& gen) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  x[0] = ref.xd + 30 * U(gen);
  x[1] = ref.yd + 30 * U(gen);
  x[2] = 3.0 * U(gen);
  x[3] = 8 + 6 * U(gen);
  x[4] = 1.5 * U(gen);
  x[5] = 0.2 * U(gen);
}

// For tests that start the binary through /bin/sh with paths the test chose:
// s in single quotes for the shell.
inline std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> l;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) l.push_back(line);
  return l;
}

inline std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  std::string x;
  while (std::getline(ss, x, ',')) f.push_back(x);
  return f;
}

// A CSV (history.csv) without its last column (wall_seconds, the one that varies between runs).
inline std::string without_wall(const std::string& csv) {
  std::string out;
  for (const auto& l : lines(csv)) out += l.substr(0, l.rfind(',')) + "\n";
  return out;
}

// Fixed seeds only: tests are reproducible.
inline std::mt19937_64 rng(std::uint64_t seed) { return std::mt19937_64(seed); }

// build_scenario's InputError message for `j`, or "" when it builds.
inline std::string error_building(const json& j) {
  try {
    build_scenario(j);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace usv::test
