#include "experiments/reproduce/reproduce.hpp"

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
#include "controllers/virtual_law_controller.hpp"
#include "core/interrupt.hpp"
#include "experiments/io/figures.hpp"
#include "experiments/reproduce/claim_robustness.hpp"
#include "experiments/io/output_dir.hpp"
#include "experiments/io/progress.hpp"
#include "experiments/run/run.hpp"

namespace usv {

namespace fs = std::filesystem;

namespace {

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
  scen["straight"] = paper_scenario_json("paper_straight");
  scen["circle"] = paper_scenario_json("paper_circle");
  for (const char* base : {"straight", "circle"}) {
    json lim = scen[base];
    lim["vessel"]["tau_u_max"] = kTauUMax;
    lim["vessel"]["tau_r_max"] = kTauRMax;
    scen[std::string(base) + "_limited"] = lim;
  }
  scen["circle_heading"] = paper_scenario_json("paper_circle_heading");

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

std::string num_or_empty(double v) { return std::isfinite(v) ? format_number(v) : ""; }

std::string summary_csv(const std::vector<ReproductionRun>& plan, const std::vector<RunMetrics>& metrics) {
  std::string o = "scenario,config,controller,observer,diverged,diverged_time";
  for (const auto& d : metric_schema()) o += std::string(",") + d.name;
  o += "\n";
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const RunMetrics& m = metrics[i];
    o += plan[i].scenario + "," + plan[i].config + "," + plan[i].spec["controller"]["type"].get<std::string>() + "," +
         plan[i].spec["observer"].value("type", std::string("neso")) + "," + (m.diverged ? "1" : "0") + "," +
         num_or_empty(m.diverged_time);
    for (const auto& d : metric_schema()) o += "," + num_or_empty(m[d.id]);
    o += "\n";
  }
  return o;
}

// A cell: the value with its unit, or "never" for a censored metric that never happened.
std::string cell(const RunMetrics& m, Metric id) {
  if (!m.has(id)) return metric_def(id).missing == Missing::censored ? "never" : "—";
  const std::string u = metric_def(id).unit;
  return fmt(m[id]) + (u == "1" ? "" : " " + u);
}

std::string header_of(Metric id) {
  const std::string u = metric_def(id).unit;
  return std::string(metric_name(id)) + (u == "1" ? "" : " [" + u + "]");
}

void write_report(const std::string& dir, const std::vector<ReproductionRun>& plan, const std::vector<RunMetrics>& metrics,
                  const std::vector<ClaimResult>& claims, const FigureDraw& figures, double wall,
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
  for (const auto& c : claims)
    rows.push_back({c.id, c.claim, c.measurement, c.verdict, c.numbers, c.robustness.empty() ? "—" : c.robustness});
  r.table({"id", "claim", "measurement", "verdict", "numbers", "robust to the integrator?"}, rows);
  r.paragraph("Claims on the control input (" + std::to_string(robustness_claim_ids().size()) +
              " of them) are re-evaluated with RK4 at dt/2 and with Dormand-Prince 5(4) at rtol = atol = 1e-6: "
              "tau_r of the proposed law with the printed gains is ill-conditioned (its yaw term takes sig^(1/3) of "
              "ve', which is of order 1e-9), so positions agree to below a millimetre between accurate integrations "
              "while tau_r may not. A verdict that changes is marked NOT ROBUST with the numbers behind it.");
  r.paragraph("The paper's computational claim C10 (conclusion 2: the BINN lowers the computational cost) is a "
              "measurement of this machine, not of the runs: `usvbench bench` evaluates it (instruction counts with "
              "callgrind, interleaved timings beside them) and writes claim_c10.json, so that this folder depends on "
              "the scenarios alone.");
  r.heading("Metrics of every run");
  rows.clear();
  const Metric shown[] = {Metric::settling_time, Metric::settling_time_velocity, Metric::rms_ep_steady,
                          Metric::final_ep, Metric::peak_tau_u, Metric::peak_tau_r, Metric::chattering_tau_r,
                          Metric::saturated_fraction, Metric::b_guarded_steps};
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const RunMetrics& m = metrics[i];
    std::vector<std::string> row = {plan[i].scenario, plan[i].config,
                                    m.diverged ? "diverged at " + fmt(m.diverged_time) + " s" : "no"};
    for (Metric id : shown) row.push_back(cell(m, id));
    rows.push_back(row);
  }
  std::vector<std::string> head = {"scenario", "config", "diverged"};
  for (Metric id : shown) head.push_back(header_of(id));
  r.table(head, rows);
  r.paragraph("Metric meanings: settling_time = " + std::string(metric_def(Metric::settling_time).meaning) +
              "; settling_time_velocity = " + metric_def(Metric::settling_time_velocity).meaning +
              "; rms_ep_steady = " + metric_def(Metric::rms_ep_steady).meaning + ".");
  r.paragraph("Scenarios: `straight` = section 4.1, `circle` = section 4.2 (nu0 = [0, 0, pi/6] as printed), "
              "`*_limited` = the same with |tau_u| <= " + fmt(kTauUMax) + " N and |tau_r| <= " + fmt(kTauRMax) +
              " N m applied by the plant, `circle_heading` = section 4.2 with the initial heading psi0 = pi/6 and "
              "zero yaw rate (the other reading of the printed initial condition). Configurations: controller with "
              "NESO unless named `binn_ntsm-<observer>`; `binn_ntsm-paper_literal` uses every paper-literal option "
              "(eq. 38 cross gains, eq. 42 coefficient beta2 q2/p2, tau_d^ = J^-1 M d^).");
  {  // One virtual law per scenario: say so, and name any configuration that overrides it.
    std::string over;
    for (const auto& run : plan) {
      const Scenario sc = build_scenario(run.spec);
      const VirtualLawQueries* law = virtual_law_of(*sc.controller);
      for (const auto& k : law ? law->guidance_overrides() : std::vector<std::string>{})
        over += (over.empty() ? "" : ", ") + run.scenario + "/" + run.config + " (" + k + ")";
    }
    r.paragraph(over.empty() ? "Every configuration follows its scenario's virtual law (the `guidance` section: k1, k2, "
                               "D, eq. 38 form); no controller overrides it, so each comparison isolates the sliding design."
                             : "Configurations that override their scenario's virtual law: " + over + ".");
  }
  r.figures_not_drawn(figures.report_note(dir));
  if (!figures.files.empty()) {
    r.heading("Figures (redrawn from our runs)");
    for (const auto& f : figures.files) r.image("figures/" + f, f);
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
  std::vector<RunMetrics> typed(plan.size());
  std::vector<std::string> errors(plan.size());
  std::atomic<int> done{0};
  ProgressBar bar("reproduce", opt.progress);
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
#pragma omp parallel for schedule(dynamic, 1)
  for (long i = 0; i < static_cast<long>(plan.size()); ++i) {
    try {
      const RunOutcome o = run_to_dir(plan[i].spec, opt.out + "/" + run_dir(plan[i]));
      metrics[i] = o.metrics_json;
      typed[i] = o.metrics;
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
    by_key[plan[i].scenario + "/" + plan[i].config] = typed[i];
    diverged += typed[i].diverged ? 1 : 0;
    summary.push_back({{"scenario", plan[i].scenario}, {"config", plan[i].config}, {"metrics", metrics[i]}});
  }
  auto claims = evaluate_claims(by_key);
  if (opt.robustness) {
    const std::vector<VariantRun> variants = robustness_plan(plan);
    std::vector<RunMetrics> vm(variants.size());
    std::vector<std::string> verr(variants.size());
    ProgressBar vbar("reproduce: integrator robustness", opt.progress);
    std::atomic<int> vdone{0};
#pragma omp parallel for schedule(dynamic, 1)
    for (long k = 0; k < static_cast<long>(variants.size()); ++k) {
      try {
        if (variants[k].skipped.empty()) vm[k] = run_in_memory(build_scenario(variants[k].spec)).metrics;
      } catch (const std::exception& e) {
        verr[k] = e.what();
      }
      const int d = ++vdone;
#pragma omp critical(progress)
      vbar.update(d, static_cast<double>(variants.size()));
    }
    vbar.finish();
    for (std::size_t k = 0; k < variants.size(); ++k)
      if (!verr[k].empty()) throw std::runtime_error(run_dir(plan[variants[k].plan_index]) + " (robustness): " + verr[k]);
    assess_robustness(claims, plan, by_key, variants, vm);
  }
  write_file_atomic(opt.out + "/summary.csv", summary_csv(plan, typed));
  write_file_atomic(opt.out + "/summary.json", summary.dump(2) + "\n");
  write_file_atomic(opt.out + "/claims.json", claims_json(claims).dump(2) + "\n");

  const FigureDraw figures = opt.figures ? draw_figures(ResultKind::reproduction, opt.out) : FigureDraw{};
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_report(opt.out, plan, typed, claims, figures, wall, opt);
  throw_if_interrupted();  // Ctrl-C while drawing: the results and report are written, exit 130/143
  return diverged;
}

}  // namespace usv
