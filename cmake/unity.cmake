# USVBENCH_UNITY: one translation unit per cold folder (UNITY_BUILD_MODE GROUP).
# A folder joins when no two of its sources define the same name in an
# anonymous namespace (a unity unit would see both).
set(USV_UNITY_FOLDERS core experiments/io experiments/exec experiments/run experiments/sweep
    experiments/montecarlo experiments/tune experiments/reproduce experiments/compare cli)
foreach(dir ${USV_UNITY_FOLDERS})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  list(REMOVE_ITEM srcs ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
  string(MAKE_C_IDENTIFIER "${dir}" group)
  set_source_files_properties(${srcs} PROPERTIES UNITY_GROUP ${group})
endforeach()
set_target_properties(usvbench_core usvbench_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
