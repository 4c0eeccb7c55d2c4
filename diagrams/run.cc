#include "diagrams/run.h"

#include "framework/diagram_builder.h"

namespace handsim {

PreparedDiagram::PreparedDiagram(const DiagramEntry& entry) : entry_(entry) {
  std::unique_ptr<Diagram> model = entry_.build();
  if (model->name().empty()) model->set_name(entry_.name);
  if (model->num_output_ports() == 0)
    throw DiagramError("diagram '" + entry_.name + "' exports no outputs: nothing to log");
  DiagramBuilder builder;
  model_ = builder.AddSystem(std::move(model));
  std::vector<const OutputPort*> ports;
  std::vector<std::string> names;
  for (int i = 0; i < model_->num_output_ports(); ++i) {
    ports.push_back(&model_->get_output_port(i));
    names.push_back(model_->get_output_port(i).name());
  }
  logger_ = LogOutputs(builder, ports, entry_.log_period, "logger", names);
  root_ = builder.Build(entry_.name + "_run");
  // Paths are relative to the model: "plant.mass", not "mass_spring_pid.plant.mass".
  parameters_ = ListParameters(*model_);
  if (!entry_.stop.output.empty()) {
    for (int i = 0; i < model_->num_output_ports(); ++i)
      if (model_->get_output_port(i).name() == entry_.stop.output) stop_output_ = i;
    if (stop_output_ < 0 || !model_->get_output_port(stop_output_).is_vector() ||
        model_->get_output_port(stop_output_).size() != 1)
      throw DiagramError("diagram '" + entry_.name + "': the stop condition's output '" +
                         entry_.stop.output + "' is not an exported output of size 1");
  }
}

RunRequest PreparedDiagram::DefaultRequest() const {
  RunRequest r;
  r.t_final = entry_.duration;
  r.simulator = entry_.simulator;
  return r;
}

RunResult PreparedDiagram::Run(const RunRequest& request) const {
  RunResult result;
  auto context = root_->CreateDefaultContext();
  ApplyParameters(parameters_, request.parameters, context.get());  // throws before running
  result.parameters = parameters_;
  for (const ParameterInfo& p : parameters_) {
    const Context& c = context->GetSubsystemContext(*p.system);
    result.parameter_values.push_back(c.get_numeric_parameter_matrix(p.index));
  }
  const double t_final = request.t_final > 0 ? request.t_final : entry_.duration;
  const Context* model_context = &context->GetSubsystemContext(*model_);
  Simulator simulator(*root_, std::move(context), request.simulator);
  const std::atomic<bool>* interrupt = request.interrupt;
  if (stop_output_ >= 0 && request.use_stop_condition) {
    const OutputPort& port = model_->get_output_port(stop_output_);
    const double at_least = entry_.stop.at_least;
    simulator.set_monitor([&port, model_context, at_least, interrupt](const Context&) {
      return (interrupt && interrupt->load(std::memory_order_relaxed)) ||
             port.Eval(*model_context)[0] >= at_least;
    });
  } else if (interrupt) {
    simulator.set_monitor(
        [interrupt](const Context&) { return interrupt->load(std::memory_order_relaxed); });
  }
  try {
    simulator.AdvanceTo(t_final);
    result.ok = true;
  } catch (const std::exception& e) {
    result.error = e.what();
  }
  result.statistics = simulator.statistics();
  result.t_reached = simulator.get_context().get_time();
  result.interrupted = interrupt && interrupt->load() && simulator.reached_termination();
  result.stopped = simulator.reached_termination() && !result.interrupted;
  // The stop falls between log times in general: the last row is the state it stopped in.
  if (simulator.reached_termination()) logger_->LogNow(simulator.get_context());
  result.log = logger_->GetLog(simulator.get_context());
  return result;
}

RunResult RunDefault(const DiagramRegistry& registry, const std::string& name) {
  const PreparedDiagram prepared(registry.Find(name));
  RunResult result = prepared.Run(prepared.DefaultRequest());
  if (!result.ok) throw SimulationError(name + ": " + result.error);
  return result;
}

}  // namespace handsim
