#include "framework/simulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "framework/check.h"
#include "framework/internal/leaf_system_attorney.h"
#include "framework/internal/ode_solver.h"
#include "framework/internal/plan.h"
#include "framework/internal/serial_vector_kernels.h"

namespace handsim {

namespace {

// Two event times are the same when they differ by rounding only (k*T computed for two periods).
bool SameTime(double a, double b) { return std::abs(a - b) <= 1e-13 * std::max(1.0, std::abs(b)); }

class WallClock {
 public:
  explicit WallClock(double* total) : total_(total), start_(std::chrono::steady_clock::now()) {}
  ~WallClock() {
    *total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  double* total_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

class Simulator::Impl {
 public:
  Impl(Context& context, const SimulatorConfig& config,
       const std::function<bool(const Context&)>* monitor)
      : s_(context.storage()), plan_(*s_.plan), config_(config), monitor_(monitor) {
    hooks_.storage = &s_;
    if (config.check_sampled_outputs && !plan_.sampled_vector_nodes.empty())
      hooks_.sampled_check_scratch.assign(plan_.max_sampled_size, 0.0);
    next_k_.assign(plan_.periodic_events.size(), 0);
    next_time_.assign(plan_.periodic_events.size(), kInfinity);
    roots_.assign(plan_.witnesses.size(), 0);
  }

  ~Impl() {
    integrator_.reset();
    if (scratch_ != nullptr) N_VDestroy(scratch_);
    if (y_ != nullptr) N_VDestroy(y_);
    if (sunctx_ != nullptr) SUNContext_Free(&sunctx_);
  }

  void Initialize() {
    const double t = s_.time;
    for (size_t i = 0; i < plan_.periodic_events.size(); ++i) {
      const EventSpec& ev = plan_.periodic_events[i].spec;
      long long k = 0;
      if (t > ev.offset) {
        k = static_cast<long long>(std::ceil((t - ev.offset) / ev.period));
        if (k > 0 && SameTime(ev.offset + static_cast<double>(k - 1) * ev.period, t)) --k;
      }
      SetNext(i, k);
    }
    // Initialization events: unrestricted, then discrete, as at any event time.
    for (const EventEntry& e : plan_.initialization_events)
      if (e.spec.kind == EventKind::kUnrestrictedUpdate) RunUnrestricted(e);
    bool any_discrete = false;
    s_.xd_next = s_.xd;
    for (const EventEntry& e : plan_.initialization_events)
      if (e.spec.kind == EventKind::kDiscreteUpdate) {
        RunDiscrete(e);
        any_discrete = true;
      }
    if (any_discrete) CommitDiscrete();
    for (const EventEntry& e : plan_.initialization_events)
      if (e.spec.kind == EventKind::kPublish) RunPublish(e);
    if (plan_.num_xc > 0) {
      CreateIntegrator();
    } else if (!plan_.witnesses.empty()) {
      // The integrator's root finder locates witnesses: without one they would never fire.
      const WitnessEntry& w = plan_.witnesses.front();
      throw DiagramError(
          "system '" + plan_.entries[w.entry].leaf->name() + "' declares the witness '" +
          LeafSystemAttorney::witnesses(*plan_.entries[w.entry].leaf)[w.witness].name +
          "', but the diagram has no continuous state, so nothing would locate its crossings: "
          "add a continuous state (an Integrator of a constant is a clock) or use a periodic "
          "event");
    }
    seen_changes_ = s_.external_changes;
    next_jump_ = NextJumpAfter(s_.time);
    // Periodic publishes due at the start time, before that time's updates, as at any event time.
    PublishDueAt(s_.time);
    PublishPerStep();
    initialized_ = true;
  }

  void AdvanceTo(double t_final) {
    if (!initialized_) Initialize();
    steps_this_advance_ = 0;
    terminated_ = false;
    if (std::isnan(t_final) || t_final < s_.time)
      throw DiagramError("AdvanceTo(" + std::to_string(t_final) +
                         "): the simulation is already at t = " + std::to_string(s_.time));
    if (MonitorSaysStop()) return;
    // The user may have changed the time or a source's parameters: its next jump with them.
    if (s_.external_changes != seen_changes_) next_jump_ = NextJumpAfter(s_.time);
    for (;;) {
      // Updates due at t_final itself wait for the next call, so that AdvanceTo(t1) then
      // AdvanceTo(t2) is the same as AdvanceTo(t2).
      if (s_.time >= t_final || SameTime(s_.time, t_final)) break;
      HandleUpdatesDueNow();
      HandleJumpDueNow();
      if (MonitorSaysStop()) break;
      double t_next = std::min(t_final, NextTime(/*publish=*/false));
      if (integrator_) {
        // A segment ends at the next jump; its last evaluations see the jump's left side.
        t_next = std::min(t_next, next_jump_);
        hooks_.left_limit_at = t_next == next_jump_ ? t_next : kInfinity;
        Integrate(t_next);
        if (terminated_) break;
      } else {
        const double t = std::min(t_next, NextTime(/*publish=*/true));
        s_.time = t;
        s_.TimeOrContinuousStateChanged();
        PublishDueAt(t);
        PublishPerStep();
        if (MonitorSaysStop()) break;
      }
    }
  }

  bool has_integrator() const { return integrator_ != nullptr; }
  bool terminated() const { return terminated_; }

  SimulatorStatistics Statistics() const {
    SimulatorStatistics s = stats_;
    if (integrator_) integrator_->AddStatistics(&s);
    return s;
  }
  SimulatorStatistics stats_;

 private:
  void SetNext(size_t i, long long k) {
    const EventSpec& ev = plan_.periodic_events[i].spec;
    next_k_[i] = k;
    // offset + k * period, never accumulated: no drift over any number of periods.
    next_time_[i] = ev.offset + static_cast<double>(k) * ev.period;
  }

  // The earliest pending periodic event: updates only, or publishes only.
  double NextTime(bool publish) const {
    double t = kInfinity;
    for (size_t i = 0; i < next_time_.size(); ++i)
      if ((plan_.periodic_events[i].spec.kind == EventKind::kPublish) == publish)
        t = std::min(t, next_time_[i]);
    return t;
  }

  // The earliest jump strictly after t of a source the derivatives or witnesses read; kInfinity
  // without an integrator (nothing to stop) or without such sources (the plan lists none).
  double NextJumpAfter(double t) const {
    double next = kInfinity;
    if (!integrator_) return next;
    for (int e : plan_.discontinuity_entries) {
      const DiscontinuityCalc& calc =
          LeafSystemAttorney::discontinuity_calc(*plan_.entries[e].leaf);
      const Context& view = *s_.views[e];
      double t_jump = calc(view, t);
      // A jump within rounding of t is t's own (already behind us): ask for the one after it.
      while (t_jump > t && t_jump < kInfinity && SameTime(t_jump, t)) {
        const double after = calc(view, t_jump);
        if (!(after > t_jump)) BadJump(e, t_jump, after);
        t_jump = after;
      }
      if (!(t_jump > t)) BadJump(e, t, t_jump);
      next = std::min(next, t_jump);
    }
    return next;
  }

  [[noreturn]] void BadJump(int entry, double t, double answer) const {
    std::ostringstream msg;
    msg << "system '" << plan_.entries[entry].system->path()
        << "': its next discontinuity after t = " << FormatNumber(t) << " is "
        << FormatNumber(answer) << ", not a later time (return kInfinity for none)";
    throw SimulationError(msg.str());
  }

  // At a declared jump the solver restarts, so that no step straddles it.
  void HandleJumpDueNow() {
    if (plan_.discontinuity_entries.empty()) return;
    if (next_jump_ > s_.time && !SameTime(next_jump_, s_.time)) return;
    needs_restart_ = true;
    next_jump_ = NextJumpAfter(s_.time);
  }

  void CreateIntegrator() {
    if (SUNContext_Create(nullptr, &sunctx_) != 0)
      throw SimulationError("SUNContext_Create failed");
    y_ = N_VMake_Serial(plan_.num_xc, s_.xc.data(), sunctx_);
    UseFastSerialKernels(y_);  // before the solver clones its work vectors from y_
    scratch_ = N_VNew_Serial(plan_.num_xc, sunctx_);
    std::vector<int> directions;
    for (const WitnessEntry& w : plan_.witnesses) {
      switch (LeafSystemAttorney::witnesses(*plan_.entries[w.entry].leaf)[w.witness].direction) {
        case WitnessDirection::kRising:
          directions.push_back(1);
          break;
        case WitnessDirection::kFalling:
          directions.push_back(-1);
          break;
        case WitnessDirection::kCrossing:
          directions.push_back(0);
          break;
      }
    }
    const bool jacobian =
        plan_.entries[0].leaf != nullptr &&
        static_cast<bool>(LeafSystemAttorney::jacobian_calc(*plan_.entries[0].leaf));
    integrator_ = MakeOdeSolver(config_, &hooks_, y_, sunctx_, s_.time, directions, jacobian);
  }

  void Integrate(double t_next) {
    while (s_.time < t_next && !SameTime(s_.time, t_next)) {
      if (config_.max_steps > 0 && ++steps_this_advance_ > config_.max_steps)
        Fail("it took more than max_steps = " + std::to_string(config_.max_steps) +
             " steps in one AdvanceTo");
      if (s_.external_changes != seen_changes_ || needs_restart_) {
        integrator_->Restart(s_.time);
        ++stats_.integrator_restarts;
        needs_restart_ = false;
        seen_changes_ = s_.external_changes;
      }
      const double t_prev = s_.time;
      double t = t_prev;
      const OdeSolver::Outcome outcome = integrator_->Step(t_next, &t);
      if (hooks_.error) {
        std::exception_ptr e = hooks_.error;
        hooks_.error = nullptr;
        std::rethrow_exception(e);
      }
      if (outcome == OdeSolver::kFailed) Fail(integrator_->last_error());
      const double t_new = (outcome == OdeSolver::kStopTime) ? t_next : t;
      // The solver's last stage may have been at exactly this time (a Runge-Kutta step's c = 1):
      // then the time-only outputs it computed stay current.
      if (t_new == s_.time) {
        s_.ContinuousStateChanged();
      } else {
        s_.time = t_new;
        s_.TimeOrContinuousStateChanged();
      }
      PublishInside(t_prev, s_.time);
      PublishDueAt(s_.time);
      PublishPerStep();
      if (outcome == OdeSolver::kRoot) HandleWitnesses();
      if (MonitorSaysStop()) return;
    }
  }

  bool MonitorSaysStop() {
    if (*monitor_ && (*monitor_)(*s_.views[0])) terminated_ = true;
    return terminated_;
  }

  [[noreturn]] void Fail(const std::string& why) const {
    std::ostringstream msg;
    msg << "integrator '" << config_.integrator << "' failed at t = " << s_.time << ": " << why
        << ". State:";
    int shown = 0;
    for (int e : plan_.derivative_entries) {
      const SubsystemEntry& entry = plan_.entries[e];
      if (++shown > 20) {
        msg << " ...";
        break;
      }
      msg << ' ' << entry.system->path() << " = [";
      for (int k = 0; k < entry.xc.size; ++k) msg << (k ? ", " : "") << s_.xc[entry.xc.offset + k];
      msg << "]";
    }
    msg << ". Try a smaller max_step, looser tolerances or the stiff integrator cvode-bdf.";
    throw SimulationError(msg.str());
  }

  void HandleUpdatesDueNow() {
    const double t = s_.time;
    bool any_discrete = false;
    for (size_t i = 0; i < next_time_.size(); ++i) {
      const EventEntry& e = plan_.periodic_events[i];
      if (e.spec.kind == EventKind::kUnrestrictedUpdate && SameTime(next_time_[i], t)) {
        RunUnrestricted(e);
        SetNext(i, next_k_[i] + 1);
      }
    }
    for (size_t i = 0; i < next_time_.size(); ++i) {
      const EventEntry& e = plan_.periodic_events[i];
      if (e.spec.kind == EventKind::kDiscreteUpdate && SameTime(next_time_[i], t)) {
        if (!any_discrete) s_.xd_next = s_.xd;
        any_discrete = true;
        RunDiscrete(e);
        SetNext(i, next_k_[i] + 1);
      }
    }
    if (any_discrete) CommitDiscrete();
  }

  void RunDiscrete(const EventEntry& e) {
    const SubsystemEntry& entry = plan_.entries[e.entry];
    DiscreteValues next(s_.xd_next.data(), &entry.xd_groups);
    LeafSystemAttorney::discrete_handler(*entry.leaf, e.spec.handler)(*s_.views[e.entry], &next);
    ++stats_.discrete_updates;
  }

  // All discrete updates at one time read the old state; the new one takes effect together.
  void CommitDiscrete() {
    if (s_.xd_next == s_.xd) return;
    for (const Range& r : plan_.dynamics_xd)
      if (s_.xd_next.segment(r.offset, r.size) != s_.xd.segment(r.offset, r.size))
        needs_restart_ = true;  // the derivatives or a witness can see this change
    s_.xd.swap(s_.xd_next);
    s_.DiscreteStateChanged();
  }

  void RunUnrestricted(const EventEntry& e) { RunUnrestricted(e.entry, e.spec.handler); }
  void RunUnrestricted(int entry_index, int handler) {
    const SubsystemEntry& entry = plan_.entries[entry_index];
    Context& view = *s_.views[entry_index];
    State state(&view);
    LeafSystemAttorney::unrestricted_handler(*entry.leaf, handler)(view, &state);
    ++stats_.unrestricted_updates;
  }

  void RunPublish(const EventEntry& e) {
    LeafSystemAttorney::publish_handler(*plan_.entries[e.entry].leaf,
                                        e.spec.handler)(*s_.views[e.entry]);
    ++stats_.publishes;
  }

  void PublishPerStep() {
    for (const EventEntry& e : plan_.per_step_events) RunPublish(e);
  }

  void PublishDueAt(double t) {
    for (size_t i = 0; i < next_time_.size(); ++i) {
      const EventEntry& e = plan_.periodic_events[i];
      if (e.spec.kind == EventKind::kPublish && SameTime(next_time_[i], t)) {
        RunPublish(e);
        SetNext(i, next_k_[i] + 1);
      }
    }
  }

  // Periodic publishes strictly inside the step just taken see the solver's dense output.
  void PublishInside(double t_prev, double t) {
    for (;;) {
      const double tp = NextTime(/*publish=*/true);
      if (!(tp > t_prev && tp < t) || SameTime(tp, t)) return;
      integrator_->Interpolate(tp, scratch_);
      const double saved_time = s_.time;
      s_.xc_active = N_VGetArrayPointer(scratch_);
      s_.time = tp;
      s_.TimeOrContinuousStateChanged();
      try {
        PublishDueAt(tp);
      } catch (...) {
        s_.xc_active = s_.xc.data();
        s_.time = saved_time;
        s_.TimeOrContinuousStateChanged();
        throw;
      }
      s_.xc_active = s_.xc.data();
      s_.time = saved_time;
      s_.TimeOrContinuousStateChanged();
    }
  }

  void HandleWitnesses() {
    integrator_->RootsFound(roots_.data());
    for (size_t i = 0; i < plan_.witnesses.size(); ++i) {
      if (roots_[i] == 0) continue;
      ++stats_.witness_triggers;
      const WitnessEntry& w = plan_.witnesses[i];
      const int handler =
          LeafSystemAttorney::witnesses(*plan_.entries[w.entry].leaf)[w.witness].handler;
      if (handler >= 0) RunUnrestricted(w.entry, handler);
    }
  }

  ContextStorage& s_;
  const Plan& plan_;
  SimulatorConfig config_;
  SolverHooks hooks_;
  SUNContext sunctx_ = nullptr;
  N_Vector y_ = nullptr;
  N_Vector scratch_ = nullptr;
  std::unique_ptr<OdeSolver> integrator_;
  std::vector<long long> next_k_;
  std::vector<double> next_time_;
  std::vector<int> roots_;
  double next_jump_ = kInfinity;  ///< of plan_.discontinuity_entries, after the current time
  std::uint64_t seen_changes_ = 0;
  bool needs_restart_ = false;
  long steps_this_advance_ = 0;
  bool initialized_ = false;
  const std::function<bool(const Context&)>* monitor_;  ///< the Simulator's, may be empty
  bool terminated_ = false;
};

Simulator::Simulator(const System& system, std::unique_ptr<Context> context, SimulatorConfig config)
    : system_(system), context_(std::move(context)), config_(std::move(config)) {
  if (!context_) context_ = system_.CreateDefaultContext();
  if (&context_->system() != &system_ || !context_->is_root())
    throw DiagramError("Simulator: the context does not belong to system '" + system_.name() + "'");
  impl_ = std::make_unique<Impl>(*context_, config_, &monitor_);
}

Simulator::~Simulator() = default;

void Simulator::set_config(const SimulatorConfig& config) {
  if (has_integrator()) throw DiagramError("Simulator::set_config after Initialize");
  config_ = config;
  impl_ = std::make_unique<Impl>(*context_, config_, &monitor_);
}

void Simulator::Initialize() {
  WallClock clock(&impl_->stats_.wall_time);
  impl_->Initialize();
}

void Simulator::AdvanceTo(double t) {
  WallClock clock(&impl_->stats_.wall_time);
  impl_->AdvanceTo(t);
}

const SimulatorStatistics& Simulator::statistics() const {
  statistics_ = impl_->Statistics();
  return statistics_;
}

bool Simulator::has_integrator() const { return impl_->has_integrator(); }

void Simulator::set_monitor(std::function<bool(const Context&)> monitor) {
  monitor_ = std::move(monitor);
}

bool Simulator::reached_termination() const { return impl_->terminated(); }

}  // namespace handsim
