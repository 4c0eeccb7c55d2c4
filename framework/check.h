// The one argument check and the one number format of every block's error messages, so that
// blocks need no private helpers: HANDSIM_THROW_UNLESS(condition, who, message) as Drake's
// DRAKE_THROW_UNLESS, and FormatNumber, which prints the shortest text that reads back as the
// same double (std::to_string(1e-7) would print 0.000000).
#pragma once

#include <string>
#include <string_view>

namespace handsim {

class System;

/// The shortest decimal text that parses back to exactly `value` (std::to_chars): "0.1", "1e-07",
/// "3", "-2.5", "inf", "-inf", "nan".
std::string FormatNumber(double value);

/// Throws DiagramError("<who>: <message>"). For a System, `who` is "<path> (<C++ type>)", or the
/// type alone while it has no name yet (inside its constructor).
[[noreturn]] void ThrowDiagramError(const System& who, std::string_view message);
[[noreturn]] void ThrowDiagramError(std::string_view who, std::string_view message);

}  // namespace handsim

/// Throws DiagramError("<who>: <message>") unless `condition` holds. `who` is a System (usually
/// *this) or a name; `message` (a std::string expression) is only built when the check fails.
#define HANDSIM_THROW_UNLESS(condition, who, message) \
  do {                                                \
    if (!(condition)) [[unlikely]]                    \
      ::handsim::ThrowDiagramError((who), (message)); \
  } while (false)
