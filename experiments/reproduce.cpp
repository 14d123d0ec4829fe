#include "experiments/reproduce.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <stdexcept>

#include <omp.h>

#include "analysis/claims.hpp"
#include "analysis/report.hpp"
#include "experiments/output_dir.hpp"
#include "experiments/progress.hpp"
#include "experiments/run.hpp"

namespace usv {

namespace fs = std::filesystem;

namespace {

json paper(const std::string& name) {
  return load_json_file(std::string(USVBENCH_SOURCE_DIR) + "/scenarios/" + name + ".json");
}

// The controller section for a configuration, keeping the printed gains where they exist.
// No section carries k1, k2, D: every controller tracks the scenario's `guidance`.
json controller_section(const json& printed, const std::string& controller) {
  if (controller == "binn_ntsm") return printed;
  if (controller == "ntsm") {  // the ablation: the printed gains with exact derivatives
    json c = printed;
    c["type"] = "ntsm";
    c["derivatives"] = "exact";
    return c;
  }
  return json{{"type", controller}};  // smc, nftsm: sliding gains not printed; their documented defaults
}

ReproductionRun make_run(const std::string& scenario, const std::string& config, json spec,
                         const std::string& controller, const std::string& observer, const ReproduceOptions& opt) {
  const json printed = spec["controller"];
  spec["controller"] = controller_section(printed, controller);
  if (observer != "neso") spec["observer"] = json{{"type", observer}};
  if (opt.t_final) spec["simulation"]["t_final"] = *opt.t_final;
  spec["description"] = "usvbench reproduce: " + scenario + " / " + config;
  return {scenario, config, spec};
}

}  // namespace

std::vector<ReproductionRun> reproduction_plan(const ReproduceOptions& opt) {
  std::vector<ReproductionRun> plan;
  std::map<std::string, json> scen;
  scen["straight"] = paper("paper_straight");
  scen["circle"] = paper("paper_circle");
  for (const char* base : {"straight", "circle"}) {
    json lim = scen[base];
    lim["vessel"]["tau_u_max"] = kTauUMax;
    lim["vessel"]["tau_r_max"] = kTauRMax;
    scen[std::string(base) + "_limited"] = lim;
  }
  scen["circle_heading"] = paper("paper_circle_heading");

  const char* controllers[] = {"binn_ntsm", "smc", "nftsm", "ntsm"};
  for (const char* sc : {"straight", "circle", "straight_limited", "circle_limited"})
    for (const char* c : controllers) plan.push_back(make_run(sc, c, scen[sc], c, "neso", opt));
  for (const char* sc : {"straight", "circle"}) {
    for (const char* o : {"ndob", "leso", "ideal", "none"})
      plan.push_back(make_run(sc, std::string("binn_ntsm-") + o, scen[sc], "binn_ntsm", o, opt));
    // Every paper-literal option at once: eq. 38 cross gains (the guidance of this run alone),
    // eq. 42 coefficient, tau_d^ = J^-1 M d^.
    ReproductionRun lit = make_run(sc, "binn_ntsm-paper_literal", scen[sc], "binn_ntsm", "neso", opt);
    lit.spec["guidance"]["eq38_cross_gains"] = "paper";
    lit.spec["controller"]["eq42_coefficient"] = "paper";
    lit.spec["observer"]["tau_d_hat_form"] = "paper";
    plan.push_back(lit);
  }
  for (const char* c : {"binn_ntsm", "smc"}) plan.push_back(make_run("circle_heading", c, scen["circle_heading"], c, "neso", opt));
  return plan;
}

namespace {

std::string run_dir(const ReproductionRun& r) { return "runs/" + r.scenario + "/" + r.config; }

std::string num_or_empty(const json& m, const char* key) {
  auto it = m.find(key);
  if (it == m.end() || it->is_null()) return "";
  return format_number(it->get<double>());
}

const char* kSummaryMetrics[] = {"settling_time", "settling_time_velocity", "iae", "rms_ep", "rms_ep_steady",
                                 "final_ep", "iae_ue", "iae_ve", "peak_tau_u", "peak_tau_r", "chattering_tau_u",
                                 "chattering_tau_r", "effort_tau_u", "effort_tau_r", "saturated_fraction",
                                 "b_guarded_steps", "wall_seconds"};

std::string summary_csv(const std::vector<ReproductionRun>& plan, const std::vector<json>& metrics) {
  std::string o = "scenario,config,controller,observer,diverged,diverged_time";
  for (const char* k : kSummaryMetrics) o += std::string(",") + k;
  o += ",dist_rms_error_u,dist_rms_error_v,dist_rms_error_r,dist_rms_u,dist_rms_v,dist_rms_r\n";
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const json& m = metrics[i];
    o += plan[i].scenario + "," + plan[i].config + "," + plan[i].spec["controller"]["type"].get<std::string>() + "," +
         plan[i].spec["observer"].value("type", std::string("neso")) + "," + (m["diverged"].get<bool>() ? "1" : "0") +
         "," + num_or_empty(m, "diverged_time");
    for (const char* k : kSummaryMetrics) o += "," + num_or_empty(m, k);
    for (const char* grp : {"dist_rms_error", "dist_rms"})
      for (const char* ch : {"u", "v", "r"}) o += "," + num_or_empty(m[grp], ch);
    o += "\n";
  }
  return o;
}

std::string opt_s(const json& m, const char* key, const char* unit) {
  auto it = m.find(key);
  if (it == m.end() || it->is_null()) return "never";
  return fmt(it->get<double>()) + unit;
}

void write_report(const std::string& dir, const std::vector<ReproductionRun>& plan, const std::vector<json>& metrics,
                  const std::vector<ClaimResult>& claims, const std::vector<std::string>& figures, double wall,
                  const ReproduceOptions& opt) {
  Report r("usvbench reproduction: Xu et al. (2024), BINN-NTSM control of an underactuated USV");
  r.paragraph("Every number below comes from the runs in `runs/` of this folder (trajectory.csv, metrics.json and the "
              "resolved scenario.json of each). The controllers use the paper's printed gains where the paper prints "
              "them (binn_ntsm, ntsm); smc and nftsm use usvbench's documented defaults because the paper prints no "
              "gains for them, and nftsm is our reconstruction of ref. [45], whose equations are not available to us. "
              "Integration: RK4, dt = 1e-3 s, controller and observer evaluated in every stage.");
  if (opt.t_final)
    r.paragraph("NOTE: shortened horizon t_final = " + fmt(*opt.t_final) + " s for every run (not the paper's 100/200 s).");
  r.heading("Claims of the paper against our measurements");
  std::vector<std::vector<std::string>> rows;
  for (const auto& c : claims) rows.push_back({c.id, c.claim, c.measurement, c.verdict, c.numbers});
  r.table({"id", "claim", "measurement", "verdict", "numbers"}, rows);
  r.heading("Metrics of every run");
  rows.clear();
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const json& m = metrics[i];
    rows.push_back({plan[i].scenario, plan[i].config,
                    m["diverged"].get<bool>() ? "diverged at " + fmt(m["diverged_time"].get<double>()) + " s" : "no",
                    opt_s(m, "settling_time", " s"), opt_s(m, "settling_time_velocity", " s"),
                    fmt(m["rms_ep_steady"].is_null() ? NAN : m["rms_ep_steady"].get<double>()),
                    fmt(m["final_ep"].is_null() ? NAN : m["final_ep"].get<double>()),
                    fmt(m["peak_tau_u"].is_null() ? NAN : m["peak_tau_u"].get<double>()),
                    fmt(m["peak_tau_r"].is_null() ? NAN : m["peak_tau_r"].get<double>()),
                    fmt(m["chattering_tau_r"].is_null() ? NAN : m["chattering_tau_r"].get<double>()),
                    fmt(m["saturated_fraction"].is_null() ? NAN : m["saturated_fraction"].get<double>()),
                    std::to_string(m["b_guarded_steps"].get<long>())});
  }
  r.table({"scenario", "config", "diverged", "settling (1 m)", "velocity settling (0.1 m/s)", "RMS e_p last 25 % [m]",
           "final e_p [m]", "peak |tau_u| [N]", "peak |tau_r| [N m]", "chattering tau_r [N m/s]", "saturated fraction",
           "b guarded steps"},
          rows);
  r.paragraph("Scenarios: `straight` = section 4.1, `circle` = section 4.2 (nu0 = [0, 0, pi/6] as printed), "
              "`*_limited` = the same with |tau_u| <= " + fmt(kTauUMax) + " N and |tau_r| <= " + fmt(kTauRMax) +
              " N m applied by the plant, `circle_heading` = section 4.2 with the initial heading psi0 = pi/6 and "
              "zero yaw rate (the other reading of the printed initial condition). Configurations: controller with "
              "NESO unless named `binn_ntsm-<observer>`; `binn_ntsm-paper_literal` uses every paper-literal option "
              "(eq. 38 cross gains, eq. 42 coefficient beta2 q2/p2, tau_d^ = J^-1 M d^).");
  if (!figures.empty()) {
    r.heading("Figures (redrawn from our runs)");
    for (const auto& f : figures) r.image("figures/" + f, f);
  }
  r.paragraph("Wall time of this reproduction: " + fmt(wall, 3) + " s.");
  write_file_atomic(dir + "/report.md", r.markdown());
  write_file_atomic(dir + "/report.html", r.html());
}

}  // namespace

int reproduce(const ReproduceOptions& opt) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<ReproductionRun> plan = reproduction_plan(opt);
  // Validate every scenario before anything is written.
  for (const auto& r : plan) build_scenario(r.spec);
  fs::create_directories(opt.out);

  std::vector<json> metrics(plan.size());
  std::vector<std::string> errors(plan.size());
  std::atomic<int> done{0};
  ProgressBar bar("reproduce", opt.progress);
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
#pragma omp parallel for schedule(dynamic, 1)
  for (long i = 0; i < static_cast<long>(plan.size()); ++i) {
    try {
      const RunOutcome o = run_to_dir(plan[i].spec, opt.out + "/" + run_dir(plan[i]));
      metrics[i] = o.metrics_json;
    } catch (const std::exception& e) {
      errors[i] = e.what();
    }
    const int d = ++done;
#pragma omp critical(progress)
    bar.update(d, static_cast<double>(plan.size()));
  }
  bar.finish();
  for (std::size_t i = 0; i < plan.size(); ++i)
    if (!errors[i].empty()) throw std::runtime_error(run_dir(plan[i]) + ": " + errors[i]);

  RunMetricsMap by_key;
  int diverged = 0;
  json summary = json::array();
  for (std::size_t i = 0; i < plan.size(); ++i) {
    by_key[plan[i].scenario + "/" + plan[i].config] = metrics[i];
    diverged += metrics[i]["diverged"].get<bool>() ? 1 : 0;
    summary.push_back({{"scenario", plan[i].scenario}, {"config", plan[i].config}, {"metrics", metrics[i]}});
  }
  const auto claims = evaluate_claims(by_key);
  write_file_atomic(opt.out + "/summary.csv", summary_csv(plan, metrics));
  write_file_atomic(opt.out + "/summary.json", summary.dump(2) + "\n");
  write_file_atomic(opt.out + "/claims.json", claims_json(claims).dump(2) + "\n");

  std::vector<std::string> figures;
  if (opt.figures) {
    const std::string script = std::string(USVBENCH_SOURCE_DIR) + "/analysis/plot_reproduction.py";
    const std::string cmd = std::string(USVBENCH_PYTHON) + " \"" + script + "\" \"" + opt.out + "\"";
    if (std::system(cmd.c_str()) != 0)
      throw std::runtime_error("figures: `" + cmd + "` failed (python3-matplotlib installed? see scripts/bootstrap.sh)");
    for (const auto& e : fs::directory_iterator(opt.out + "/figures"))
      if (e.path().extension() == ".png") figures.push_back(e.path().filename().string());
    std::sort(figures.begin(), figures.end());
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_report(opt.out, plan, metrics, claims, figures, wall, opt);
  return diverged;
}

}  // namespace usv
