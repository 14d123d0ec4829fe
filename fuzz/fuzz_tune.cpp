// libFuzzer harness: bytes as a tune file; see fuzz/entry_points.hpp for the contract.
#include <cstdio>
#include <cstdlib>

#include "fuzz/entry_points.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string problem = usv::fuzz::check_tune_bytes(data, size);
  if (!problem.empty()) {
    std::fprintf(stderr, "fuzz_tune: %s\n", problem.c_str());
    std::abort();
  }
  return 0;
}
