// Trajectory recorder: writes output samples as CSV, one column per harness
// quantity and per diagnostic channel the controller declares
// (Controller::diagnostic_channels), in the layout of core/trajectory_columns.hpp.
// Numbers use the shortest round-trip representation.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "core/sample.hpp"
#include "core/trajectory_columns.hpp"

namespace usv {

// The columns of one run's trajectory, for its controller's channels.
class TrajectoryColumns {
 public:
  static constexpr int kMaxColumns = kHarnessColumns + ControlDiagnostics::kMaxChannels;
  // std::invalid_argument for more than ControlDiagnostics::kMaxChannels channels
  // (build_scenario has rejected that, and duplicates, before).
  explicit TrajectoryColumns(const std::vector<std::string>& channels);
  const std::vector<std::string>& names() const { return names_; }
  std::string header() const;  // the names, comma-separated
  std::size_t size() const { return names_.size(); }
  // The values of one row, size() of them into out, in the order of names().
  void row(const Sample& s, double* out) const;

 private:
  std::vector<std::string> names_;
  std::vector<int> source_;  // >= 0: harness quantity; < 0: channel -1 - source
};

class CsvRecorder final : public SampleSink {
 public:
  // Every write is checked: IoError (core/io.hpp) with the system's reason.
  // on_sample throws Interrupted (core/interrupt.hpp) once SIGINT/SIGTERM arrived.
  explicit CsvRecorder(const std::string& path, const std::vector<std::string>& channels = {});
  ~CsvRecorder() override;
  CsvRecorder(const CsvRecorder&) = delete;
  CsvRecorder& operator=(const CsvRecorder&) = delete;
  void on_sample(const Sample& s) override;
  void close();  // flush, fsync, close: checked

 private:
  std::FILE* f_ = nullptr;
  std::string path_;
  std::string line_;
  TrajectoryColumns columns_;
};

}  // namespace usv
