// Where usvbench finds the data it ships: scenarios/, sweeps/, tuning/ and the
// plotting scripts in analysis/ (docs/install.md).
#pragma once

#include <string>

namespace usv {

// The data folder, decided once per process, in this order:
//   1. $USVBENCH_DATA_DIR when set and not empty (InputError naming it if it
//      holds no scenarios/);
//   2. EXE_DIR/share/usvbench: the build tree, whose folders link to the source tree;
//   3. EXE_DIR/../share/usvbench: an installed PREFIX/bin/usvbench, or a build
//      tree's tests/ and benchmarks/ executables;
// where EXE_DIR is the folder of the running executable (/proc/self/exe). No
// path is compiled in, so an installed prefix can be moved. IoError naming the
// folders it looked in when none holds scenarios/.
const std::string& data_dir();

// When USVBENCH_DATA_DIR is set, decides the data folder now (InputError if it
// holds no scenarios/), so that a command refuses it before writing anything.
void check_data_dir_override();

// The path of `rel` (e.g. "scenarios/paper_straight.json") in the data folder.
std::string data_path(const std::string& rel);

}  // namespace usv
