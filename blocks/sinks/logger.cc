#include "blocks/sinks/logger.h"

#include <cmath>
#include <set>

#include "framework/check.h"

namespace handsim {

namespace {

std::vector<std::string> ColumnNames(const std::vector<Logger::Input>& inputs) {
  std::vector<std::string> columns;
  for (const Logger::Input& in : inputs) {
    if (in.size == 1) {
      columns.push_back(in.name);
    } else {
      for (int i = 0; i < in.size; ++i) columns.push_back(in.name + "[" + std::to_string(i) + "]");
    }
  }
  return columns;
}

}  // namespace

Logger::Logger(std::vector<Input> inputs, double period, double offset) : period_(period) {
  if (inputs.empty()) throw DiagramError("Logger: needs at least one input to log");
  std::set<std::string> port_names;
  for (const Input& in : inputs) {
    if (in.name.empty()) throw DiagramError("Logger: an input needs a non-empty name");
    if (in.size < 1)
      throw DiagramError("Logger: input '" + in.name + "' has size " + std::to_string(in.size) +
                         "; the size must be >= 1");
    if (!port_names.insert(in.name).second)
      throw DiagramError("Logger: two inputs are named '" + in.name +
                         "'; the input names must be unique");
  }
  HANDSIM_THROW_UNLESS(
      std::isfinite(period) && period >= 0, *this,
      "period must be finite and >= 0 s (0 logs every step), got " + FormatNumber(period));
  HANDSIM_THROW_UNLESS(
      std::isfinite(offset) && offset >= 0 && !(period == 0 && offset != 0), *this,
      "offset must be finite and >= 0 s, and 0 when period is 0; got " + FormatNumber(offset));
  columns_ = ColumnNames(inputs);
  // Input "a" of size 1 and input "a[0]" would give two columns of one name.
  std::set<std::string> column_names;
  for (const std::string& c : columns_)
    if (!column_names.insert(c).second)
      throw DiagramError("Logger: two columns are named '" + c +
                         "'; rename the inputs so that the column names are unique");

  for (const Input& in : inputs) DeclareVectorInputPort(in.name, in.size);
  SignalLog initial;
  initial.columns = columns_;
  record_ = DeclareRecord(std::move(initial));
  if (period > 0) {
    DeclarePeriodicPublishEvent(period, offset, &Logger::Log);
  } else {
    DeclarePerStepPublishEvent(&Logger::Log);
  }
}

SignalLog& Logger::MutableLog(const Context& context) const {
  const Context& own = (&context.system() == this) ? context : context.GetSubsystemContext(*this);
  return own.get_mutable_record<SignalLog>(record_);
}

const SignalLog& Logger::GetLog(const Context& context) const { return MutableLog(context); }

void Logger::Clear(Context* context) const { MutableLog(*context).Clear(); }

void Logger::Reserve(Context* context, int rows) const { MutableLog(*context).Reserve(rows); }

void Logger::WriteCsv(const Context& context, const std::string& path) const {
  GetLog(context).WriteCsv(path);
}

void Logger::LogNow(const Context& context) const {
  Log((&context.system() == this) ? context : context.GetSubsystemContext(*this));
}

// Appends one row; allocates only when the log outgrows its capacity (see Reserve).
void Logger::Log(const Context& context) const {
  SignalLog& log = context.get_mutable_record<SignalLog>(record_);
  log.times.push_back(context.get_time());
  for (int i = 0; i < num_input_ports(); ++i) {
    const ConstVectorView u = EvalVectorInput(context, InputPortIndex(i));
    log.values.insert(log.values.end(), u.data(), u.data() + u.size());
  }
}

Logger* LogOutputs(DiagramBuilder& builder, const std::vector<const OutputPort*>& ports,
                   double period, std::string name, std::vector<std::string> names) {
  if (ports.empty()) throw DiagramError("LogOutputs: no ports to log");
  if (!names.empty() && names.size() != ports.size())
    throw DiagramError("LogOutputs: " + std::to_string(names.size()) + " names for " +
                       std::to_string(ports.size()) + " ports; give one name per port or none");
  std::vector<Logger::Input> inputs;
  for (size_t i = 0; i < ports.size(); ++i) {
    const OutputPort* port = ports[i];
    if (port == nullptr) throw DiagramError("LogOutputs: port " + std::to_string(i) + " is null");
    if (!port->is_vector())
      throw DiagramError("LogOutputs: port '" + port->FullName() + "' carries " + port->Describe() +
                         "; only vector ports can be logged");
    std::string column = names.empty() ? port->FullName() : names[i];
    for (const Logger::Input& earlier : inputs)
      if (earlier.name == column)
        throw DiagramError("LogOutputs: two logged ports are both called '" + column +
                           "'; name their systems before logging them, or pass `names`");
    inputs.push_back({std::move(column), port->size()});
  }
  Logger* logger = builder.AddNamedSystem<Logger>(std::move(name), std::move(inputs), period);
  for (size_t i = 0; i < ports.size(); ++i)
    builder.Connect(*ports[i], logger->get_input_port(static_cast<int>(i)));
  return logger;
}

}  // namespace handsim
