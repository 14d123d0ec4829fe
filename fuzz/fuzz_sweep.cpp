// libFuzzer harness: bytes as a sweep input; see fuzz/entry_points.hpp for the contract.
#include <cstdio>
#include <cstdlib>

#include "fuzz/entry_points.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string problem = usv::fuzz::check_sweep_bytes(data, size);
  if (!problem.empty()) {
    std::fprintf(stderr, "fuzz_sweep: %s\n", problem.c_str());
    std::abort();
  }
  return 0;
}
