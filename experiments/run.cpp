#include "experiments/run.hpp"

#include "experiments/output_dir.hpp"
#include "experiments/progress.hpp"
#include "experiments/recorder.hpp"

namespace usv {

namespace {
MetricsAccumulator make_metrics(const Scenario& s) {
  return MetricsAccumulator(s.metrics.settling_band, (1.0 - s.metrics.steady_fraction) * s.sim.t_final,
                            s.metrics.velocity_band);
}
}  // namespace

RunOutcome run_to_dir(const json& scenario_json, const std::string& out_dir, const RunOptions& opt) {
  const Scenario s = build_scenario(scenario_json);
  RunOutcome r;
  r.resolved_scenario = s.resolved();
  OutputDir out(out_dir);
  MetricsAccumulator metrics = make_metrics(s);
  ProgressBar bar(opt.progress_label, opt.progress);
  ProgressFn progress;
  if (opt.progress) progress = [&bar](double t, double tf) { bar.update(t, tf); };
  if (opt.write_trajectory) {
    CsvRecorder rec(out.staged("trajectory.csv"), s.controller->extra_diagnostic_names());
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

RunOutcome run_in_memory(const Scenario& s) {
  RunOutcome r;
  MetricsAccumulator metrics = make_metrics(s);
  r.status = run_simulation(s, metrics);
  r.metrics = metrics.result(r.status);
  r.metrics_json = metrics_json(r.metrics, r.status, s.metrics.settling_band, s.metrics.velocity_band);
  r.resolved_scenario = s.resolved();
  return r;
}

}  // namespace usv
