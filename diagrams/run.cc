#include "diagrams/run.h"

#include <chrono>
#include <sstream>

#include "framework/diagram_builder.h"

namespace handsim {

namespace {

using Clock = std::chrono::steady_clock;

// What ends a run besides t_final: the entry's stop condition, an interrupt, a wall-time limit;
// and the progress callback. Consulted after every step; the clock is read every 16th.
class RunMonitor {
 public:
  RunMonitor(const RunRequest& request, const OutputPort* stop_port, const Context* model_context,
             double stop_at_least)
      : request_(request),
        stop_port_(stop_port),
        model_context_(model_context),
        stop_at_least_(stop_at_least),
        start_(Clock::now()),
        next_progress_(start_ + Seconds(request.progress_interval)) {}

  bool needed() const {
    return stop_port_ || request_.interrupt || request_.timeout > 0 || request_.progress;
  }

  bool operator()(const Context& context) {
    if (request_.interrupt && request_.interrupt->load(std::memory_order_relaxed)) {
      interrupted_ = true;
      return true;
    }
    if ((request_.timeout > 0 || request_.progress) && (++calls_ & 15) == 0) {
      const Clock::time_point now = Clock::now();
      if (request_.timeout > 0 && now - start_ > Seconds(request_.timeout)) {
        timed_out_ = true;
        return true;
      }
      if (request_.progress && now >= next_progress_) {
        request_.progress(context.get_time());
        next_progress_ = now + Seconds(request_.progress_interval);
      }
    }
    return stop_port_ && stop_port_->Eval(*model_context_)[0] >= stop_at_least_;
  }

  bool interrupted() const { return interrupted_; }
  bool timed_out() const { return timed_out_; }

 private:
  static Clock::duration Seconds(double s) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  }
  const RunRequest& request_;
  const OutputPort* stop_port_;
  const Context* model_context_;
  double stop_at_least_;
  Clock::time_point start_, next_progress_;
  unsigned calls_ = 0;
  bool interrupted_ = false, timed_out_ = false;
};

}  // namespace

double EstimatedLogBytes(double t_final, double period, std::size_t columns) {
  if (!(period > 0)) return 0;
  return (t_final / period + 2) * static_cast<double>(columns + 1) * sizeof(double);
}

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
  const bool use_stop = stop_output_ >= 0 && request.use_stop_condition;
  auto monitor = std::make_shared<RunMonitor>(
      request, use_stop ? &model_->get_output_port(stop_output_) : nullptr, model_context,
      entry_.stop.at_least);
  if (monitor->needed()) simulator.set_monitor([monitor](const Context& c) { return (*monitor)(c); });
  try {
    simulator.AdvanceTo(t_final);
    result.ok = true;
  } catch (const std::exception& e) {
    result.error = e.what();
  }
  result.statistics = simulator.statistics();
  result.t_reached = simulator.get_context().get_time();
  result.interrupted = monitor->interrupted();
  result.timed_out = monitor->timed_out();
  result.stopped = simulator.reached_termination() && !result.interrupted && !result.timed_out;
  if (result.timed_out) {
    std::ostringstream m;
    m << "timed out: the wall-time limit of " << request.timeout << " s was reached at t = "
      << result.t_reached << " s of " << t_final << " s";
    result.ok = false;
    result.error = m.str();
  }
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
