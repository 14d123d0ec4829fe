# USVBENCH_UNITY: one translation unit per folder (UNITY_BUILD_MODE GROUP).
# A folder joins when no two of its sources define the same name in an
# anonymous namespace or as a static function (a unity unit would see both).
# The hot path (plants, references, disturbances, controllers, observers,
# integrators, experiments/sim) keeps one unit per source: in one unit per folder
# GCC inlines differently (measured: binn_ntsm + neso 1311 instructions per
# derivative against 1177, ntsm.exact 2300 against 1467).
set(USV_UNITY_FOLDERS core analysis experiments/io experiments/exec experiments/run experiments/sweep
    experiments/montecarlo experiments/tune experiments/reproduce
    experiments/benchmark cli benchmarks)
foreach(dir ${USV_UNITY_FOLDERS})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  list(REMOVE_ITEM srcs ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
  string(MAKE_C_IDENTIFIER "${dir}" group)
  set_source_files_properties(${srcs} PROPERTIES UNITY_GROUP ${group})
endforeach()
# Source properties are per directory: usvbench_bench is defined in benchmarks/.
if(TARGET usvbench_bench)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/*.cpp)
  set_source_files_properties(${srcs} DIRECTORY benchmarks PROPERTIES UNITY_GROUP benchmarks)
endif()
set_target_properties(usvbench_core usvbench_cli usvbench_bench_states PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
if(TARGET usvbench_bench)
  set_target_properties(usvbench_bench PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
endif()
