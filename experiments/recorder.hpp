// Trajectory recorder: writes output samples as CSV (SPEC section 10 columns
// first, then extras). Numbers use the shortest round-trip representation.
#pragma once

#include <cstdio>
#include <string>

#include "core/sample.hpp"

namespace usv {

class CsvRecorder final : public SampleSink {
 public:
  explicit CsvRecorder(const std::string& path);  // throws std::runtime_error
  ~CsvRecorder() override;
  CsvRecorder(const CsvRecorder&) = delete;
  CsvRecorder& operator=(const CsvRecorder&) = delete;
  void on_sample(const Sample& s) override;
  void close();
  static const char* header();

 private:
  std::FILE* f_ = nullptr;
  std::string path_;
  std::string line_;
};

}  // namespace usv
