// Logger: records chosen vector signals at publish events -- periodically, or after every
// integrator step -- into a SignalLog kept per Context, for plots and CSV files. LogOutputs()
// adds one to a DiagramBuilder and names the columns after the logged ports.
#pragma once

#include <string>
#include <vector>

#include "blocks/sinks/signal_log.h"
#include "framework/diagram_builder.h"
#include "framework/leaf_system.h"

namespace handsim {

class Logger final : public LeafSystem {
 public:
  /// One vector input port per entry; the port is called `name`, and its columns are "name"
  /// (size 1) or "name[0]", "name[1]", ... (larger sizes).
  struct Input {
    std::string name;
    int size;
  };

  /// period > 0: logs at offset + k * period (a periodic publish; inside an integrator step the
  /// signals come from the solver's dense output). period == 0: logs after Initialize and after
  /// every integrator step and event time (a per-step publish); `offset` must then be 0.
  explicit Logger(std::vector<Input> inputs, double period = 0, double offset = 0);

  /// The log of `context`: the logger's own context, or any context containing it.
  const SignalLog& GetLog(const Context& context) const;
  /// Removes every row of the log in `context` (the columns and the capacity stay).
  void Clear(Context* context) const;
  /// Preallocates `rows` rows in the log of `context` so that logging them allocates nothing.
  void Reserve(Context* context, int rows) const;
  /// Appends a row for the current time of `context` (the logger's own context, or any context
  /// containing it): the final state of a run that ended between two log times (e.g. stopped by
  /// Simulator::set_monitor). At a time already logged it is a second row, the state after the
  /// updates of that time (a periodic log shows the state before them).
  void LogNow(const Context& context) const;
  /// Writes the log of `context` to `path` (see SignalLog::WriteCsv).
  void WriteCsv(const Context& context, const std::string& path) const;

  const std::vector<std::string>& columns() const { return columns_; }
  double period() const { return period_; }

 private:
  void Log(const Context& context) const;
  SignalLog& MutableLog(const Context& context) const;

  std::vector<std::string> columns_;
  double period_;
  RecordIndex record_;
};

/// Adds a Logger named `name` to `builder` and connects each of `ports` (vector outputs of
/// systems already added to `builder`) to it, in order. The columns are "<port.FullName()>" for
/// size-1 ports and "<port.FullName()>[i]" for larger ones -- e.g. "motor.angle" -- unless
/// `names` gives one name per port, which then replaces FullName().
Logger* LogOutputs(DiagramBuilder& builder, const std::vector<const OutputPort*>& ports,
                   double period = 0, std::string name = "logger",
                   std::vector<std::string> names = {});

}  // namespace handsim
