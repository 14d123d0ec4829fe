// Where usvbench finds the data it ships: scenarios/, sweeps/, tuning/ and the
// plotting scripts in analysis/.
#pragma once

#include <string>

namespace usv {

// The path of `rel` (e.g. "scenarios/paper_straight.json") in the data folder.
std::string data_path(const std::string& rel);

}  // namespace usv
