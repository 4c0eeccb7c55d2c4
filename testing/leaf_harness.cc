#include "testing/leaf_harness.h"

#include <cmath>

#include "blocks/continuous/integrator.h"
#include "blocks/sinks/logger.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"

namespace handsim::testing {
namespace {

// u(t) from a script, for one input of the leaf under test.
class ScriptedInput final : public LeafSystem {
 public:
  ScriptedInput(LeafHarness::InputScript script, int size, std::string port)
      : script_(std::move(script)), port_(std::move(port)) {
    DeclareVectorOutputPort("y", size, &ScriptedInput::Calc, DependsOn::NoInputs());
  }

 private:
  void Calc(const Context& context, VectorView y) const {
    const Vector u = script_(context.get_time());
    if (u.size() != y.size())
      throw DiagramError("LeafHarness: the script of input '" + port_ + "' returned " +
                         std::to_string(u.size()) +
                         " values at t = " + std::to_string(context.get_time()) +
                         "; the port has " + std::to_string(y.size()));
    y = u;
  }
  LeafHarness::InputScript script_;
  std::string port_;
};

}  // namespace

LeafHarness::LeafHarness(std::unique_ptr<LeafSystem> leaf) : owned_(std::move(leaf)) {
  if (owned_ == nullptr) throw DiagramError("LeafHarness: no leaf given");
  leaf_ = owned_.get();
  scripts_.resize(static_cast<std::size_t>(leaf_->num_input_ports()));
}

LeafHarness::LeafHarness(LeafHarness&&) noexcept = default;
LeafHarness& LeafHarness::operator=(LeafHarness&&) noexcept = default;
LeafHarness::~LeafHarness() = default;

SimulatorConfig LeafHarness::WithSampledCheck() {
  SimulatorConfig config;
  config.check_sampled_outputs = true;
  return config;
}

const InputPort& LeafHarness::VectorInput(std::string_view port) const {
  if (diagram_ != nullptr)
    throw DiagramError("LeafHarness: set the inputs of '" + leaf_->name() +
                       "' before the first Run");
  const InputPort& input = leaf_->get_input_port(port);  // names the ports there are
  if (!input.is_vector())
    throw DiagramError("LeafHarness drives vector inputs only; input '" + input.FullName() +
                       "' is " + input.Describe());
  return input;
}

LeafHarness& LeafHarness::SetInput(std::string_view port, const Vector& value) {
  const InputPort& input = VectorInput(port);
  if (value.size() != input.size())
    throw DiagramError("LeafHarness: input '" + input.FullName() + "' has size " +
                       std::to_string(input.size()) + "; the value given has " +
                       std::to_string(value.size()));
  scripts_[static_cast<std::size_t>(input.index().value())] = [value](double) { return value; };
  return *this;
}

LeafHarness& LeafHarness::SetInputScript(std::string_view port, InputScript script) {
  const InputPort& input = VectorInput(port);
  if (!script) throw DiagramError("LeafHarness: empty script for input '" + input.FullName() + "'");
  scripts_[static_cast<std::size_t>(input.index().value())] = std::move(script);
  return *this;
}

void LeafHarness::Build() {
  // Every input checked before the leaf moves into the builder: a failed Build keeps it.
  for (int j = 0; j < leaf_->num_input_ports(); ++j) {
    const InputPort& input = leaf_->get_input_port(j);
    if (!input.is_vector())
      throw DiagramError("LeafHarness drives vector inputs only; input '" + input.FullName() +
                         "' is " + input.Describe());
    if (!scripts_[static_cast<std::size_t>(j)])
      throw DiagramError("LeafHarness: input '" + input.FullName() +
                         "' has no value: give it one with SetInput");
  }
  DiagramBuilder builder;
  const LeafSystem& leaf = *builder.AddSystem(std::move(owned_));
  for (int j = 0; j < leaf.num_input_ports(); ++j) {
    const InputPort& input = leaf.get_input_port(j);
    auto* source = builder.AddNamedSystem<ScriptedInput>("input_" + input.name(),
                                                         scripts_[static_cast<std::size_t>(j)],
                                                         input.size(), input.FullName());
    builder.Connect(source->get_output_port(), input);
  }
  std::vector<Logger::Input> logged;
  std::vector<const OutputPort*> outputs;
  for (int p = 0; p < leaf.num_output_ports(); ++p) {
    const OutputPort& output = leaf.get_output_port(p);
    if (!output.is_vector()) continue;
    logged.push_back({output.name(), output.size()});
    outputs.push_back(&output);
  }
  if (!outputs.empty()) {
    logger_ = builder.AddNamedSystem<Logger>("logger", logged, period_);
    for (size_t k = 0; k < outputs.size(); ++k) {
      builder.Connect(*outputs[k], logger_->get_input_port(static_cast<int>(k)));
      // Unlogged integrals of every output: derivative evaluations then read each output, so
      // that the sampled-output check covers leaves without continuous state too.
      auto* probe = builder.AddNamedSystem<Integrator>("integral_of_" + outputs[k]->name(),
                                                       outputs[k]->size());
      builder.Connect(*outputs[k], probe->get_input_port());
    }
  }
  diagram_ = builder.Build("harness");
}

SignalLog LeafHarness::Run(double t_final, double period, SimulatorConfig config) {
  if (!(t_final >= 0) || !std::isfinite(t_final))
    throw DiagramError("LeafHarness::Run: t_final must be a finite time >= 0 [s]");
  if (diagram_ == nullptr) {
    period_ = period;
    Build();
  } else if (period != period_) {
    throw DiagramError("LeafHarness::Run: the log period is fixed by the first Run (" +
                       std::to_string(period_) + " s)");
  }
  Simulator simulator(*diagram_, nullptr, config);
  simulator.AdvanceTo(t_final);
  if (logger_ == nullptr) return {};
  return logger_->GetLog(simulator.get_context());
}

double MaxDeviation(const SignalLog& log, std::string_view column,
                    const std::function<double(double)>& expected) {
  const int c = log.ColumnIndex(column);
  double worst = 0;
  for (int r = 0; r < log.rows(); ++r)
    worst = std::max(worst, std::abs(log.value(r, c) - expected(log.times[r])));
  return worst;
}

}  // namespace handsim::testing
