// The objective of `usvbench tune` (docs/tuning.md, "What an evaluation is"):
// per-draw scores from the metrics, the normalisers fixed at the start, and
// the metric means of the summary.
#include <algorithm>
#include <cmath>

#include "experiments/tune/internal.hpp"

namespace usv {

Score score_metrics(const TuneSpec& s, const std::vector<double>& norm, const std::vector<RunMetrics>& m,
                    const std::vector<double>& t_final) {
  Score sc;
  sc.terms.assign(s.terms.size(), 0.0);
  sc.constraints.assign(s.constraints.size(), 0.0);
  double total = 0;
  for (std::size_t d = 0; d < m.size(); ++d) {
    const RunMetrics& r = m[d];
    if (r.diverged) {
      const double te = r[Metric::t_end];
      const double unfinished = std::isnan(te) ? 1.0 : std::clamp((t_final[d] - te) / t_final[d], 0.0, 1.0);
      const double pen = s.divergence_penalty * (1.0 + unfinished);
      sc.divergence += pen;
      total += pen;
      ++sc.diverged;
      continue;
    }
    double draw = 0;
    for (std::size_t i = 0; i < s.terms.size(); ++i) {
      const ObjectiveTerm& t = s.terms[i];
      const double v = r[t.metric];
      const double c = std::isnan(v) ? t.weight * s.censored_score : t.weight * v / norm[i];
      sc.terms[i] += c;
      draw += c;
    }
    for (std::size_t i = 0; i < s.constraints.size(); ++i) {
      const MetricConstraint& c = s.constraints[i];
      const double v = r[c.metric];
      double pen = 0;
      if (std::isnan(v)) {
        pen = c.weight * s.censored_score;
      } else if (v > c.max) {
        const double viol = (v - c.max) / (c.max != 0 ? std::fabs(c.max) : 1.0);
        pen = c.weight * viol * viol;
      }
      sc.constraints[i] += pen;
      draw += pen;
    }
    // A finished draw never scores worse than P: a diverged one (>= P) is never preferred.
    total += std::min(draw, s.divergence_penalty);
  }
  const double n = static_cast<double>(m.size());
  for (auto& v : sc.terms) v /= n;
  for (auto& v : sc.constraints) v /= n;
  sc.divergence /= n;
  sc.objective = total / n;
  return sc;
}

namespace tune_detail {

std::vector<Normaliser> normalisers_from(const TuneSpec& s, const std::vector<RunMetrics>& start) {
  std::vector<Normaliser> n;
  for (const auto& t : s.terms) {
    Normaliser z;
    if (t.scale) {
      z = {*t.scale, "scale"};
    } else {
      double sum = 0;
      int cnt = 0;
      for (const auto& m : start)
        if (!m.diverged && m.has(t.metric)) {
          sum += m[t.metric];
          ++cnt;
        }
      const double mean = cnt ? sum / cnt : 0.0;
      z = (cnt && std::isfinite(mean) && mean > 0) ? Normaliser{mean, "start"} : Normaliser{1.0, "fallback"};
    }
    n.push_back(z);
  }
  return n;
}

std::vector<double> values(const std::vector<Normaliser>& n) {
  std::vector<double> v;
  for (const auto& z : n) v.push_back(z.value);
  return v;
}

std::vector<double> t_finals(const std::vector<TuneDraw>& d) {
  std::vector<double> t;
  for (const auto& e : d) t.push_back(json_at(e.scenario, "simulation.t_final")->get<double>());
  return t;
}

json metric_means(const std::vector<RunMetrics>& m) {
  json j = json::object();
  for (const auto& def : metric_schema()) {
    if (!def.deterministic) continue;
    double sum = 0;
    int cnt = 0;
    for (const auto& r : m)
      if (!r.diverged && r.has(def.id)) {
        sum += r[def.id];
        ++cnt;
      }
    j[def.name] = cnt ? json(sum / cnt) : json(nullptr);
  }
  int div = 0;
  for (const auto& r : m) div += r.diverged ? 1 : 0;
  j["diverged_draws"] = div;
  return j;
}

}  // namespace tune_detail
}  // namespace usv
