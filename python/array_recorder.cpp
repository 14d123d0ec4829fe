#include "python/array_recorder.hpp"

#include "core/interrupt.hpp"

namespace usv::python {

ArrayRecorder::ArrayRecorder(const std::vector<std::string>& channels)
    : layout_(channels), columns_(layout_.size()) {}

void ArrayRecorder::on_sample(const Sample& s) {
  throw_if_interrupted();
  double vals[TrajectoryColumns::kMaxColumns];
  layout_.row(s, vals);
  for (std::size_t i = 0; i < columns_.size(); ++i) columns_[i].push_back(vals[i]);
}

}  // namespace usv::python
