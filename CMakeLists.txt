cmake_minimum_required(VERSION 3.20)
project(usvbench VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(USVBENCH_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(USVBENCH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(USVBENCH_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(USVBENCH_PCH "Precompile the heavy third-party headers (nlohmann-json, Eigen; GoogleTest for the tests)" ON)
option(USVBENCH_UNITY "Compile the cold sources (command line, I/O, tuning, tests, ...) in a few translation units (cmake/unity.cmake)" ON)
option(USVBENCH_FUZZ "Build the libFuzzer harnesses in fuzz/ (needs clang; see scripts/fuzz.sh)" OFF)

# A missing dependency stops configure with the Debian package that provides it.
macro(usv_require pkg debian)
  find_package(${pkg} ${ARGN} QUIET)
  if(NOT ${pkg}_FOUND)
    message(FATAL_ERROR "usvbench needs ${pkg}: install it with `apt-get install -y ${debian}` "
                        "(or run `bash scripts/bootstrap.sh`, with --test for the test extras).")
  endif()
endmacro()

usv_require(Eigen3 libeigen3-dev 3.3 NO_MODULE)
usv_require(nlohmann_json nlohmann-json3-dev 3.9)
usv_require(NLopt libnlopt-cxx-dev)
usv_require(OpenMP "g++ (libgomp1)")
usv_require(CLI11 libcli11-dev)
if(USVBENCH_BUILD_TESTS)
  usv_require(GTest libgtest-dev)
endif()
if(USVBENCH_BUILD_BENCHMARKS)
  usv_require(benchmark libbenchmark-dev)
endif()
find_package(Python3 COMPONENTS Interpreter)

# The Python module (python/, docs/python.md) for Debian's /usr/bin/python3: on when pybind11 is
# found. Not with the sanitisers: a Python host process would need libasan preloaded
# (docs/building.md). The module links the static libraries into a shared object, so they are
# position-independent code then; -fno-semantic-interposition lets the compiler inline and call
# their functions directly as in the executables' -fPIE code.
set(USV_PYTHON_DEFAULT OFF)
if(NOT USVBENCH_SANITIZE AND NOT USVBENCH_FUZZ AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The interpreter of the Python module")
  find_package(Python COMPONENTS Interpreter Development.Module QUIET)
  if(Python_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(pybind11_FOUND)
    set(USV_PYTHON_DEFAULT ON)
  endif()
endif()
option(USVBENCH_PYTHON "Build the Python module usvbench (pybind11, /usr/bin/python3)" ${USV_PYTHON_DEFAULT})
if(USVBENCH_PYTHON)
  if(USVBENCH_SANITIZE OR USVBENCH_FUZZ)
    message(FATAL_ERROR "USVBENCH_PYTHON=ON does not go with USVBENCH_SANITIZE or USVBENCH_FUZZ (docs/building.md)")
  endif()
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "USVBENCH_PYTHON=ON needs pybind11 and the headers of /usr/bin/python3: "
                        "apt-get install -y pybind11-dev python3-pybind11 python3-dev")
  endif()
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()

set(USV_WARNINGS -Wall -Wextra -Wpedantic)
if(USVBENCH_PCH)
  list(APPEND USV_WARNINGS -Winvalid-pch)  # a precompiled header that cannot be used says so
endif()
# The math functions need not set errno (no code reads errno after them): sqrt
# is then the one instruction, without the compare and branch to the library
# call that would set EDOM for a negative argument. The values are unchanged.
add_compile_options(-fno-math-errno)
if(USVBENCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "USVBENCH_FUZZ=ON needs clang: configure with CXX=clang++-14 (apt-get install -y clang-14 "
                        "libfuzzer-14-dev libomp-14-dev), or run `bash scripts/fuzz.sh`.")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(USVBENCH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# The library is compiled in two parts.
# - Hot: the code of the closed loop, run once per derivative or per integration step (the
#   plug-in folders, experiments/sim, the metrics' accumulation, the trajectory recorder).
#   The build type's flags (-O3 in Release), one translation unit per source.
# - Cold: everything around the runs (parameters, I/O, sweeps, Monte Carlo, tuning,
#   statistics, the reproduction and the benchmark suite), where the compiler's time goes to
#   nlohmann-json's templates. USVBENCH_COLD_OPT (-Og, GCC's level for fast compilation with
#   the cheap optimisations) outside Debug builds: the usvbench target builds in about half the
#   compiler time. The results are the same bits: no level changes floating-point semantics
#   without -ffast-math, and the reproduction's and the quick benchmark's files are
#   byte-identical. docs/performance.md, "Set-up and build time", has the measurements.
set(USVBENCH_COLD_OPT "-Og" CACHE STRING
    "Optimisation flags of the code outside the closed loop (empty: the build type's)")
# A value is a list of flags, written with spaces or semicolons. Flags that change floating-point
# results are refused: the cold code's results must be the same bits as at the hot code's level.
string(REPLACE ";" " " USV_COLD_OPT_TEXT "${USVBENCH_COLD_OPT}")
separate_arguments(USV_COLD_OPT_LIST UNIX_COMMAND "${USV_COLD_OPT_TEXT}")
foreach(flag IN LISTS USV_COLD_OPT_LIST)
  if(flag MATCHES "^-(Ofast|ffast-math|funsafe-math-optimizations|ffinite-math-only|fassociative-math|freciprocal-math|fno-signed-zeros|ffp-contract=fast|march=|mfma|mavx)")
    message(FATAL_ERROR "USVBENCH_COLD_OPT: ${flag} changes floating-point results (the cold code must give the "
                        "same bits as the hot code); use an optimisation level such as -Og, -O1, -O2 or -O3")
  endif()
  if(NOT flag MATCHES "^-")
    message(FATAL_ERROR "USVBENCH_COLD_OPT: \"${flag}\" is not a compiler flag (expected e.g. -Og)")
  endif()
endforeach()
set(USV_COLD_FLAGS "")
foreach(flag IN LISTS USV_COLD_OPT_LIST)
  list(APPEND USV_COLD_FLAGS "$<$<NOT:$<CONFIG:Debug>>:${flag}>")
endforeach()
file(GLOB USV_HOT_SOURCES CONFIGURE_DEPENDS
  plants/*.cpp references/*.cpp disturbances/*.cpp controllers/*.cpp observers/*.cpp
  integrators/*.cpp experiments/sim/*.cpp)
list(APPEND USV_HOT_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/analysis/metrics.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/experiments/run/recorder.cpp)
# The set-up code among them: reading a scenario and resolving its plug-ins. (The integrator
# registry stays hot: the steppers are defined in their headers alone, for the run loop's
# static calls, so constructing them there compiles their virtual step functions there.)
set(USV_SETUP_SOURCES controllers/registry.cpp references/registry.cpp observers/registry.cpp
    disturbances/registry.cpp experiments/sim/scenario.cpp experiments/sim/channel_use.cpp)
list(TRANSFORM USV_SETUP_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
list(REMOVE_ITEM USV_HOT_SOURCES ${USV_SETUP_SOURCES})
file(GLOB USV_COLD_SOURCES CONFIGURE_DEPENDS
  core/*.cpp analysis/*.cpp experiments/io/*.cpp experiments/exec/*.cpp experiments/run/*.cpp
  experiments/sweep/*.cpp experiments/montecarlo/*.cpp experiments/tune/*.cpp
  experiments/reproduce/*.cpp experiments/benchmark/*.cpp)
list(REMOVE_ITEM USV_COLD_SOURCES ${USV_HOT_SOURCES})
list(APPEND USV_COLD_SOURCES ${USV_SETUP_SOURCES})

# Precompiled headers: nlohmann-json (every source includes it through core/params.hpp)
# and Eigen (core/types.hpp) are most of each translation unit's parsing; parsed once per
# target instead of once per source. A GCC precompiled header carries the optimisation level
# it was built with into every unit that uses it, so the hot and the cold part each build
# their own. With ccache, set CCACHE_SLOPPINESS=pch_defines,time_macros so that it caches
# these builds too.
set(USV_PCH_HEADERS <nlohmann/json.hpp> <Eigen/Core> <algorithm> <cmath> <cstdio> <filesystem> <functional>
    <map> <memory> <optional> <stdexcept> <string> <vector>)

add_library(usvbench_cold OBJECT ${USV_COLD_SOURCES})
target_include_directories(usvbench_cold PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(usvbench_cold PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                      NLopt::nlopt OpenMP::OpenMP_CXX)
target_compile_options(usvbench_cold PRIVATE ${USV_WARNINGS} ${USV_COLD_FLAGS})
target_compile_definitions(usvbench_cold PUBLIC USVBENCH_PYTHON="/usr/bin/python3")

add_library(usvbench_core STATIC ${USV_HOT_SOURCES} $<TARGET_OBJECTS:usvbench_cold>)
target_include_directories(usvbench_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(usvbench_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                      NLopt::nlopt OpenMP::OpenMP_CXX)
target_compile_options(usvbench_core PRIVATE ${USV_WARNINGS})
target_compile_definitions(usvbench_core PUBLIC USVBENCH_PYTHON="/usr/bin/python3")
if(USVBENCH_PCH)
  target_precompile_headers(usvbench_core PRIVATE ${USV_PCH_HEADERS})
  target_precompile_headers(usvbench_cold PRIVATE ${USV_PCH_HEADERS})
endif()

# Recorded closed-loop states and the computational claim C10 (benchmarks/bench_states.*,
# bench_claim.*, bench_instructions.*) need no benchmark library: a library of their own,
# which the benchmark family and the tests both link in every configuration. Cold code.
add_library(usvbench_bench_states STATIC benchmarks/bench_states.cpp benchmarks/bench_claim.cpp
            benchmarks/bench_instructions.cpp)
target_link_libraries(usvbench_bench_states PUBLIC usvbench_core)
target_compile_options(usvbench_bench_states PRIVATE ${USV_WARNINGS} ${USV_COLD_FLAGS})
if(USVBENCH_PCH)
  target_precompile_headers(usvbench_bench_states REUSE_FROM usvbench_cold)
endif()

# The command line: library usvbench_cli (cli/entry.cpp: usv::cli::run, dispatch,
# exit codes; one cli/commands_*.cpp per group of subcommands), shared by usvbench
# (cli/main.cpp) and usvbench-mpi, so CLI11's templates are compiled once.
file(GLOB USV_CLI_SOURCES CONFIGURE_DEPENDS cli/*.cpp)
list(REMOVE_ITEM USV_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
add_library(usvbench_cli STATIC ${USV_CLI_SOURCES})
target_link_libraries(usvbench_cli PUBLIC usvbench_core PRIVATE CLI11::CLI11)
target_compile_options(usvbench_cli PRIVATE ${USV_WARNINGS} ${USV_COLD_FLAGS})
if(USVBENCH_PCH)
  target_precompile_headers(usvbench_cli REUSE_FROM usvbench_cold)
endif()
if(USVBENCH_BUILD_BENCHMARKS)
  # `usvbench bench` runs the benchmark family in-process (benchmarks/bench_runner.*).
  target_link_libraries(usvbench_cli PUBLIC usvbench_bench benchmark::benchmark)
  target_compile_definitions(usvbench_cli PRIVATE USVBENCH_HAVE_BENCHMARKS=1)
endif()
target_link_libraries(usvbench_cli PRIVATE ${CMAKE_DL_LIBS})  # --plugin: dlopen (cli/plugins.cpp)
add_executable(usvbench cli/main.cpp)
target_link_libraries(usvbench PRIVATE usvbench_cli)
target_compile_options(usvbench PRIVATE ${USV_WARNINGS})
# A plug-in (cli/plugin_api.hpp) links no copy of the library: its references
# resolve to the executable's symbols, so its types land in the one registry.
set_target_properties(usvbench PROPERTIES ENABLE_EXPORTS ON)

# The plug-in API for a shared object loaded by --plugin: headers and their
# header-only dependencies, no library (usvbench::plugin when installed).
add_library(usvbench_plugin_api INTERFACE)
target_include_directories(usvbench_plugin_api INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(usvbench_plugin_api INTERFACE Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_features(usvbench_plugin_api INTERFACE cxx_std_17)

# usvbench-mpi: the same commands with Monte Carlo and tuning spread over the
# ranks of an MPI job (experiments/exec/mpi/). Built when MPI is found; the plain
# usvbench never links MPI.
option(USVBENCH_MPI "Build usvbench-mpi when MPI is found" ON)
if(USVBENCH_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
endif()
if(MPI_CXX_FOUND)
  add_library(usvbench_mpi STATIC experiments/exec/mpi/mpi_distributor.cpp experiments/exec/mpi/mpi_setup_check.cpp)
  target_link_libraries(usvbench_mpi PUBLIC usvbench_core MPI::MPI_CXX)
  target_compile_options(usvbench_mpi PRIVATE ${USV_WARNINGS})
  add_executable(usvbench-mpi experiments/exec/mpi/mpi_main.cpp)
  target_link_libraries(usvbench-mpi PRIVATE usvbench_cli usvbench_mpi)
  target_compile_options(usvbench-mpi PRIVATE ${USV_WARNINGS})
  set_target_properties(usvbench-mpi PROPERTIES ENABLE_EXPORTS ON)  # --plugin on every rank
elseif(USVBENCH_MPI)
  message(STATUS "MPI not found: usvbench-mpi is not built (apt-get install -y libopenmpi-dev openmpi-bin)")
endif()

if(USVBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(USVBENCH_PCH)
    # The tests' own header, with GoogleTest's (1.4 s of each of the 90 test sources); it is
    # also the one that fits an executable's -fPIE when the libraries are -fPIC (Python module).
    target_precompile_headers(usvbench_tests PRIVATE ${USV_PCH_HEADERS} <gtest/gtest.h>)
  endif()
endif()
if(USVBENCH_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(USVBENCH_FUZZ)
  add_subdirectory(fuzz)
endif()
if(USVBENCH_PYTHON)
  add_subdirectory(python)
endif()

# Unity build of the cold folders: each of their sources instantiates the same
# nlohmann-json (and, in cli/, CLI11) templates, so one translation unit per
# folder compiles them once (docs/performance.md, "Set-up and build time"). The
# hot path (plants, controllers, observers, integrators, experiments/sim) keeps
# one unit per source, so its code generation does not depend on this option.
if(USVBENCH_UNITY)
  include(cmake/unity.cmake)
endif()

# Install rules, the exported CMake package and the Debian packages.
include(cmake/install.cmake)
