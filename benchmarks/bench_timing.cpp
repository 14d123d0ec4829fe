// The timing tables of `usvbench bench` (bench_runner.hpp): timing_rows from
// Google Benchmark's JSON, timing.csv and timing.md. Running the family and
// writing the files: bench_runner.cpp.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/report.hpp"
#include "benchmarks/bench_runner.hpp"

namespace usv::bench {

namespace {

double to_ns(double v, const std::string& unit) {
  if (unit == "us") return v * 1e3;
  if (unit == "ms") return v * 1e6;
  if (unit == "s") return v * 1e9;
  return v;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Readable ns: integers from 100 ns, 3 significant digits below.
std::string ns(double v) {
  if (!std::isfinite(v)) return "—";
  char b[64];
  if (v >= 100) std::snprintf(b, sizeof b, "%.0f", v);
  else std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

std::string pct(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.2g %%", v);
  return b;
}

double number(const json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : 0.0;
}

std::string ms(double v_ns) {
  char b[64];
  std::snprintf(b, sizeof b, "%.1f", v_ns / 1e6);
  return b;
}

}  // namespace

std::vector<TimingRow> timing_rows(const json& bench_json, const std::vector<BenchInfo>& infos) {
  std::map<std::string, BenchInfo> by_name;
  for (const auto& i : infos) by_name[i.name] = i;
  std::vector<std::string> order;
  std::map<std::string, std::vector<double>> times;
  std::map<std::string, std::map<std::string, std::vector<double>>> counter_values;
  static const std::vector<std::string> standard = {
      "name", "family_index", "per_family_instance_index", "run_name", "run_type", "repetitions",
      "repetition_index", "threads", "iterations", "real_time", "cpu_time", "time_unit",
      "aggregate_name", "aggregate_unit", "error_occurred", "error_message", "label"};
  for (const json& b : bench_json.value("benchmarks", json::array())) {
    if (b.value("run_type", "iteration") != "iteration" || b.value("error_occurred", false)) continue;
    std::string name = b.value("run_name", b.value("name", ""));
    // Google Benchmark appends /<arg>/iterations:<n>/real_time to some names: map back to the registered one.
    if (!by_name.count(name))
      for (const auto& [n, i] : by_name)
        if (name.rfind(n + "/", 0) == 0) name = n;
    if (!times.count(name)) order.push_back(name);
    const auto it = by_name.find(name);
    const bool real = it != by_name.end() && it->second.real_time;
    times[name].push_back(to_ns(number(b, real ? "real_time" : "cpu_time"), b.value("time_unit", "ns")));
    for (const auto& [k, v] : b.items())
      if (std::find(standard.begin(), standard.end(), k) == standard.end() && v.is_number())
        counter_values[name][k].push_back(v.get<double>());
  }
  std::vector<TimingRow> rows;
  for (const auto& name : order) {
    TimingRow r;
    const auto it = by_name.find(name);
    r.info = it != by_name.end() ? it->second : BenchInfo{name, "-", "-", "-", "other"};
    const auto& v = times[name];
    r.median_ns = median(v);
    r.min_ns = *std::min_element(v.begin(), v.end());
    r.max_ns = *std::max_element(v.begin(), v.end());
    r.repetitions = static_cast<int>(v.size());
    for (const auto& [k, vals] : counter_values[name]) r.counters[k] = median(vals);
    rows.push_back(r);
  }
  return rows;
}

std::string timing_csv(const std::vector<TimingRow>& rows) {
  std::ostringstream o;
  o << "benchmark,controller,derivatives,observer,kind,median_ns,min_ns,max_ns,repetitions,time\n";
  char b[64];
  auto num = [&](double v) {
    std::snprintf(b, sizeof b, "%.6g", v);
    return std::string(b);
  };
  for (const auto& r : rows)
    o << r.info.name << "," << r.info.controller << "," << r.info.derivatives << "," << r.info.observer << ","
      << r.info.kind << "," << num(r.median_ns) << "," << num(r.min_ns) << "," << num(r.max_ns) << ","
      << r.repetitions << "," << (r.info.real_time ? "real" : "cpu") << "\n";
  return o.str();
}

std::string timing_md(const std::vector<TimingRow>& rows, const json& context) {
  Report rep("usvbench timing");
  auto ctx = [&](const char* k) {
    if (!context.contains(k)) return std::string("?");
    return context[k].is_string() ? context[k].get<std::string>() : context[k].dump();
  };
  rep.paragraph("Commit `" + ctx("git_commit") + "`, " + ctx("usvbench_build_type") + " build, " + ctx("compiler") +
                " `" + ctx("compiler_flags") + "`, " + ctx("cpu_model") + " (" + ctx("num_cpus") + " CPUs), " +
                ctx("date") + ".");
  rep.paragraph("Medians over the repetitions, with min–max, of CPU time per iteration (real time for Monte "
                "Carlo). This machine is shared: times vary with other load, so compare instruction counts "
                "(`scripts/instructions.sh`) across versions. Each per-state benchmark cycles over ~1000 "
                "closed-loop states recorded from a paper_straight run with that controller and observer.");

  // Controller x observer tables.
  std::vector<std::string> ctrls, obs;
  std::map<std::string, std::map<std::string, std::map<std::string, const TimingRow*>>> cell;  // kind, ctrl, obs
  for (const auto& r : rows) {
    const auto& k = r.info.kind;
    if (k != "control" && k != "derivative" && k != "rk4_step") continue;
    const std::string c = r.info.derivatives == "-" ? r.info.controller : r.info.controller + "." + r.info.derivatives;
    if (std::find(ctrls.begin(), ctrls.end(), c) == ctrls.end()) ctrls.push_back(c);
    if (std::find(obs.begin(), obs.end(), r.info.observer) == obs.end()) obs.push_back(r.info.observer);
    cell[k][c][r.info.observer] = &r;
  }
  auto grid = [&](const std::string& kind, const std::string& title, auto&& show) {
    if (!cell.count(kind)) return;
    rep.heading(title);
    std::vector<std::string> header = {"controller"};
    header.insert(header.end(), obs.begin(), obs.end());
    std::vector<std::vector<std::string>> body;
    for (const auto& c : ctrls) {
      std::vector<std::string> line = {c};
      for (const auto& o : obs) {
        const auto& m = cell[kind][c];
        line.push_back(m.count(o) ? show(*m.at(o)) : "—");
      }
      body.push_back(line);
    }
    rep.table(header, body);
  };
  auto med_range = [](const TimingRow& r) {
    return ns(r.median_ns) + " (" + ns(r.min_ns) + "–" + ns(r.max_ns) + ")";
  };
  grid("control", "Control update (ClosedLoop::control: controller + observer), ns", med_range);
  grid("control", "Share of a 1 ms / 10 ms control period used by one control update", [](const TimingRow& r) {
    return pct(100 * r.median_ns / 1e6) + " / " + pct(100 * r.median_ns / 1e7);
  });
  grid("derivative", "Closed-loop derivative (plant + controller + observer), ns", med_range);
  grid("rk4_step", "One RK4 step (4 derivatives), ns", med_range);

  // Whole runs and scaling.
  std::vector<std::vector<std::string>> runs;
  for (const auto& r : rows) {
    const auto& k = r.info.kind;
    if (k.rfind("run:", 0) != 0 && k.rfind("horizon:", 0) != 0 && k.rfind("dt:", 0) != 0) continue;
    const double steps = number(r.counters, "steps"), sim_s = number(r.counters, "simulated_s");
    runs.push_back({r.info.name, ms(r.median_ns) + " (" + ms(r.min_ns) + "–" + ms(r.max_ns) + ")",
                    std::to_string(static_cast<long>(steps)),
                    sim_s > 0 ? ms(r.median_ns / sim_s) : "—", steps > 0 ? ns(r.median_ns / steps) : "—"});
  }
  if (!runs.empty()) {
    rep.heading("Whole runs (binn_ntsm + neso, metrics only)");
    rep.table({"run", "median ms (min–max)", "steps", "ms per simulated s", "ns per step"}, runs);
  }

  // Monte Carlo throughput.
  std::map<int, double> rate;
  std::vector<std::vector<std::string>> mc;
  for (const auto& r : rows) {
    if (r.info.kind.rfind("montecarlo:", 0) != 0) continue;
    const int threads = std::atoi(r.info.name.substr(r.info.name.find(':') + 1).c_str());
    const double rps = number(r.counters, "runs_per_second");
    rate[threads] = rps;
    char b[64];
    std::snprintf(b, sizeof b, "%.2f", rps);
    mc.push_back({r.info.name, std::to_string(threads), b, ms(r.median_ns)});
  }
  if (!mc.empty()) {
    rep.heading("Monte Carlo (shipped straight sweep, 16 runs x 4 configurations)");
    rep.table({"benchmark", "threads", "runs/s", "wall ms"}, mc);
    if (rate.count(1) && rate.count(2) && rate[1] > 0) {
      char b[128];
      std::snprintf(b, sizeof b, "Parallel efficiency on 2 threads: %.2f / (2 x %.2f) = %.2f.", rate[2], rate[1],
                    rate[2] / (2 * rate[1]));
      rep.paragraph(b);
    }
  }
  return rep.markdown();
}

}  // namespace usv::bench
