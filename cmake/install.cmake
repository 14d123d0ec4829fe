# Install, CMake package and Debian packages (docs/install.md). Included at the
# end of the top-level CMakeLists.txt, once every target exists.
#
#   PREFIX/bin/usvbench, PREFIX/bin/usvbench-mpi (when built)
#   PREFIX/lib/libusvbench.a, PREFIX/include/usvbench/{core,controllers,experiments,...}/*.hpp
#   PREFIX/lib/cmake/usvbench/usvbench{Config,ConfigVersion,Targets}.cmake
#   PREFIX/share/usvbench/{scenarios,sweeps,tuning,suites,analysis/*.py}
#
# Components: runtime (bin/usvbench and the data), mpi (bin/usvbench-mpi), dev
# (library, headers, package files); `cpack -G DEB` makes one .deb of each.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Installing and packaging take what is built and build nothing: cpack would
# otherwise build every target (its preinstall step) inside the install tests.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

set(USV_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/usvbench)
set(USV_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/usvbench)
set(USV_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/usvbench)

# The data folders the executable reads through data_path() (core/data_dir.cpp).
# suites/ is listed ahead of its arrival; a folder that does not exist is skipped.
set(USV_DATA_FOLDERS scenarios sweeps tuning suites)
set(USV_SHIPPED_DATA_FOLDERS)
foreach(d IN LISTS USV_DATA_FOLDERS)
  if(IS_DIRECTORY ${PROJECT_SOURCE_DIR}/${d})
    list(APPEND USV_SHIPPED_DATA_FOLDERS ${d})
  endif()
endforeach()

# The build tree's data folder, BUILD/share/usvbench, has the layout of an
# installed one with every folder a link into the source tree, so an edit to a
# scenario or a plotting script is seen without a reconfigure. data_dir() finds
# it beside BUILD/usvbench or one level up (BUILD/tests/, BUILD/benchmarks/).
set(USV_BUILD_DATADIR ${PROJECT_BINARY_DIR}/share/usvbench)
file(MAKE_DIRECTORY ${USV_BUILD_DATADIR})
foreach(d IN LISTS USV_SHIPPED_DATA_FOLDERS ITEMS analysis)
  file(REMOVE ${USV_BUILD_DATADIR}/${d})
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${d} ${USV_BUILD_DATADIR}/${d} SYMBOLIC)
endforeach()

# The library: libusvbench.a, usvbench::usvbench both here and for a consumer.
# The include folder is the source tree here and PREFIX/include/usvbench when
# installed (the headers keep their core/..., experiments/... paths).
set_target_properties(usvbench_core PROPERTIES OUTPUT_NAME usvbench EXPORT_NAME usvbench)
set_property(TARGET usvbench_core PROPERTY INTERFACE_INCLUDE_DIRECTORIES
             $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${USV_INSTALL_INCLUDEDIR}>)
add_library(usvbench::usvbench ALIAS usvbench_core)
# The headers need C++17 in a consumer too.
target_compile_features(usvbench_core INTERFACE cxx_std_17)
# A sanitised library needs the sanitiser runtimes in every program that links
# it (the build tree has them from add_link_options).
if(USVBENCH_SANITIZE)
  target_link_options(usvbench_core INTERFACE $<INSTALL_INTERFACE:-fsanitize=address,undefined>)
endif()

install(TARGETS usvbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
if(TARGET usvbench-mpi)
  install(TARGETS usvbench-mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT mpi)
endif()
install(TARGETS usvbench_core EXPORT usvbenchTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
# The command line for a program of one's own (usvbench::cli: usv::cli::run of
# cli/entry.hpp, libusvbench_cli.a with what it links) and the plug-in API
# (usvbench::plugin: headers only, for a shared object loaded by --plugin;
# docs/extending.md).
set_target_properties(usvbench_cli PROPERTIES EXPORT_NAME cli)
set_target_properties(usvbench_plugin_api PROPERTIES EXPORT_NAME plugin)
set_property(TARGET usvbench_plugin_api APPEND PROPERTY INTERFACE_INCLUDE_DIRECTORIES
             $<INSTALL_INTERFACE:${USV_INSTALL_INCLUDEDIR}>)
set(USV_CLI_EXPORTED usvbench_cli usvbench_plugin_api)
if(TARGET usvbench_bench)  # `usvbench bench` is part of the command line
  list(APPEND USV_CLI_EXPORTED usvbench_bench usvbench_bench_states)
endif()
install(TARGETS ${USV_CLI_EXPORTED} EXPORT usvbenchTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(FILES cli/entry.hpp cli/plugin_api.hpp DESTINATION ${USV_INSTALL_INCLUDEDIR}/cli COMPONENT dev)
install(FILES experiments/run/conformance.hpp DESTINATION ${USV_INSTALL_INCLUDEDIR}/experiments/run COMPONENT dev)
# The headers of the library's folders. experiments/exec/mpi/ belongs to
# usvbench-mpi, whose library is not installed.
install(DIRECTORY core plants references disturbances controllers observers integrators analysis experiments
        DESTINATION ${USV_INSTALL_INCLUDEDIR} COMPONENT dev
        FILES_MATCHING PATTERN "*.hpp" PATTERN "mpi" EXCLUDE)

install(DIRECTORY ${USV_SHIPPED_DATA_FOLDERS} DESTINATION ${USV_INSTALL_DATADIR} COMPONENT runtime)
install(DIRECTORY analysis/ DESTINATION ${USV_INSTALL_DATADIR}/analysis COMPONENT runtime
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)

install(EXPORT usvbenchTargets NAMESPACE usvbench:: DESTINATION ${USV_INSTALL_CMAKEDIR} COMPONENT dev)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/usvbenchConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/cmake/usvbenchConfig.cmake
                              INSTALL_DESTINATION ${USV_INSTALL_CMAKEDIR}
                              PATH_VARS USV_INSTALL_DATADIR)
# 0.x releases are compatible with one another; 1.0 with none of them.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/usvbenchConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/usvbenchConfig.cmake ${PROJECT_BINARY_DIR}/cmake/usvbenchConfigVersion.cmake
        DESTINATION ${USV_INSTALL_CMAKEDIR} COMPONENT dev)

include(${PROJECT_SOURCE_DIR}/cmake/package.cmake)
