#include "experiments/sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "core/interrupt.hpp"
#include "experiments/sim/closed_loop.hpp"
#include "experiments/sim/state_checks.hpp"
#include "integrators/integrator.hpp"
#include "integrators/rk4.hpp"
#include "integrators/sampled_data.hpp"

namespace usv {
namespace {

using Clock = std::chrono::steady_clock;

std::string divergence_reason(const StateVec& x, int i) {
  static const char* names[6] = {"x", "y", "psi", "u", "v", "r"};
  const std::string what = i < 6 ? names[i] : "internal state " + std::to_string(i);
  return std::isfinite(x[i]) ? what + " beyond divergence_bound" : what + " is not finite";
}

void mark_diverged(RunStatus& st, double t, std::string why) {
  st.diverged = true;
  st.diverged_time = t;
  st.diverged_reason = std::move(why);
}

// A node whose command, derivative or sliding surfaces are not finite: out of
// line and cold, so that the node check stays a few instructions in the loop.
[[gnu::cold]] [[gnu::noinline]] void mark_node_diverged(RunStatus& st, double t, bool surfaces_only,
                                                        const ClosedLoop& loop) {
  mark_diverged(st, t, surfaces_only ? loop.divergence_what() : "control input or state derivative is not finite");
}

// How the closed loop is evaluated: the system the integrator advances, the
// evaluation at a node, and the output sample at a dense-output instant.
class LoopModel : public OdeSystem {
 public:
  // grid: the stepper's fixed grid (0: none); the distinct stage times of RK4
  // are grid / 2 apart, on which the time inputs may use the disturbance's grid
  // evaluator (TimeInputCache).
  LoopModel(const ClosedLoop& loop, double grid)
      : loop_(loop), scratch_(loop.size()), inputs_(loop, 0.5 * grid) {}
  // At the node (t, x): f = the derivative the next step starts from, info = the
  // node record, rec (if given) = the output sample there. `last`: no step follows.
  virtual void node(double t, const StateVec& x, StateVec& f, StepInfo& info, Sample* rec, bool last) = 0;
  virtual void output(double t, const StateVec& x, Sample& rec) const = 0;

 protected:
  const ClosedLoop& loop_;
  mutable StateVec scratch_;
  mutable TimeInputCache inputs_;  // the reference and disturbance of the latest stage time
};

// Continuous time: controller and observer in every stage.
class ContinuousModel final : public LoopModel {
 public:
  using LoopModel::LoopModel;
  // Always inlined into the RK4 step (Rk4Stepper::step_on calls it with the
  // static type): GCC's size heuristics would otherwise keep one call per stage.
  [[gnu::always_inline]] void derivative(double t, const StateVec& x, StateVec& dx) const override {
    loop_.derivative(inputs_.at(t), x, dx);
  }
  void node(double t, const StateVec& x, StateVec& f, StepInfo& info, Sample* rec, bool) override {
    loop_.derivative(inputs_.at(t), x, f, rec, &info);
  }
  void output(double t, const StateVec& x, Sample& rec) const override { loop_.derivative(t, x, scratch_, &rec); }
};

// Sampled data: the controller and observer run at the nodes t_k = k T on the
// measured state; their input is held over the period and recorded outputs
// carry the latest control sample. At the last node the loop is evaluated for
// the node record only (no input is applied after it).
class SampledModel final : public LoopModel {
 public:
  using LoopModel::LoopModel;
  void derivative(double t, const StateVec& x, StateVec& dx) const override {
    loop_.plant_derivative(inputs_.at(t), x, held_.on() ? held_.applied(t) : tau_held_, dx);
    dx.tail(dx.size() - 6).setZero();
  }
  void node(double t, const StateVec& x, StateVec& f, StepInfo& info, Sample* rec, bool last) override {
    f.setZero();
    if (last) {
      const Vec3 tau = loop_.control(t, x, f, nullptr, &info);
      loop_.plant_derivative(t, x, tau, f, &info);
    } else {
      tau_held_ = loop_.control(t, x, f, &ctrl_, &info);
      if (held_.on()) held_.hold(loop_.scenario().sim, t, ctrl_.tau_cmd, x, f);
      loop_.plant_derivative(t, x, tau_held_, f, &info);
    }
    if (rec) output(t, x, *rec);
  }
  void output(double t, const StateVec& x, Sample& rec) const override {
    rec = ctrl_;
    rec.t = t;
    if (held_.on()) rec.tau = held_.applied(t);
    rec.x = vessel_state(x);
    rec.ref = loop_.scenario().reference->eval(t);
    rec.tau_d = loop_.scenario().disturbance->eval(t);
  }

 private:
  Vec3 tau_held_ = Vec3::Zero();
  Sample ctrl_;  // the latest control sample
  HeldActuator held_{loop_.sea(), loop_.actuator_offset()};  // with actuator dynamics: the applied input under the held command
};

// The output instants: k output_interval and t_final. On a fixed grid they are
// grid nodes (exactly n * grid, every round(output_interval / grid) nodes).
class OutputSchedule {
 public:
  OutputSchedule(const SimulationParams& sp, double grid)
      : grid_(grid), interval_(sp.output_interval), t_final_(sp.t_final) {
    if (grid_ > 0) {
      n_end_ = std::lround(sp.t_final / grid_);
      every_ = std::max(1L, std::lround(sp.output_interval / grid_));
    }
    eps_ = 1e-12 * std::max(1.0, sp.t_final);
    set();
  }
  bool pending() const { return pending_; }
  double time() const { return t_; }
  void advance() {
    if (last_) pending_ = false;
    ++j_;
    set();
  }

 private:
  void set() {
    if (grid_ > 0) {
      const long n = j_ * every_;
      last_ = n >= n_end_;
      t_ = static_cast<double>(last_ ? n_end_ : n) * grid_;
    } else {
      const double t = static_cast<double>(j_) * interval_;
      last_ = !(t < t_final_ - eps_);
      t_ = last_ ? t_final_ : t;
    }
  }
  double grid_, interval_, t_final_, eps_ = 0, t_ = 0;
  long n_end_ = 0, every_ = 1, j_ = 0;
  bool last_ = false, pending_ = true;
};

// One step of the stepper from the node derivative f. RK4 on the continuous
// loop is handed the model with its final type (it is the system the stepper
// was initialised on), so that the stage derivatives are direct calls; its
// steps always succeed, so its result is a StepResult without the string.
StepResult step_of(Stepper& stepper, const LoopModel&, const StateVec& f) { return stepper.step(f); }
struct Rk4StepResult {
  static constexpr bool ok = true;
  double t0, t1;
  static constexpr const char* error = "";
};
Rk4StepResult step_of(Rk4Stepper& stepper, const ContinuousModel& model, const StateVec& f) {
  const Rk4Stepper::Interval i = stepper.step_on(model, f);
  return Rk4StepResult{i.t0, i.t1};
}

IntegratorSettings integrator_settings(const SimulationParams& sp) {
  IntegratorSettings s;
  s.t_final = sp.t_final;
  s.dt = sp.dt;
  s.rtol = sp.rtol;
  s.atol = sp.atol;
  s.max_step = sp.max_step;
  return s;
}

}  // namespace

RunStatus run_simulation(const Scenario& s, SampleSink& sink, const ProgressFn& progress) {
  LoopPath path;
  return run_simulation(s, sink, progress, path);
}

RunStatus run_simulation(const Scenario& s, SampleSink& sink, const ProgressFn& progress, LoopPath& path) {
  path = LoopPath::stepper_interface;
  const auto start = Clock::now();
  Clock::duration excluded{};  // time inside the sink's on_sample and the progress callback
  const SimulationParams& sp = s.sim;
  ClosedLoop loop(s);
  RunStatus st;
  auto finish = [&] {
    st.wall_seconds = std::chrono::duration<double>(Clock::now() - start - excluded).count();
    if (progress) progress(st.t_end, sp.t_final);
    return st;
  };
  const DivergenceCheck divergence(sp.divergence_bound);
  const StateVec x0 = loop.initial_state();
  if (int i = divergence.index(x0); i >= 0) {
    mark_diverged(st, 0.0, "initial " + divergence_reason(x0, i));
    return finish();
  }

  std::unique_ptr<LoopModel> model;
  std::unique_ptr<Stepper> stepper;
  if (sp.control_period > 0) {
    stepper = std::make_unique<SampledDataStepper>(integrator_settings(sp), sp.steps_per_control(), 6);
    model = std::make_unique<SampledModel>(loop, stepper->grid());
  } else {
    stepper = integrator_registry().create(json{{"type", sp.integrator}}, "simulation", integrator_settings(sp),
                                           "rk4");
    model = std::make_unique<ContinuousModel>(loop, stepper->grid());
  }
  stepper->initialise(*model, 0.0, x0);
  OutputSchedule out(sp, stepper->grid());

  StateVec f(loop.size()), xo(loop.size());
  StepInfo info;
  Sample smp;
  auto emit = [&](const Sample& x) {
    const auto t0 = Clock::now();
    sink.on_sample(x);
    excluded += Clock::now() - t0;
    ++st.samples;
    out.advance();
  };
  const bool report_progress = static_cast<bool>(progress);
  // The loop over the nodes, for a stepper and a model of static types S and M:
  // with the final classes of the common case (RK4 on the continuous loop, see
  // below) their calls are direct and inlined instead of virtual.
  auto run_steps = [&](auto& stp, auto& mdl) {
    // The node evaluation, its checks, its output sample and its record: one place.
    auto visit_node = [&](double t, const StateVec& x) {
      const bool record = out.pending() && out.time() == t;
      mdl.node(t, x, f, info, record ? &smp : nullptr, stp.finished());
      if (!(info.command_finite & info.surfaces_finite) || !all_finite(f)) {
        mark_node_diverged(st, t, info.command_finite && all_finite(f), loop);
        return false;
      }
      st.t_end = t;
      if (record) emit(smp);
      sink.on_step(info);
      return true;
    };

    double next_progress = 0.0;
    if (!visit_node(0.0, x0)) return;
    while (!stp.finished()) {
      const bool guarded = info.b_guarded;  // the control evaluation at this step's start
      const auto r = step_of(stp, mdl, f);
      if (!r.ok) {
        mark_diverged(st, r.t0, r.error);
        break;
      }
      ++st.steps;
      if (guarded) ++st.b_guarded_steps;
      const StateVec& x = stp.x();
      if (int i = divergence.index(x); i >= 0) {
        mark_diverged(st, r.t1, divergence_reason(x, i));
        break;
      }
      while (out.pending() && out.time() < r.t1) {
        const double t_out = stp.dense_output(out.time(), xo);
        mdl.output(t_out, xo, smp);
        emit(smp);
      }
      if (!visit_node(r.t1, x)) break;
      // SIGINT/SIGTERM: stop at the next step (a relaxed atomic load every 256 steps).
      if ((st.steps & 255) == 0) throw_if_interrupted();
      if (report_progress && r.t1 >= next_progress) {
        const auto t0 = Clock::now();
        progress(r.t1, sp.t_final);
        excluded += Clock::now() - t0;
        next_progress = r.t1 + sp.t_final / 100;
      }
    }
  };
  auto* rk4 = dynamic_cast<Rk4Stepper*>(stepper.get());
  auto* continuous = dynamic_cast<ContinuousModel*>(model.get());
  if (rk4 && continuous) {
    path = LoopPath::rk4_inlined;
    run_steps(*rk4, *continuous);
  } else {
    run_steps(*stepper, *model);
  }
  st.rejected_steps = stepper->rejected_steps();
  return finish();
}

}  // namespace usv
