// Trajectory recorder: writes output samples as CSV (docs/mathematics.md
// section 10 columns first, then the fixed extras of header(), then one column
// per extra diagnostic the controller names, Controller::extra_diagnostic_names()).
// Numbers use the shortest round-trip representation.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "core/sample.hpp"

namespace usv {

class CsvRecorder final : public SampleSink {
 public:
  // Every write is checked: IoError (core/io.hpp) with the system's reason.
  // on_sample throws Interrupted (core/interrupt.hpp) once SIGINT/SIGTERM arrived.
  // At most ControlDiagnostics::kMaxExtra extra names (std::invalid_argument otherwise).
  explicit CsvRecorder(const std::string& path, std::vector<std::string> extra_names = {});
  ~CsvRecorder() override;
  CsvRecorder(const CsvRecorder&) = delete;
  CsvRecorder& operator=(const CsvRecorder&) = delete;
  void on_sample(const Sample& s) override;
  void close();  // flush, fsync, close: checked
  static const char* header();  // the columns every trajectory has
  static std::string header(const std::vector<std::string>& extra_names);
  // The values of one row, in the order of header(extra_names): kFixedColumns
  // and then n_extra (<= ControlDiagnostics::kMaxExtra) into out.
  static constexpr std::size_t kFixedColumns = 33;
  static void row_values(const Sample& s, std::size_t n_extra, double* out);

 private:
  std::FILE* f_ = nullptr;
  std::string path_;
  std::string line_;
  std::size_t n_extra_ = 0;
};

}  // namespace usv
