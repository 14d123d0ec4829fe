// Helpers shared by hardening_test.cpp and hardening_outputs_test.cpp.
#pragma once

#include <unistd.h>

#include <exception>
#include <filesystem>
#include <functional>
#include <string>

#include "core/params.hpp"

namespace usv::test {

inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("NOT AN InputError: ") + e.what();
  }
  return "NO ERROR";
}

inline std::filesystem::path fresh(const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / ("usvbench_hard_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace usv::test
