#include "framework/parameter_paths.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "framework/diagram.h"

namespace handsim {

namespace {
void Collect(const System& system, const std::string& prefix, std::vector<ParameterInfo>* out) {
  if (system.is_diagram()) {
    const auto& d = static_cast<const Diagram&>(system);
    for (int i = 0; i < d.num_subsystems(); ++i) {
      const System& child = d.get_subsystem(i);
      Collect(child, prefix.empty() ? child.name() : prefix + "." + child.name(), out);
    }
    return;
  }
  for (int p = 0; p < system.num_parameters(); ++p) {
    const ParameterSpec& spec = system.get_parameter_spec(ParameterIndex(p));
    out->push_back(
        {prefix.empty() ? spec.name : prefix + "." + spec.name, &system, ParameterIndex(p), &spec});
  }
}

size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}
}  // namespace

std::vector<ParameterInfo> ListParameters(const System& root) {
  std::vector<ParameterInfo> out;
  // A leaf as root: its parameters are named without a prefix.
  Collect(root, "", &out);
  return out;
}

std::string ShortenForMessage(std::string_view text, std::size_t max_length) {
  if (text.size() <= max_length) return std::string(text);
  return std::string(text.substr(0, max_length)) + "... (" + std::to_string(text.size()) +
         " characters)";
}

std::vector<std::string> ClosestNames(std::string_view name,
                                      const std::vector<std::string>& candidates, int count) {
  std::vector<std::pair<size_t, std::string>> scored;
  for (const std::string& c : candidates) {
    // A candidate whose last component matches is close whatever its prefix.
    const size_t dot = c.rfind('.');
    const std::string_view last =
        dot == std::string::npos ? c : std::string_view(c).substr(dot + 1);
    const size_t d = std::min(EditDistance(name, c), EditDistance(name, last) + 1);
    scored.push_back({d, c});
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<std::string> out;
  for (size_t i = 0; i < scored.size() && static_cast<int>(i) < count; ++i)
    out.push_back(scored[i].second);
  return out;
}

const ParameterInfo& FindParameter(const std::vector<ParameterInfo>& parameters,
                                   std::string_view path) {
  for (const ParameterInfo& p : parameters)
    if (p.path == path) return p;
  std::vector<std::string> names;
  for (const ParameterInfo& p : parameters) names.push_back(p.path);
  std::string message = "unknown parameter '" + ShortenForMessage(path) + "'";
  const std::vector<std::string> closest = ClosestNames(path, names);
  if (closest.empty()) {
    message += "; this diagram has no parameters";
  } else {
    message += "; closest: ";
    for (size_t i = 0; i < closest.size(); ++i) message += (i ? ", " : "") + closest[i];
  }
  throw DiagramError(message);
}

void CheckParameterValue(const ParameterInfo& parameter, const Matrix& value) {
  const ParameterSpec& spec = *parameter.spec;
  const std::string what =
      "parameter '" + parameter.path + "' [" + spec.unit + "], range " + spec.RangeText() + ": ";
  if (value.rows() != spec.rows() || value.cols() != spec.cols()) {
    std::ostringstream m;
    m << what << "expects a " << spec.rows() << "x" << spec.cols() << " value, got " << value.rows()
      << "x" << value.cols();
    throw DiagramError(m.str());
  }
  for (Eigen::Index i = 0; i < value.size(); ++i) {
    const double x = value.data()[i];
    if (!spec.Contains(x)) {
      std::ostringstream m;
      m << what;
      // Which element: (row, column), counting from 0, as in the value's text.
      if (value.size() > 1) {
        const Eigen::Index r = i % value.rows(), c = i / value.rows();
        m << "element " << (value.cols() == 1 ? std::to_string(r)
                                               : "(" + std::to_string(r) + ", " +
                                                     std::to_string(c) + ")")
          << " = ";
      }
      m << x << " is " << (std::isnan(x) ? "not a number" : "out of range");
      throw DiagramError(m.str());
    }
  }
}

void ApplyParameters(const std::vector<ParameterInfo>& parameters,
                     const std::vector<ParameterAssignment>& assignments, Context* root_context) {
  std::vector<const ParameterInfo*> targets;
  for (const ParameterAssignment& a : assignments) {
    const ParameterInfo& p = FindParameter(parameters, a.path);
    CheckParameterValue(p, a.value);
    targets.push_back(&p);
  }
  for (size_t i = 0; i < assignments.size(); ++i) {
    Context& c = root_context->GetMutableSubsystemContext(*targets[i]->system);
    c.SetNumericParameter(targets[i]->index, assignments[i].value);
  }
}

}  // namespace handsim
