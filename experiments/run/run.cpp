#include "experiments/run/run.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <sys/statvfs.h>

#include "experiments/io/output_dir.hpp"
#include "experiments/io/progress.hpp"
#include "experiments/run/recorder.hpp"

namespace usv {

namespace {
MetricsAccumulator make_metrics(const Scenario& s) {
  return MetricsAccumulator(s.metrics.settling_band, (1.0 - s.metrics.steady_fraction) * s.sim.t_final,
                            s.metrics.velocity_band, channel_use(*s.controller).ue >= 0);
}
std::string gigabytes(double b) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g GB", b / 1e9);
  return buf;
}
}  // namespace

double free_bytes(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path p = fs::absolute(dir, ec);
  while (!p.empty() && !fs::exists(p, ec)) {
    if (p == p.parent_path()) break;
    p = p.parent_path();
  }
  struct statvfs v {};
  if (::statvfs(p.c_str(), &v) != 0) return -1;
  return static_cast<double>(v.f_bavail) * static_cast<double>(v.f_frsize);
}

double estimated_trajectory_rows(const SimulationParams& sim) {
  return std::floor(sim.t_final / sim.output_interval + 1e-6) + 1;  // t = 0, then every output_interval
}

void check_output_size(const Scenario& s, const std::string& out_dir) {
  const double rows = estimated_trajectory_rows(s.sim);
  const double bytes = rows * kTrajectoryBytesPerRow;
  const std::string what = "about " + format_number(std::round(rows)) + " rows, " + gigabytes(bytes) +
                           " (t_final " + format_number(s.sim.t_final) + " s / output_interval " +
                           format_number(s.sim.output_interval) + " s)";
  if (bytes > kMaxTrajectoryBytes)
    throw InputError("simulation.output_interval: trajectory.csv would hold " + what + ", beyond the " +
                     gigabytes(kMaxTrajectoryBytes) +
                     " ceiling; raise simulation.output_interval, shorten simulation.t_final, or pass --force");
  const double avail = free_bytes(out_dir);
  if (avail >= 0 && bytes > avail)
    throw InputError("simulation.output_interval: trajectory.csv would hold " + what + ", but only " +
                     gigabytes(avail) + " are free for " + out_dir +
                     "; raise simulation.output_interval, free space, or pass --force");
}

RunOutcome run_to_dir(const json& scenario_json, const std::string& out_dir, const RunOptions& opt) {
  const Scenario s = build_scenario(scenario_json);
  RunOutcome r;
  r.resolved_scenario = s.resolved();
  if (opt.write_trajectory && !opt.force) check_output_size(s, out_dir);
  OutputDir out(out_dir);
  MetricsAccumulator metrics = make_metrics(s);
  ProgressBar bar(opt.progress_label, opt.progress);
  ProgressFn progress;
  if (opt.progress) progress = [&bar](double t, double tf) { bar.update(t, tf); };
  if (opt.write_trajectory) {
    CsvRecorder rec(out.staged("trajectory.csv"), s.controller->diagnostic_channels());
    SinkFanout both({&rec, &metrics});
    r.status = run_simulation(s, both, progress);
    rec.close();
  } else {
    r.status = run_simulation(s, metrics, progress);
  }
  bar.finish();
  r.metrics = metrics.result(r.status);
  r.metrics_json = metrics_json(r.metrics, r.status, s.metrics.settling_band, s.metrics.velocity_band);
  out.write_json("metrics.json", r.metrics_json);
  out.write_json("scenario.json", r.resolved_scenario);
  out.commit();
  return r;
}

RunOutcome run_in_memory(const Scenario& s, SampleSink* also) {
  RunOutcome r;
  MetricsAccumulator metrics = make_metrics(s);
  if (also) {
    SinkFanout both({also, &metrics});
    r.status = run_simulation(s, both);
  } else {
    r.status = run_simulation(s, metrics);
  }
  r.metrics = metrics.result(r.status);
  r.metrics_json = metrics_json(r.metrics, r.status, s.metrics.settling_band, s.metrics.velocity_band);
  r.resolved_scenario = s.resolved();
  return r;
}

}  // namespace usv
