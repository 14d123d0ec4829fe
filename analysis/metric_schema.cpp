#include "analysis/metric_schema.hpp"

namespace usv {

const std::array<MetricDef, kMetricCount>& metric_schema() {
  static const std::array<MetricDef, kMetricCount> table = {{
#define USV_METRIC_ROW(name, unit, better, missing, summary, det, meaning) \
  {Metric::name, #name, unit, Better::better, Missing::missing, summary, det, meaning},
      USV_METRICS(USV_METRIC_ROW)
#undef USV_METRIC_ROW
  }};
  return table;
}

std::optional<Metric> metric_from_name(const std::string& name) {
  for (const auto& d : metric_schema())
    if (name == d.name) return d.id;
  return std::nullopt;
}

std::string metric_names_joined() {
  std::string s;
  for (const auto& d : metric_schema()) s += (s.empty() ? "" : ", ") + std::string(d.name);
  return s;
}

}  // namespace usv
