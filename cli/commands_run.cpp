// usvbench list, simulate, defaults, reproduce: the registries, one scenario run,
// the resolved default scenario and the paper's comparison.
#include <cstdio>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "controllers/controller.hpp"
#include "core/interrupt.hpp"
#include "core/io.hpp"
#include "core/params.hpp"
#include "disturbances/disturbance.hpp"
#include "experiments/io/output_lock.hpp"
#include "experiments/io/progress.hpp"
#include "experiments/reproduce/reproduce.hpp"
#include "experiments/run/run.hpp"
#include "experiments/sim/scenario.hpp"
#include "integrators/integrator.hpp"
#include "observers/observer.hpp"
#include "references/reference.hpp"

namespace usv::cli {
namespace {

template <class R>
void print_family(const char* title, const R& reg) {
  std::printf("%s:\n", title);
  for (const auto& [name, desc] : reg.list()) {
    const std::string origin = reg.origin(name);
    if (origin == R::kBuiltIn)
      std::printf("  %-12s %s\n", name.c_str(), desc.c_str());
    else  // a type registered from outside the library says where it came from
      std::printf("  %-12s %s [from %s]\n", name.c_str(), desc.c_str(), origin.c_str());
  }
}

class ListCommand : public Command {
 public:
  int run() override {
    print_family("references", usv::reference_registry());
    print_family("disturbances", usv::disturbance_registry());
    print_family("controllers", usv::controller_registry());
    print_family("observers", usv::observer_registry());
    print_family("integrators", usv::integrator_registry());
    // The plant's sections with types of their own (docs/scenario.md, "Sea physics").
    std::printf("currents (section current):\n");
    std::printf("  %-12s %s\n", "none", "no current (default)");
    std::printf("  %-12s %s\n", "constant", "uniform current: speed (m/s) towards direction (rad, earth frame)");
    std::printf("  %-12s %s\n", "gauss_markov", "speed and direction as first-order Gauss-Markov processes");
    std::printf("sensors (section sensors):\n");
    std::printf("  %-12s %s\n", "noise", "Gaussian noise on position, heading, velocities, yaw rate; zero-order hold");
    std::printf("actuators (section vessel):\n");
    std::printf("  %-12s %s\n", "dynamics", "rate limits tau_u_rate_max, tau_r_rate_max and lag actuator_time_constant");
    return kExitOk;
  }
};

class SimulateCommand : public Command {
 public:
  std::string scenario, out;
  std::vector<std::string> sets;
  bool force = false;

  int run() override {
    const usv::OutputLock lock(out, usv::ResultKind::simulate);
    const int rc = simulate();
    usv::throw_if_interrupted();
    return rc;
  }

 private:
  int simulate() const {
    usv::json j = usv::load_json_file(scenario);
    if (!j.is_object())
      throw usv::InputError(scenario + ": a scenario must be a JSON object (got " + std::string(j.type_name()) + ")");
    usv::apply_overrides(j, sets);
    usv::RunOptions opt;
    opt.progress = usv::progress_wanted();
    opt.force = force;
    const auto r = usv::run_to_dir(j, out, opt);
    if (r.status.diverged) {
      std::fprintf(stderr, "usvbench: run diverged at t = %.6g s (%s); results up to then are in %s\n",
                   r.status.diverged_time, r.status.diverged_reason.c_str(), out.c_str());
      return kExitDiverged;
    }
    using usv::Metric;
    const auto& m = r.metrics;
    std::printf("ok: %s -> %s  (%s %.6g %s, %s %.6g %s, %s %s, %.3f s wall)\n", scenario.c_str(), out.c_str(),
                usv::metric_name(Metric::iae), m[Metric::iae], usv::metric_def(Metric::iae).unit,
                usv::metric_name(Metric::final_ep), m[Metric::final_ep], usv::metric_def(Metric::final_ep).unit,
                usv::metric_name(Metric::settling_time),
                m.has(Metric::settling_time) ? (std::to_string(m[Metric::settling_time]) + " s").c_str() : "never",
                r.status.wall_seconds);
    return kExitOk;
  }
};

class DefaultsCommand : public Command {
 public:
  std::vector<std::string> sets;

  int run() override {
    usv::json j = usv::json::object();
    usv::apply_overrides(j, sets);
    std::printf("%s\n", usv::build_scenario(j).resolved().dump(2).c_str());
    return kExitOk;
  }
};

class ReproduceCommand : public Command {
 public:
  usv::ReproduceOptions opt;
  double t_final = 0;
  bool no_figures = false, no_robustness = false;
  std::string threads;

  int run() override {
    if (given("--t-final")) {
      opt.t_final = t_final;
      // The horizon must suit every run (dt, output_interval, control_period): name --t-final, not their keys.
      for (const auto& r : usv::reproduction_plan(opt)) try {
          usv::build_scenario(r.spec);
        } catch (const usv::InputError& e) {
          throw usv::InputError("--t-final: " + usv::format_number(t_final) + " s does not suit the run " + r.scenario +
                                "/" + r.config + " (" + e.what() + ")");
        }
    }
    if (given("--threads")) opt.threads = static_cast<int>(usv::parse_long(threads, 0, 1024, "--threads"));
    opt.figures = !no_figures;
    opt.robustness = !no_robustness;
    opt.progress = usv::progress_wanted();
    const usv::OutputLock lock(opt.out, usv::ResultKind::reproduction);
    const int diverged = usv::reproduce(opt);
    usv::throw_if_interrupted();
    std::printf("reproduce: report in %s/report.md (%d run(s) diverged; see the report)\n", opt.out.c_str(),
                diverged);
    return kExitOk;
  }
};

}  // namespace

CommandPtr setup_list(CLI::App& app) {
  auto c = std::make_unique<ListCommand>();
  c->sub = app.add_subcommand("list", "List the registered references, disturbances, controllers, observers and integrators");
  return c;
}

CommandPtr setup_simulate(CLI::App& app, std::string& progress) {
  auto c = std::make_unique<SimulateCommand>();
  auto* sim = c->sub =
      app.add_subcommand("simulate", "Run one scenario file; writes trajectory.csv, metrics.json, scenario.json");
  sim->add_option("scenario", c->scenario, "Scenario file (JSON)")->required();
  sim->add_option("--out,-o", c->out, "Output folder")->required();
  sim->add_option("--set", c->sets, "Override a scenario key: dotted.path=value (repeatable), "
                                    "e.g. --set controller.lambda2=2e8 --set observer.type=ideal")
      ->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sim->add_flag("--force", c->force, "Skip the output-size checks (trajectory.csv estimated beyond 2 GB or "
                                     "beyond the free disk space)");
  sim->add_option("--progress", progress, kProgressHelp);
  return c;
}

CommandPtr setup_defaults(CLI::App& app) {
  auto c = std::make_unique<DefaultsCommand>();
  c->sub = app.add_subcommand("defaults", "Print the fully resolved default scenario (every key with its default)");
  c->sub->add_option("--set", c->sets, "Choose types or values first, e.g. --set controller.type=smc")
      ->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  return c;
}

CommandPtr setup_reproduce(CLI::App& app, std::string& progress) {
  auto c = std::make_unique<ReproduceCommand>();
  auto* rep = c->sub =
      app.add_subcommand("reproduce",
                         "Run the paper's comparison (sections 4.1, 4.2, limited-actuator variants, observer "
                         "comparison); writes runs/, summary.csv/json, claims.json, figures/, report.md/html");
  rep->add_option("--out,-o", c->opt.out, "Output folder")->capture_default_str();
  rep->add_option("--t-final", c->t_final, "Shorten every run to this horizon in s (for quick checks)")
      ->check(positive_real());
  rep->add_option("--threads", c->threads, "Worker threads, 1..1024 (0 = all cores)");
  rep->add_flag("--no-figures", c->no_figures, "Skip the matplotlib figures");
  rep->add_flag("--no-robustness", c->no_robustness,
                "Skip re-checking the claims on tau (C4-C6) with RK4 at dt/2 and DP5 at rtol = atol = 1e-8");
  rep->add_option("--progress", progress, kProgressHelp);
  return c;
}

}  // namespace usv::cli
