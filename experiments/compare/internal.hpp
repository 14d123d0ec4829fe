// Internals of `usvbench compare` shared by compare.cpp (the stages) and
// report.cpp (compare.json, figures, report.md/html).
#pragma once

#include <string>
#include <vector>

#include "analysis/claims.hpp"
#include "experiments/compare/compare.hpp"

namespace usv {
namespace compare_detail {

// One run of the claims re-evaluation: key "<scenario>/<config>" of analysis/claims.hpp.
struct ClaimRun {
  std::string key;
  json spec;
};
// The paper scenarios (straight, circle and their *_limited versions) with every
// claims configuration (binn_ntsm, smc, nftsm, ntsm, binn_ntsm-ndob) that the
// compare file has; gains: per controller the tuned values (tuned_keys order),
// or empty for the printed/default gains.
std::vector<ClaimRun> claims_plan(const CompareSpec& s, const std::vector<std::vector<double>>& gains);

struct Outputs {
  std::vector<CompareControllerResult> results;
  std::vector<double> normalisers;
  std::vector<ClaimResult> claims_printed, claims_tuned;
  json paired;  // DIR/heldout/paired.json
  double wall_seconds = 0;
};

// Writes compare.json, figures/ and report.md/html (the writer process only).
void write_outputs(const CompareSpec& s, const CompareOptions& opt, const Outputs& o);

}  // namespace compare_detail
}  // namespace usv
