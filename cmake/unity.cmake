# USVBENCH_UNITY: one translation unit per folder (UNITY_BUILD_MODE GROUP).
# A folder joins when no two of its sources define the same name in an
# anonymous namespace or as a static function (a unity unit would see both).
# The hot path (plants, references, disturbances, controllers, observers,
# integrators, experiments/sim) keeps one unit per source: in one unit per folder
# GCC inlines differently (measured: binn_ntsm + neso 1311 instructions per
# derivative against 1177, ntsm.exact 2300 against 1467).
# usv_unity_group(NAME FOLDER...): the cold sources of these folders in one unit.
function(usv_unity_group name)
  foreach(dir ${ARGN})
    file(GLOB srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${dir}/*.cpp)
    list(REMOVE_ITEM srcs ${PROJECT_SOURCE_DIR}/cli/main.cpp)
    set_source_files_properties(${srcs} DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTIES UNITY_GROUP ${name})
  endforeach()
endfunction()
usv_unity_group(base core experiments/io experiments/exec experiments/run experiments/sweep)
usv_unity_group(studies experiments/montecarlo experiments/reproduce)
usv_unity_group(tune experiments/tune)
usv_unity_group(benchmark experiments/benchmark)
usv_unity_group(analysis analysis)
usv_unity_group(cli cli)
# The set-up sources of the hot folders (CMakeLists.txt, USV_SETUP_SOURCES): one unit.
set_source_files_properties(${USV_SETUP_SOURCES} PROPERTIES UNITY_GROUP base)
# Source properties are per directory: usvbench_bench is defined in benchmarks/.
if(TARGET usvbench_bench)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/*.cpp)
  set_source_files_properties(${srcs} DIRECTORY benchmarks PROPERTIES UNITY_GROUP benchmarks)
endif()
set_target_properties(usvbench_cold usvbench_cli usvbench_bench_states PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
if(TARGET usvbench_bench_cold)
  set_target_properties(usvbench_bench_cold PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
endif()
# The test sources, eight to a unit: each unit loads the tests' precompiled header and
# instantiates GoogleTest's and nlohmann-json's templates once for its eight.
if(TARGET usvbench_tests)
  set_target_properties(usvbench_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE BATCH UNITY_BUILD_BATCH_SIZE 8)
endif()
