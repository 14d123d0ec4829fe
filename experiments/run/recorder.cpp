#include "experiments/run/recorder.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "core/interrupt.hpp"
#include "core/io.hpp"

namespace usv {

TrajectoryColumns::TrajectoryColumns(const std::vector<std::string>& channels) {
  if (channels.size() > static_cast<std::size_t>(ControlDiagnostics::kMaxChannels))
    throw std::invalid_argument("TrajectoryColumns: more channels than ControlDiagnostics::kMaxChannels");
  std::vector<bool> placed(channels.size(), false);
  int harness = 0;
  for (const auto& c : kTrajectoryColumns) {
    if (!c.channel_slot) {
      names_.emplace_back(c.name);
      source_.push_back(harness++);
      continue;
    }
    const auto it = std::find(channels.begin(), channels.end(), c.name);
    if (it == channels.end()) continue;  // a slot the controller does not declare
    const auto i = static_cast<std::size_t>(it - channels.begin());
    placed[i] = true;
    names_.push_back(*it);
    source_.push_back(-1 - static_cast<int>(i));
  }
  for (std::size_t i = 0; i < channels.size(); ++i) {
    if (placed[i]) continue;
    names_.push_back(channels[i]);
    source_.push_back(-1 - static_cast<int>(i));
  }
}

std::string TrajectoryColumns::header() const {
  std::string h;
  for (const auto& n : names_) h += (h.empty() ? "" : ",") + n;
  return h;
}

void TrajectoryColumns::row(const Sample& s, double* out) const {
  const double xe = s.x.eta[0] - s.ref.xd, ye = s.x.eta[1] - s.ref.yd;
  const double nan = std::nan("");
  const bool est = s.has_state_estimate;
  // The harness quantities, in the order of the non-slot entries of kTrajectoryColumns.
  const double h[kHarnessColumns] = {s.t, s.x.eta[0], s.x.eta[1], s.x.eta[2], s.x.nu[0], s.x.nu[1], s.x.nu[2],
                                     s.ref.xd, s.ref.yd, s.tau[0], s.tau[2], s.tau_d[0], s.tau_d[1], s.tau_d[2],
                                     s.tau_d_hat[0], s.tau_d_hat[1], s.tau_d_hat[2], std::sqrt(xe * xe + ye * ye),
                                     s.tau_cmd[0], s.tau_cmd[2], est ? s.eta_hat[0] : nan, est ? s.eta_hat[1] : nan,
                                     est ? s.eta_hat[2] : nan, est ? s.nu_hat[0] : nan, est ? s.nu_hat[1] : nan,
                                     est ? s.nu_hat[2] : nan};
  for (std::size_t k = 0; k < source_.size(); ++k) {
    const int src = source_[k];
    out[k] = src >= 0 ? h[src] : s.diag[-1 - src];
  }
}

CsvRecorder::CsvRecorder(const std::string& path, const std::vector<std::string>& channels)
    : path_(path), columns_(channels) {
  f_ = open_for_writing(path);
  line_.reserve(1024);
  line_ = columns_.header();
  line_ += '\n';
  try {
    write_all(f_, line_, path_);
  } catch (...) {
    std::fclose(f_);
    f_ = nullptr;
    throw;
  }
}

CsvRecorder::~CsvRecorder() {
  if (f_) std::fclose(f_);
}

void CsvRecorder::close() { close_file(f_, path_, true); }

namespace {
void put(std::string& out, double v) {
  if (!out.empty()) out += ',';
  if (std::isnan(v)) {
    out += "nan";
    return;
  }
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}
}  // namespace

void CsvRecorder::on_sample(const Sample& s) {
  // The run loop calls every sink at each output sample: stop here on SIGINT/SIGTERM.
  throw_if_interrupted();
  line_.clear();
  double vals[TrajectoryColumns::kMaxColumns];
  columns_.row(s, vals);
  for (std::size_t i = 0; i < columns_.size(); ++i) put(line_, vals[i]);
  line_ += '\n';
  write_all(f_, line_, path_);
}

}  // namespace usv
