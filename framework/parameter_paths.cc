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

// The system `parameters` were listed from: the leaf of the first one, up as many levels as its
// path has blocks. Null when there are none.
const System* ListingRoot(const std::vector<ParameterInfo>& parameters) {
  if (parameters.empty()) return nullptr;
  const System* root = parameters.front().system;
  for (char c : parameters.front().path)
    if (c == '.') root = root->parent();
  return root;
}

// `system`'s dotted path below `root` ("" for root itself).
std::string PathBelow(const System& system, const System* root) {
  std::string path;
  for (const System* s = &system; s != root && s != nullptr; s = s->parent())
    path = path.empty() ? s->name() : s->name() + "." + path;
  return path;
}

// The leaf output that drives `input`, through exported ports; null when nothing under `root`
// drives it (an input fixed from outside).
const OutputPort* DrivingOutput(const InputPort& input, const System* root) {
  const InputPort* in = &input;
  const OutputPort* source = nullptr;
  while (source == nullptr) {
    const System& owner = in->system();
    if (&owner == root || owner.parent() == nullptr) return nullptr;
    const Diagram& parent = *owner.parent();
    for (const Connection& c : parent.connections())
      if (c.destination == in) source = c.source;
    if (source != nullptr) break;
    const InputPort* outer = nullptr;
    for (int i = 0; i < parent.num_input_ports() && outer == nullptr; ++i)
      for (const InputPort* inner : parent.exported_input(InputPortIndex(i)))
        if (inner == in) outer = &parent.get_input_port(i);
    if (outer == nullptr) return nullptr;
    in = outer;
  }
  while (source->system().is_diagram())
    source = &static_cast<const Diagram&>(source->system()).exported_output(source->index());
  return source;
}

// For "block.X" where the leaf `block` has no parameter X but an input port X (a block that
// reads a value from an input does not also declare it: it would do nothing): which block feeds
// that input and what to set instead. "" when `path` is not such a name.
std::string InputInsteadOfParameter(const std::vector<ParameterInfo>& parameters,
                                    std::string_view path) {
  const System* root = ListingRoot(parameters);
  const size_t dot = path.rfind('.');
  if (root == nullptr || !root->is_diagram() || dot == std::string_view::npos) return "";
  const System* block = nullptr;
  try {
    block = &static_cast<const Diagram*>(root)->GetSubsystemByPath(path.substr(0, dot));
  } catch (const DiagramError&) {
    return "";
  }
  const std::string name(path.substr(dot + 1));
  if (block->is_diagram() || !block->has_input_port(name)) return "";
  const std::string block_path(path.substr(0, dot));
  std::string message = "'" + std::string(path) + "' is not a parameter: " + block_path +
                        " takes " + name + " from its input '" + name + "'";
  const OutputPort* source = DrivingOutput(block->get_input_port(name), root);
  if (source == nullptr) return message + ", which is fixed from outside the diagram";
  const std::string source_path = PathBelow(source->system(), root);
  message += ", fed by output '" + source->name() + "' of " + source_path;
  std::vector<std::string> acting;
  for (const ParameterInfo& p : parameters)
    if (p.system == &source->system()) acting.push_back(p.path);
  for (const std::string& p : acting)
    if (p == source_path + "." + name) return message + "; set " + p + " instead";
  if (acting.empty()) return message + ", which has no parameters: change what feeds it";
  message += acting.size() == 1 ? "; set " : "; set one of ";
  for (size_t i = 0; i < acting.size(); ++i) message += (i ? ", " : "") + acting[i];
  return message + " instead";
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
  const std::string from_input = InputInsteadOfParameter(parameters, path);
  if (!from_input.empty()) throw DiagramError(from_input);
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
        m << "element "
          << (value.cols() == 1 ? std::to_string(r)
                                : "(" + std::to_string(r) + ", " + std::to_string(c) + ")")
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
