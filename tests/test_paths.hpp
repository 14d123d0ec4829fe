// Paths of the build tree the tests run against. They are defined in
// tests/test_paths.cpp alone (CMake gives that file the definitions), so no
// other test object depends on where the tree was checked out or built.
#pragma once

namespace usv::test {
const char* source_dir();       // the source tree
const char* usvbench_binary();  // build/usvbench
const char* plugin_dir();       // the test plug-ins (tests/plugins/, examples/out_of_tree_controller/)
#ifdef USVBENCH_HAVE_MPI
const char* usvbench_mpi_binary();  // build/usvbench-mpi
const char* mpirun();
#endif
}  // namespace usv::test

#define USVBENCH_SOURCE_DIR (::usv::test::source_dir())
#define USVBENCH_BINARY (::usv::test::usvbench_binary())
#ifdef USVBENCH_HAVE_MPI
#define USVBENCH_MPI_BINARY (::usv::test::usvbench_mpi_binary())
#define USVBENCH_MPIRUN (::usv::test::mpirun())
#endif
