# libFuzzer harnesses (configured by the top-level CMakeLists.txt with
# -DUSVBENCH_FUZZ=ON and CXX=clang++-14; scripts/fuzz.sh does both).
foreach(h scenario sweep tune override)
  add_executable(fuzz_${h} fuzz_${h}.cpp entry_points.cpp)
  target_link_libraries(fuzz_${h} PRIVATE usvbench_core)
  target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
endforeach()
