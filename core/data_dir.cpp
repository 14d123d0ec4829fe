#include "core/data_dir.hpp"

namespace usv {

// The source tree is the data folder of a build tree. USVBENCH_SOURCE_DIR is
// defined for this file alone (CMakeLists.txt), so no other object depends on
// where the tree was checked out.
std::string data_path(const std::string& rel) { return std::string(USVBENCH_SOURCE_DIR) + "/" + rel; }

}  // namespace usv
