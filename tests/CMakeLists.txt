include(GoogleTest)
file(GLOB USV_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# The fuzzing entry points: fuzz_regressions_test.cpp replays fuzz/regressions/ through them.
add_executable(usvbench_tests ${USV_TEST_SOURCES} test_paths.cpp ${PROJECT_SOURCE_DIR}/fuzz/entry_points.cpp)
target_link_libraries(usvbench_tests PRIVATE usvbench_bench_states GTest::gtest_main)
# Test code is cold code (USV_COLD_FLAGS): the closed loop it runs is the libraries' -O3.
target_compile_options(usvbench_tests PRIVATE ${USV_WARNINGS} ${USV_COLD_FLAGS})
# The paths of this tree, for tests/test_paths.cpp alone (test_paths.hpp).
set(USV_TEST_PATHS USV_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}" USV_TEST_BINARY="$<TARGET_FILE:usvbench>")
add_dependencies(usvbench_tests usvbench)
if(USVBENCH_BUILD_BENCHMARKS)
  # bench_*_test.cpp check the benchmark family and `usvbench bench`.
  target_link_libraries(usvbench_tests PRIVATE usvbench_bench)
  target_compile_definitions(usvbench_tests PRIVATE USVBENCH_HAVE_BENCHMARKS=1)
endif()
gtest_discover_tests(usvbench_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

if(TARGET usvbench-mpi)
  # Run as root in CI: Open MPI refuses root without --allow-run-as-root.
  set(USV_MPIRUN ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe)
  add_executable(mpi_distributor_check mpi/mpi_distributor_check.cpp)
  target_link_libraries(mpi_distributor_check PRIVATE usvbench_mpi)
  foreach(n 1 2 3)
    add_test(NAME MpiDistributor.EveryTaskOnceAndOrderedGatherOn${n}Ranks
             COMMAND ${USV_MPIRUN} -n ${n} $<TARGET_FILE:mpi_distributor_check>)
    set_tests_properties(MpiDistributor.EveryTaskOnceAndOrderedGatherOn${n}Ranks PROPERTIES TIMEOUT 300)
  endforeach()
  target_compile_definitions(usvbench_tests PRIVATE USVBENCH_HAVE_MPI=1)
  list(APPEND USV_TEST_PATHS USV_TEST_MPI_BINARY="$<TARGET_FILE:usvbench-mpi>" USV_TEST_MPIRUN="${MPIEXEC_EXECUTABLE}")
  add_dependencies(usvbench_tests usvbench-mpi)
endif()
set_source_files_properties(test_paths.cpp PROPERTIES COMPILE_DEFINITIONS "${USV_TEST_PATHS}")
# cmake --install, find_package(usvbench) and cpack -G DEB (tests/install/).
add_subdirectory(install)

# Plug-ins for --plugin and check-plugin (tests/plugin_cli_test.cpp): the example
# of examples/out_of_tree_controller built here against the source tree, and the
# variants of tests/plugins/test_plugin.cpp. Headers only (usvbench_plugin_api).
set(USV_EXAMPLE_DIR ${PROJECT_SOURCE_DIR}/examples/out_of_tree_controller)
add_library(los_pid_plugin MODULE ${USV_EXAMPLE_DIR}/plugin.cpp ${USV_EXAMPLE_DIR}/los_pid.cpp)
target_link_libraries(los_pid_plugin PRIVATE usvbench_plugin_api)
target_compile_options(los_pid_plugin PRIVATE ${USV_WARNINGS})
foreach(v 1 2 3 4 5 6 7 8)
  add_library(test_plugin_${v} MODULE plugins/test_plugin.cpp ${USV_EXAMPLE_DIR}/los_pid.cpp)
  target_compile_definitions(test_plugin_${v} PRIVATE PLUGIN_VARIANT=${v})
  target_include_directories(test_plugin_${v} PRIVATE ${USV_EXAMPLE_DIR})
  target_link_libraries(test_plugin_${v} PRIVATE usvbench_plugin_api)
  target_compile_options(test_plugin_${v} PRIVATE ${USV_WARNINGS})
  add_dependencies(usvbench_tests test_plugin_${v})
endforeach()
add_dependencies(usvbench_tests los_pid_plugin)
set_property(SOURCE test_paths.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             USV_TEST_PLUGIN_DIR="$<TARGET_FILE_DIR:los_pid_plugin>")
