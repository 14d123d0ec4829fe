# The install tests (docs/install.md): a temporary prefix, a consumer project
# built against it, and the Debian packages. They read the built targets, so
# they run after the build like the rest of the suite.
set(USV_INSTALL_TESTS ${CMAKE_CURRENT_SOURCE_DIR})
# With usvbench-mpi, the prefix test also runs it under mpirun (as root in CI:
# Open MPI refuses root without --allow-run-as-root).
set(USV_INSTALL_MPIRUN)
if(TARGET usvbench-mpi)
  set(USV_INSTALL_MPIRUN ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe)
endif()
add_test(NAME Install.PrefixRunsReproduceMontecarloTune
         COMMAND bash ${USV_INSTALL_TESTS}/prefix_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                 ${USV_INSTALL_MPIRUN})

# The consumer is compiled like this tree: same compiler and build type.
set(USV_CONSUMER_ARGS -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE})
add_test(NAME Install.ConsumerFindsPackage
         COMMAND bash ${USV_INSTALL_TESTS}/consumer_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                 ${USV_CONSUMER_ARGS})
add_test(NAME Install.DebianPackageRuns COMMAND bash ${USV_INSTALL_TESTS}/deb_test.sh ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR})
set_tests_properties(Install.PrefixRunsReproduceMontecarloTune Install.ConsumerFindsPackage
                     Install.DebianPackageRuns PROPERTIES TIMEOUT 600 LABELS install)
# examples/out_of_tree_controller against the prefix: plug-in and own program (docs/extending.md).
add_test(NAME Install.OutOfTreeExampleRunsAsPluginAndProgram
         COMMAND bash ${USV_INSTALL_TESTS}/example_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                 ${USV_CONSUMER_ARGS})
set_tests_properties(Install.OutOfTreeExampleRunsAsPluginAndProgram PROPERTIES TIMEOUT 900 LABELS install)
