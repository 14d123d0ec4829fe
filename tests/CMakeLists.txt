include(GoogleTest)
file(GLOB USV_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# The fuzzing entry points: fuzz_regressions_test.cpp replays fuzz/regressions/ through them.
add_executable(usvbench_tests ${USV_TEST_SOURCES} ${PROJECT_SOURCE_DIR}/fuzz/entry_points.cpp)
target_link_libraries(usvbench_tests PRIVATE usvbench_core GTest::gtest_main)
target_compile_options(usvbench_tests PRIVATE ${USV_WARNINGS})
target_compile_definitions(usvbench_tests PRIVATE USVBENCH_BINARY="$<TARGET_FILE:usvbench>")
add_dependencies(usvbench_tests usvbench)
gtest_discover_tests(usvbench_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
