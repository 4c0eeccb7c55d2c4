// Simulator: advances a System's Context through time. Continuous state is integrated by a
// SUNDIALS solver chosen by name; periodic events stop the integrator exactly at their times;
// witness functions are located by the solver's root finder; the integrator restarts only after
// an event that changed the state. A system with no continuous state needs no integrator.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "framework/context.h"
#include "framework/simulator_config.h"
#include "framework/system.h"

namespace handsim {

struct SimulatorStatistics {
  long steps = 0;                     ///< integrator steps taken
  long rhs_evaluations = 0;           ///< right-hand-side evaluations by the integrator
  long jacobian_rhs_evaluations = 0;  ///< of which for finite-difference Jacobians
  long jacobian_evaluations = 0;
  long root_evaluations = 0;      ///< witness (root function) evaluations
  long discrete_updates = 0;      ///< discrete-update events handled
  long unrestricted_updates = 0;  ///< unrestricted updates and witness resets handled
  long publishes = 0;             ///< publish events handled
  long witness_triggers = 0;      ///< zero crossings located
  long integrator_restarts = 0;   ///< re-initialisations after a state change
  double wall_time = 0;           ///< seconds spent in Initialize and AdvanceTo
};

class Simulator {
 public:
  /// Simulates `system` (which must outlive the Simulator) from `context`, or from a default
  /// context when none is given.
  explicit Simulator(const System& system, std::unique_ptr<Context> context = nullptr,
                     SimulatorConfig config = {});
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// Runs initialization events and the first publish; AdvanceTo calls it if needed.
  void Initialize();
  /// Advances to time `t` exactly. Updates due at `t` itself run at the start of the next call.
  /// With a monitor (set_monitor) it returns earlier, at the first time the monitor says stop.
  void AdvanceTo(double t);
  /// A stop condition, checked after every integrator step and after the updates of every event
  /// time: when it returns true, AdvanceTo returns at the current time and reached_termination()
  /// is true (later AdvanceTo calls return at once while it still says stop). Use it to end a run
  /// when its task is done instead of simulating to a fixed time. It must not change the
  /// context; an exception from it propagates out of AdvanceTo. An empty function removes it.
  void set_monitor(std::function<bool(const Context&)> monitor);
  /// True when the last AdvanceTo returned because the monitor said stop.
  bool reached_termination() const;

  const Context& get_context() const { return *context_; }
  /// Changing the state here between AdvanceTo calls is allowed: the integrator restarts.
  Context& get_mutable_context() { return *context_; }
  const SimulatorConfig& config() const { return config_; }
  /// Only before Initialize().
  void set_config(const SimulatorConfig& config);
  const SimulatorStatistics& statistics() const;
  /// True when the system has continuous state and an integrator was created.
  bool has_integrator() const;

 private:
  class Impl;
  const System& system_;
  std::unique_ptr<Context> context_;
  SimulatorConfig config_;
  std::unique_ptr<Impl> impl_;
  std::function<bool(const Context&)> monitor_;
  mutable SimulatorStatistics statistics_;
};

}  // namespace handsim
