// LeafHarness: one leaf simulated on its own, for unit tests of a user's block (as Drake's
// systems/framework/test_utilities): its vector inputs driven by constants or functions of time,
// every vector output logged, the whole run under the sampled-output check. Every output also
// feeds an integrator that is not logged, so that the integrator's derivative evaluations read
// it: the sampled-output check then covers discrete blocks without continuous state too.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "blocks/sinks/signal_log.h"
#include "framework/diagram.h"
#include "framework/leaf_system.h"
#include "framework/simulator_config.h"

namespace handsim {
class Logger;
}

namespace handsim::testing {

class LeafHarness {
 public:
  /// u(t) for one input port: a vector of the port's size at time t [s].
  using InputScript = std::function<Vector(double)>;

  /// Takes the leaf under test; `Make<MyBlock>(args...)` constructs it in place.
  explicit LeafHarness(std::unique_ptr<LeafSystem> leaf);
  template <class T, class... Args>
  static LeafHarness Make(Args&&... args) {
    return LeafHarness(std::make_unique<T>(std::forward<Args>(args)...));
  }
  LeafHarness(LeafHarness&&) noexcept;
  LeafHarness& operator=(LeafHarness&&) noexcept;
  ~LeafHarness();

  /// The leaf under test (owned by the harness).
  const LeafSystem& leaf() const { return *leaf_; }

  /// Drives input `port` with a constant value (SetInput), or with u(t) (SetInputScript). Every
  /// vector input needs one, before the first Run; an unknown port, a wrong size or an abstract
  /// port is a DiagramError naming it.
  LeafHarness& SetInput(std::string_view port, const Vector& value);
  LeafHarness& SetInputScript(std::string_view port, InputScript script);

  /// Simulates from t = 0 to `t_final` [s] with `config`, logging every vector output each
  /// `period` s (0: after every integrator step and event). Columns are the output ports' names,
  /// "name[i]" for sizes above 1. The sampled-output check is on unless `config` turns it off:
  /// an output declared DependsOn::Sampled() that reads the time or the continuous state fails
  /// the run with a SimulationError naming it. Each Run starts from the leaf's default context.
  SignalLog Run(double t_final, double period, SimulatorConfig config = WithSampledCheck());

  /// A default SimulatorConfig with the sampled-output check on.
  static SimulatorConfig WithSampledCheck();

 private:
  void Build();
  const InputPort& VectorInput(std::string_view port) const;

  std::unique_ptr<LeafSystem> owned_;  ///< until Build() moves it into the diagram
  const LeafSystem* leaf_ = nullptr;
  std::vector<InputScript> scripts_;  ///< per input port; empty: not set
  std::unique_ptr<Diagram> diagram_;
  const Logger* logger_ = nullptr;
  double period_ = 0;  ///< [s] of the log, fixed by the first Run
};

/// The largest |log(column) - expected(t)| over the log's rows: for comparing a run with a
/// closed-form response. Throws DiagramError listing the columns if `column` is not one.
double MaxDeviation(const SignalLog& log, std::string_view column,
                    const std::function<double(double)>& expected);

}  // namespace handsim::testing
