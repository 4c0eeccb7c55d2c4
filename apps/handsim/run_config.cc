#include "run_config.h"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cstring>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <map>
#include <iterator>
#include <set>

#include "analysis/yaml_brackets.h"

namespace handsim::cli {

namespace {

// A tiny cursor over the text of a value: numbers, brackets and commas, blanks anywhere between.
class ValueReader {
 public:
  explicit ValueReader(std::string_view text) : text_(text) {}

  void SkipBlanks() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
  }
  bool AtEnd() {
    SkipBlanks();
    return pos_ == text_.size();
  }
  bool Accept(char c) {
    SkipBlanks();
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  bool Peek(char c) {
    SkipBlanks();
    return pos_ < text_.size() && text_[pos_] == c;
  }
  std::optional<double> Number() {
    SkipBlanks();
    if (pos_ < text_.size() && text_[pos_] == '+') ++pos_;  // from_chars refuses a leading '+'
    double value = 0;
    const char* begin = text_.data() + pos_;
    const auto [end, ec] = std::from_chars(begin, text_.data() + text_.size(), value);
    if (ec != std::errc() || end == begin || !std::isfinite(value)) return std::nullopt;
    pos_ += static_cast<size_t>(end - begin);
    return value;
  }
  // "[a, b, c]" after the opening bracket was consumed.
  std::optional<std::vector<double>> NumberList() {
    std::vector<double> values;
    if (Accept(']')) return std::nullopt;  // an empty list has no shape
    do {
      const auto v = Number();
      if (!v) return std::nullopt;
      values.push_back(*v);
    } while (Accept(','));
    if (!Accept(']')) return std::nullopt;
    return values;
  }

 private:
  std::string_view text_;
  size_t pos_ = 0;
};

Matrix FromRows(const std::vector<std::vector<double>>& rows) {
  Matrix m(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(rows[0].size()));
  for (size_t r = 0; r < rows.size(); ++r)
    for (size_t c = 0; c < rows[r].size(); ++c)
      m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows[r][c];
  return m;
}

std::string Shorten(std::string_view text) {
  constexpr size_t kMax = 60;
  if (text.size() <= kMax) return std::string(text);
  return std::string(text.substr(0, kMax)) + "...";
}

// "file.yaml, line 3": yaml-cpp marks count lines from 0.
std::string Where(const std::string& path, const YAML::Mark& mark) {
  if (mark.is_null()) return path;
  return path + ", line " + std::to_string(mark.line + 1);
}

double YamlNumber(const YAML::Node& node, const std::string& path, const std::string& key) {
  if (node.IsScalar()) {
    ValueReader reader(node.Scalar());
    const auto v = reader.Number();
    if (v && reader.AtEnd()) return *v;
  }
  throw DiagramError(Where(path, node.Mark()) + ": '" + key + "' must be a number");
}

// A parameter value in YAML: a number, a list of numbers (a column) or a list of lists (rows).
Matrix YamlValue(const YAML::Node& node, const std::string& file, const std::string& key) {
  const std::string refusal = Where(file, node.Mark()) + ": parameter '" + key +
                              "' must be a number, a list of numbers or a list of lists of "
                              "numbers of equal length";
  if (node.IsScalar()) {
    ValueReader reader(node.Scalar());
    const auto v = reader.Number();
    if (!v || !reader.AtEnd()) throw DiagramError(refusal + ", not '" + node.Scalar() + "'");
    return Matrix::Constant(1, 1, *v);
  }
  if (!node.IsSequence() || node.size() == 0) throw DiagramError(refusal);
  std::vector<std::vector<double>> rows;
  const bool is_matrix = node[0].IsSequence();
  for (const YAML::Node& element : node) {
    if (is_matrix) {
      if (!element.IsSequence() || element.size() == 0) throw DiagramError(refusal);
      std::vector<double> row;
      for (const YAML::Node& x : element) {
        if (!x.IsScalar()) throw DiagramError(refusal);
        row.push_back(YamlValue(x, file, key)(0, 0));
      }
      if (!rows.empty() && row.size() != rows[0].size()) throw DiagramError(refusal);
      rows.push_back(std::move(row));
    } else {
      if (!element.IsScalar()) throw DiagramError(refusal);
      rows.push_back({YamlValue(element, file, key)(0, 0)});
    }
  }
  return FromRows(rows);
}

void AppendNumber(double x, std::string* out) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, x);
  out->append(buffer, ec == std::errc() ? end : buffer);
}

}  // namespace

std::optional<Matrix> ParseValue(std::string_view text) {
  ValueReader reader(text);
  if (!reader.Accept('[')) {
    const auto v = reader.Number();
    if (!v || !reader.AtEnd()) return std::nullopt;
    return Matrix::Constant(1, 1, *v);
  }
  std::vector<std::vector<double>> rows;
  if (reader.Peek('[')) {
    do {
      if (!reader.Accept('[')) return std::nullopt;
      auto row = reader.NumberList();
      if (!row || (!rows.empty() && row->size() != rows[0].size())) return std::nullopt;
      rows.push_back(std::move(*row));
    } while (reader.Accept(','));
    if (!reader.Accept(']')) return std::nullopt;
  } else {
    const auto column = reader.NumberList();
    if (!column) return std::nullopt;
    for (double x : *column) rows.push_back({x});
  }
  if (!reader.AtEnd()) return std::nullopt;
  return FromRows(rows);
}

ParameterAssignment ParseAssignment(std::string_view text) {
  const size_t eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw DiagramError("--set expects path=value, e.g. plant.mass=2.5, not '" + Shorten(text) +
                       "'");
  std::string path(text.substr(0, eq));
  while (!path.empty() && path.back() == ' ') path.pop_back();
  path.erase(0, path.find_first_not_of(' '));
  const std::string_view value_text = text.substr(eq + 1);
  auto value = ParseValue(value_text);
  if (!value)
    throw DiagramError("parameter '" + path + "': '" + Shorten(value_text) +
                       "' is not a value; give a number (2.5, 1e-3), a vector [1, 2, 3] or a "
                       "matrix [[1, 2], [3, 4]]");
  return {std::move(path), std::move(*value)};
}

namespace {
// "parameters, t_final, integrator, rtol, ...": the keys a run config may have.
std::string KnownKeys() {
  std::string keys = "parameters, t_final";
  for (const SimulatorConfigField& f : SimulatorConfigFields()) keys += ", " + std::string(f.key);
  return keys;
}
}  // namespace

// Refuses a key given twice in the map `node` (yaml-cpp keeps one silently).
void CheckUniqueKeys(const YAML::Node& node, const std::string& path, const std::string& where) {
  std::set<std::string> seen;
  for (const auto& item : node)
    if (item.first.IsScalar() && !seen.insert(item.first.Scalar()).second)
      throw DiagramError(Where(path, item.first.Mark()) + ": '" + item.first.Scalar() +
                         "' is given twice in " + where);
}

RunSettings LoadRunConfig(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw DiagramError("run config '" + path + "' is a folder, not a YAML file");
  std::ifstream in(path);
  if (!in) throw DiagramError("cannot read run config '" + path + "': " + std::strerror(errno));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  YAML::Node root;
  try {
    const std::vector<YAML::Node> documents = YAML::LoadAll(text);
    if (documents.size() > 1)
      throw DiagramError(Where(path, documents[1].Mark()) +
                         ": a second YAML document ('---'); a run config is one map");
    if (!documents.empty()) root = documents[0];
  } catch (const YAML::ParserException& e) {
    // yaml-cpp stops where it gave up, often lines after an unclosed bracket or quote.
    if (const auto problem = batch::FindUnclosedYamlBracket(text))
      throw DiagramError(path + ", line " + std::to_string(problem->line) + ", column " +
                         std::to_string(problem->column) + ": " + problem->what +
                         " (malformed YAML: " + e.msg + ", noticed at line " +
                         std::to_string(e.mark.line + 1) + ")");
    throw DiagramError(Where(path, e.mark) + ", column " + std::to_string(e.mark.column + 1) +
                       ": malformed YAML: " + e.msg);
  }
  RunSettings settings;
  if (root.IsNull()) return settings;  // an empty file asks for nothing
  if (!root.IsMap())
    throw DiagramError(Where(path, root.Mark()) + ": a run config is a map of keys (" +
                       KnownKeys() + ")");
  CheckUniqueKeys(root, path, "the run config");
  for (const auto& item : root) {
    const YAML::Node& key_node = item.first;
    const YAML::Node& value = item.second;
    const std::string key = key_node.IsScalar() ? key_node.Scalar() : std::string("?");
    if (key == "parameters") {
      if (value.IsNull()) continue;
      if (!value.IsMap())
        throw DiagramError(Where(path, value.Mark()) +
                           ": 'parameters' must be a map of dotted paths to values");
      CheckUniqueKeys(value, path, "'parameters'");
      for (const auto& p : value) {
        const std::string name = p.first.Scalar();
        settings.parameters.push_back({name, YamlValue(p.second, path, name)});
        settings.parameter_places.push_back(Where(path, p.first.Mark()));
      }
    } else if (key == "t_final") {
      settings.t_final = YamlNumber(value, path, key);
    } else {
      const SimulatorConfigField* field = nullptr;
      for (const SimulatorConfigField& f : SimulatorConfigFields())
        if (f.key == key) field = &f;
      if (field == nullptr)
        throw DiagramError(Where(path, key_node.Mark()) + ": unknown key '" + key +
                           "'; known: " + KnownKeys());
      if (!value.IsScalar())
        throw DiagramError(Where(path, value.Mark()) + ": '" + key + "' must be " +
                           field->Range());
      try {
        SimulatorConfig checked;
        field->Set(&checked, value.Scalar());
      } catch (const DiagramError& e) {
        throw DiagramError(Where(path, value.Mark()) + ": " + e.what());
      }
      settings.simulator.emplace_back(field, value.Scalar());
    }
  }
  return settings;
}

std::vector<ParameterAssignment> MergeAssignments(std::vector<ParameterAssignment> earlier,
                                                  const std::vector<ParameterAssignment>& later) {
  for (const ParameterAssignment& a : later) {
    bool replaced = false;
    for (ParameterAssignment& e : earlier) {
      if (e.path == a.path) {
        e.value = a.value;
        replaced = true;
      }
    }
    if (!replaced) earlier.push_back(a);
  }
  return earlier;
}

std::string FormatValue(const Matrix& value) {
  std::string out;
  if (value.size() == 1) {
    AppendNumber(value(0, 0), &out);
    return out;
  }
  const bool column = value.cols() == 1;
  out += '[';
  for (Eigen::Index r = 0; r < value.rows(); ++r) {
    if (r > 0) out += ", ";
    if (column) {
      AppendNumber(value(r, 0), &out);
      continue;
    }
    out += '[';
    for (Eigen::Index c = 0; c < value.cols(); ++c) {
      if (c > 0) out += ", ";
      AppendNumber(value(r, c), &out);
    }
    out += ']';
  }
  out += ']';
  return out;
}

}  // namespace handsim::cli
