#include "test_paths.hpp"

namespace usv::test {
// The definitions come from tests/CMakeLists.txt as USV_TEST_* for this file only.
const char* source_dir() { return USV_TEST_SOURCE_DIR; }
const char* usvbench_binary() { return USV_TEST_BINARY; }
const char* plugin_dir() { return USV_TEST_PLUGIN_DIR; }
#ifdef USVBENCH_HAVE_MPI
const char* usvbench_mpi_binary() { return USV_TEST_MPI_BINARY; }
const char* mpirun() { return USV_TEST_MPIRUN; }
#endif
}  // namespace usv::test
