// The trajectory in memory: one column of doubles per trajectory.csv column,
// the names and the values of experiments/run/recorder.hpp (CsvRecorder::header,
// CsvRecorder::row_values), so usvbench.simulate's .trajectory holds what the
// CLI writes, as numbers instead of text.
#pragma once

#include <string>
#include <vector>

#include "core/sample.hpp"

namespace usv::python {

class ArrayRecorder final : public SampleSink {
 public:
  explicit ArrayRecorder(const std::vector<std::string>& extra_names);
  // Throws Interrupted once SIGINT/SIGTERM arrived, as the CSV recorder does.
  void on_sample(const Sample& s) override;
  const std::vector<std::string>& names() const { return names_; }
  const std::vector<std::vector<double>>& columns() const { return columns_; }

 private:
  std::vector<std::string> names_;
  std::vector<std::vector<double>> columns_;
  std::size_t n_extra_;
};

}  // namespace usv::python
