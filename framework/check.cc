#include "framework/check.h"

#include <charconv>

#include "framework/system.h"
#include "framework/types.h"

namespace handsim {

std::string FormatNumber(double value) {
  char buffer[32];  // the longest shortest form, "-2.2250738585072014e-308", has 24 characters
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, r.ptr);
}

void ThrowDiagramError(const System& who, std::string_view message) {
  // Both the path (which instance) and the type (which block), once the system has a name.
  const std::string path = who.path();
  ThrowDiagramError(path.empty() ? who.GetSystemType() : path + " (" + who.GetSystemType() + ")",
                    message);
}

void ThrowDiagramError(std::string_view who, std::string_view message) {
  throw DiagramError(std::string(who) + ": " + std::string(message));
}

}  // namespace handsim
