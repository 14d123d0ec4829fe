// The trajectory in memory: one column of doubles per trajectory.csv column,
// the names and the values of experiments/run/recorder.hpp (TrajectoryColumns),
// so usvbench.simulate's .trajectory holds what the
// CLI writes, as numbers instead of text.
#pragma once

#include <string>
#include <vector>

#include "core/sample.hpp"
#include "experiments/run/recorder.hpp"

namespace usv::python {

class ArrayRecorder final : public SampleSink {
 public:
  explicit ArrayRecorder(const std::vector<std::string>& channels);  // Controller::diagnostic_channels
  // Throws Interrupted once SIGINT/SIGTERM arrived, as the CSV recorder does.
  void on_sample(const Sample& s) override;
  const std::vector<std::string>& names() const { return layout_.names(); }
  const std::vector<std::vector<double>>& columns() const { return columns_; }

 private:
  TrajectoryColumns layout_;
  std::vector<std::vector<double>> columns_;
};

}  // namespace usv::python
