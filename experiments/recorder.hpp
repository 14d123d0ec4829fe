// Trajectory recorder: writes output samples as CSV (SPEC section 10 columns
// first, then extras). Numbers use the shortest round-trip representation.
#pragma once

#include <cstdio>
#include <string>

#include "experiments/simulation.hpp"

namespace usv {

class CsvRecorder final : public SampleSink {
 public:
  // Every write is checked: IoError (core/io.hpp) with the system's reason.
  // on_sample throws Interrupted (core/interrupt.hpp) once SIGINT/SIGTERM arrived.
  explicit CsvRecorder(const std::string& path);
  ~CsvRecorder() override;
  CsvRecorder(const CsvRecorder&) = delete;
  CsvRecorder& operator=(const CsvRecorder&) = delete;
  void on_sample(const Sample& s) override;
  void close();  // flush, fsync, close: checked
  static const char* header();

 private:
  std::FILE* f_ = nullptr;
  std::string path_;
  std::string line_;
};

}  // namespace usv
