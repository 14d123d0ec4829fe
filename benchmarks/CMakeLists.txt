# The benchmark family lives in one library shared by usvbench_benchmarks and
# `usvbench bench` (cli/commands_bench.cpp).

# Build facts for the benchmark context, fixed at configure time.
set(USV_GIT_COMMIT "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse HEAD
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE USV_GIT_OUT OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE USV_GIT_RC ERROR_QUIET)
  if(USV_GIT_RC EQUAL 0 AND USV_GIT_OUT)
    set(USV_GIT_COMMIT "${USV_GIT_OUT}")
  endif()
endif()
set(USV_BENCH_BUILD_TYPE "${CMAKE_BUILD_TYPE}")
string(TOUPPER "${CMAKE_BUILD_TYPE}" USV_BT_UPPER)
# The flags every source is compiled with (the hot code's, then the cold code's USVBENCH_COLD_OPT): the cache's and the top level's add_compile_options
# (-fno-math-errno, the sanitizers when on).
get_property(USV_DIR_COMPILE_OPTIONS DIRECTORY PROPERTY COMPILE_OPTIONS)
string(JOIN " " USV_DIR_COMPILE_OPTIONS ${USV_DIR_COMPILE_OPTIONS})
string(STRIP "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${USV_BT_UPPER}} ${USV_DIR_COMPILE_OPTIONS}" USV_BENCH_CXX_FLAGS)
if(USV_COLD_OPT_LIST AND NOT USV_BT_UPPER STREQUAL "DEBUG")
  string(JOIN " " USV_COLD_OPT_TEXT ${USV_COLD_OPT_LIST})
  string(APPEND USV_BENCH_CXX_FLAGS "; cold code: ${USV_COLD_OPT_TEXT}")
endif()
string(REPLACE "\"" "\\\"" USV_BENCH_CXX_FLAGS "${USV_BENCH_CXX_FLAGS}")
configure_file(bench_build_info.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/bench_build_info.hpp @ONLY)

# bench_suite.cpp holds the timed loops (the library's hot flags); running, filtering and
# timing the family and the Monte Carlo benchmark are cold code (USV_COLD_FLAGS).
add_library(usvbench_bench_cold OBJECT bench_runner.cpp bench_filter.cpp bench_timing.cpp montecarlo_benchmark.cpp)
target_include_directories(usvbench_bench_cold PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(usvbench_bench_cold PUBLIC usvbench_bench_states benchmark::benchmark)
target_compile_options(usvbench_bench_cold PRIVATE ${USV_WARNINGS} ${USV_COLD_FLAGS})
add_library(usvbench_bench STATIC bench_suite.cpp $<TARGET_OBJECTS:usvbench_bench_cold>)
target_include_directories(usvbench_bench PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(usvbench_bench PUBLIC usvbench_bench_states benchmark::benchmark)
target_compile_options(usvbench_bench PRIVATE ${USV_WARNINGS})
if(USVBENCH_PCH)
  target_precompile_headers(usvbench_bench_cold REUSE_FROM usvbench_cold)
  target_precompile_headers(usvbench_bench REUSE_FROM usvbench_core)
endif()

add_executable(usvbench_benchmarks benchmarks_main.cpp closed_loop_benchmark.cpp tune_benchmark.cpp)
target_link_libraries(usvbench_benchmarks PRIVATE usvbench_bench benchmark::benchmark)
target_compile_options(usvbench_benchmarks PRIVATE ${USV_WARNINGS})
