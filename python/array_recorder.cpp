#include "python/array_recorder.hpp"

#include <stdexcept>

#include "core/interrupt.hpp"
#include "experiments/run/recorder.hpp"

namespace usv::python {

ArrayRecorder::ArrayRecorder(const std::vector<std::string>& extra_names) : n_extra_(extra_names.size()) {
  if (n_extra_ > static_cast<std::size_t>(ControlDiagnostics::kMaxExtra))
    throw std::invalid_argument("ArrayRecorder: more extra columns than ControlDiagnostics::kMaxExtra");
  const std::string header = CsvRecorder::header(extra_names);
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = header.find(',', start);
    names_.push_back(header.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (names_.size() != CsvRecorder::kFixedColumns + n_extra_)
    throw std::logic_error("ArrayRecorder: the header's columns and CsvRecorder::row_values disagree");
  columns_.resize(names_.size());
}

void ArrayRecorder::on_sample(const Sample& s) {
  throw_if_interrupted();
  double vals[CsvRecorder::kFixedColumns + ControlDiagnostics::kMaxExtra];
  CsvRecorder::row_values(s, n_extra_, vals);
  for (std::size_t i = 0; i < columns_.size(); ++i) columns_[i].push_back(vals[i]);
}

}  // namespace usv::python
