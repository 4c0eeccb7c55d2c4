#include "analysis/spec.h"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "analysis/yaml_brackets.h"

namespace handsim::batch {

namespace {

int LineOf(const YAML::Node& node) { return node.Mark().line + 1; }

[[noreturn]] void Fail(const std::string& file, int line, const std::string& what) {
  throw SpecError(file + ", line " + std::to_string(line) + ": " + what);
}

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& what) const {
    batch::Fail(file_, LineOf(node), what);
  }

  void RequireMap(const YAML::Node& node, const std::string& what) const {
    if (!node.IsMap()) Fail(node, what + " must be a map of key: value");
  }

  /// Refuses any key of `node` not in `allowed`.
  void CheckKeys(const YAML::Node& node, const std::string& where,
                 const std::set<std::string>& allowed) const {
    std::set<std::string> seen;
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();
      if (kv.first.IsScalar() && !seen.insert(key).second)
        Fail(kv.first, "key '" + key + "' is given twice in " + where);
      if (!kv.first.IsScalar() || !allowed.count(key)) {
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
        Fail(kv.first, "unknown key '" + key + "' in " + where + " (allowed: " + list + ")");
      }
    }
  }

  std::string String(const YAML::Node& node, const std::string& what) const {
    if (!node.IsScalar() || node.Scalar().empty()) Fail(node, what + " must be a non-empty string");
    return node.Scalar();
  }

  double Number(const YAML::Node& node, const std::string& what) const {
    if (!node.IsScalar()) Fail(node, what + " must be a number");
    double v = 0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      Fail(node, what + " must be a number, not '" + node.Scalar() + "'");
    }
    if (!std::isfinite(v)) Fail(node, what + " must be a finite number");
    return v;
  }

  double Positive(const YAML::Node& node, const std::string& what) const {
    const double v = Number(node, what);
    if (v <= 0) Fail(node, what + " must be > 0");
    return v;
  }

  std::uint64_t Unsigned(const YAML::Node& node, const std::string& what) const {
    const std::string s = node.IsScalar() ? node.Scalar() : "";
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 20)
      Fail(node, what + " must be a non-negative integer");
    try {
      return std::stoull(s);
    } catch (const std::exception&) {
      Fail(node, what + " is out of range");
    }
  }

  bool Bool(const YAML::Node& node, const std::string& what) const {
    try {
      if (node.IsScalar()) return node.as<bool>();
    } catch (const YAML::Exception&) {
    }
    Fail(node, what + " must be true or false");
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

Distribution ParseDistribution(const Reader& r, const YAML::Node& node) {
  const std::string name = r.String(node, "distribution");
  if (name == "uniform") return Distribution::kUniform;
  if (name == "normal") return Distribution::kNormal;
  if (name == "log-uniform") return Distribution::kLogUniform;
  r.Fail(node, "unknown distribution '" + name + "' (allowed: uniform, normal, log-uniform)");
}

MetricKind ParseKind(const Reader& r, const YAML::Node& node) {
  const std::string name = r.String(node, "kind");
  static const std::pair<const char*, MetricKind> kinds[] = {
      {"final", MetricKind::kFinal},
      {"min", MetricKind::kMin},
      {"max", MetricKind::kMax},
      {"mean", MetricKind::kMean},
      {"rms", MetricKind::kRms},
      {"abs-max", MetricKind::kAbsMax},
      {"first-crossing", MetricKind::kFirstCrossing}};
  for (const auto& [n, k] : kinds)
    if (name == n) return k;
  r.Fail(node, "unknown metric kind '" + name +
                   "' (allowed: final, min, max, mean, rms, abs-max, first-crossing)");
}

// A parameter path is a dotted name; anything that could break a CSV line is refused here.
bool IsCsvSafeName(const std::string& s) {
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-' ||
          c == '[' || c == ']'))
      return false;
  return !s.empty();
}

SampledParameter ParseSampled(const Reader& r, const std::string& path, const YAML::Node& node) {
  SampledParameter p;
  p.path = path;
  r.RequireMap(node, "monte_carlo parameter '" + path + "'");
  if (!node["distribution"]) r.Fail(node, "parameter '" + path + "' needs a distribution");
  p.distribution = ParseDistribution(r, node["distribution"]);
  const std::string where = "monte_carlo parameter '" + path + "'";
  auto need = [&](const char* key) {
    if (!node[key])
      r.Fail(node, where + " (" + DistributionName(p.distribution) + ") needs " + key);
    return r.Number(node[key], where + " " + key);
  };
  if (p.distribution == Distribution::kNormal) {
    r.CheckKeys(node, where, {"distribution", "mean", "std"});
    p.a = need("mean");
    p.b = need("std");
    if (p.b < 0) r.Fail(node["std"], where + ": std must be >= 0");
  } else {
    r.CheckKeys(node, where, {"distribution", "min", "max"});
    p.a = need("min");
    p.b = need("max");
    if (p.b < p.a) r.Fail(node["max"], where + ": max must be >= min");
    if (p.distribution == Distribution::kLogUniform && p.a <= 0)
      r.Fail(node["min"], where + ": a log-uniform min must be > 0");
  }
  return p;
}

MetricSpec ParseMetric(const Reader& r, const YAML::Node& node) {
  r.RequireMap(node, "a metric");
  r.CheckKeys(node, "a metric", {"name", "signal", "kind", "threshold"});
  MetricSpec m;
  m.line = LineOf(node);
  if (!node["name"] || !node["signal"] || !node["kind"])
    r.Fail(node, "a metric needs name, signal and kind");
  m.name = r.String(node["name"], "metric name");
  if (!IsCsvSafeName(m.name))
    r.Fail(node["name"], "metric name '" + m.name + "' may hold only letters, digits, _ . - [ ]");
  m.signal = r.String(node["signal"], "metric signal");
  m.signal_line = LineOf(node["signal"]);
  m.kind = ParseKind(r, node["kind"]);
  if (m.kind == MetricKind::kFirstCrossing) {
    if (!node["threshold"])
      r.Fail(node, "metric '" + m.name + "' (first-crossing) needs threshold");
    m.threshold = r.Number(node["threshold"], "threshold");
  } else if (node["threshold"]) {
    r.Fail(node["threshold"], "threshold applies only to first-crossing metrics");
  }
  return m;
}

void Append(std::string* out, const char* key, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  *out += key;
  *out += '=';
  *out += buf;
  *out += '\n';
}

}  // namespace

long long BatchSpec::grid_points() const {
  long long n = 1;
  for (const GridParameter& g : grid) n *= static_cast<long long>(g.values.size());
  return n;
}

std::vector<std::string> BatchSpec::parameter_paths() const {
  std::vector<std::string> paths;
  for (const GridParameter& g : grid) paths.push_back(g.path);
  for (const SampledParameter& s : sampled) paths.push_back(s.path);
  return paths;
}

std::string BatchSpec::Normalized() const {
  std::string s = "handsim-batch-spec v1\ndiagram=" + diagram + "\n";
  Append(&s, "duration", duration);
  for (const SimulatorSetting& setting : simulator)
    s += std::string(setting.field->key) + "=" + setting.text + "\n";
  s += "seed=" + std::to_string(seed) + "\n";
  for (const GridParameter& g : grid) {
    s += "grid " + g.path + "\n";
    for (double v : g.values) Append(&s, " value", v);
  }
  s += "samples=" + std::to_string(samples) + "\n";
  for (const SampledParameter& p : sampled) {
    s += "sampled " + p.path + " " + DistributionName(p.distribution) + "\n";
    Append(&s, " a", p.a);
    Append(&s, " b", p.b);
  }
  for (const MetricSpec& m : metrics) {
    s += "metric " + m.name + " " + m.signal + " " + MetricKindName(m.kind) + "\n";
    Append(&s, " threshold", m.threshold);
  }
  return s;
}

const char* DistributionName(Distribution d) {
  switch (d) {
    case Distribution::kUniform:
      return "uniform";
    case Distribution::kNormal:
      return "normal";
    case Distribution::kLogUniform:
      return "log-uniform";
  }
  return "?";
}

const char* MetricKindName(MetricKind k) {
  switch (k) {
    case MetricKind::kFinal:
      return "final";
    case MetricKind::kMin:
      return "min";
    case MetricKind::kMax:
      return "max";
    case MetricKind::kMean:
      return "mean";
    case MetricKind::kRms:
      return "rms";
    case MetricKind::kAbsMax:
      return "abs-max";
    case MetricKind::kFirstCrossing:
      return "first-crossing";
  }
  return "?";
}

std::string HashText(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// The keys a batch spec may have: its own and the simulator settings.
std::set<std::string> SpecKeys() {
  std::set<std::string> keys = {"diagram", "duration", "timeout", "out", "seed", "save_signals",
                                "grid", "monte_carlo", "metrics"};
  for (const SimulatorConfigField& f : SimulatorConfigFields()) keys.emplace(f.key);
  return keys;
}

BatchSpec ParseSpec(const std::string& text, const std::string& file) {
  const Reader r(file);
  YAML::Node root;
  try {
    const std::vector<YAML::Node> documents = YAML::LoadAll(text);
    if (documents.size() > 1)
      Fail(file, LineOf(documents[1]), "a second YAML document ('---'); a batch spec is one map");
    if (!documents.empty()) root = documents[0];
  } catch (const YAML::ParserException& e) {
    // yaml-cpp stops where it gave up, often lines after an unclosed bracket or quote.
    if (const auto problem = FindUnclosedYamlBracket(text))
      Fail(file, problem->line,
           "column " + std::to_string(problem->column) + ": " + problem->what +
               " (malformed YAML: " + e.msg + ", noticed at line " +
               std::to_string(e.mark.line + 1) + ")");
    Fail(file, e.mark.line + 1, "malformed YAML: " + e.msg);
  }
  if (!root.IsMap()) Fail(file, root.IsNull() ? 1 : LineOf(root), "a batch spec must be a map");
  r.CheckKeys(root, "the batch spec",
              SpecKeys());
  BatchSpec spec;
  spec.file = file;
  if (!root["diagram"]) Fail(file, LineOf(root), "the spec needs a diagram");
  spec.diagram = r.String(root["diagram"], "diagram");
  spec.diagram_line = LineOf(root["diagram"]);
  if (root["duration"]) spec.duration = r.Positive(root["duration"], "duration");
  if (root["timeout"]) spec.timeout = r.Positive(root["timeout"], "timeout");
  for (const SimulatorConfigField& field : SimulatorConfigFields()) {
    const YAML::Node node = root[std::string(field.key)];
    if (!node) continue;
    if (!node.IsScalar()) r.Fail(node, std::string(field.key) + " must be " + field.Range());
    try {
      SimulatorConfig checked;
      field.Set(&checked, node.Scalar());
    } catch (const DiagramError& e) {
      r.Fail(node, e.what());
    }
    spec.simulator.push_back({&field, node.Scalar(), LineOf(node)});
  }
  if (root["out"]) spec.out = r.String(root["out"], "out");
  if (root["seed"]) spec.seed = r.Unsigned(root["seed"], "seed");
  if (root["save_signals"]) spec.save_signals = r.Bool(root["save_signals"], "save_signals");

  std::set<std::string> seen;
  auto check_path = [&](const YAML::Node& key) {
    const std::string path = r.String(key, "a parameter path");
    if (!IsCsvSafeName(path)) r.Fail(key, "'" + path + "' is not a parameter path");
    if (!seen.insert(path).second) r.Fail(key, "parameter '" + path + "' is given twice");
    return path;
  };
  if (const YAML::Node grid = root["grid"]) {
    r.RequireMap(grid, "grid");
    for (const auto& kv : grid) {
      GridParameter g;
      g.path = check_path(kv.first);
      g.line = LineOf(kv.first);
      if (!kv.second.IsSequence() || kv.second.size() == 0)
        r.Fail(kv.second, "grid parameter '" + g.path + "' needs a non-empty list of values");
      for (const YAML::Node& v : kv.second)
        g.values.push_back(r.Number(v, "a value of grid parameter '" + g.path + "'"));
      spec.grid.push_back(std::move(g));
    }
  }
  if (const YAML::Node mc = root["monte_carlo"]) {
    r.RequireMap(mc, "monte_carlo");
    r.CheckKeys(mc, "monte_carlo", {"samples", "parameters"});
    if (!mc["samples"]) r.Fail(mc, "monte_carlo needs samples");
    const std::uint64_t samples = r.Unsigned(mc["samples"], "samples");
    if (samples < 1 || samples > 100000000) r.Fail(mc["samples"], "samples must be in [1, 1e8]");
    spec.samples = static_cast<int>(samples);
    if (const YAML::Node params = mc["parameters"]) {
      r.RequireMap(params, "monte_carlo parameters");
      for (const auto& kv : params) {
        const std::string path = check_path(kv.first);
        SampledParameter p = ParseSampled(r, path, kv.second);
        p.line = LineOf(kv.first);
        spec.sampled.push_back(std::move(p));
      }
    }
  }
  if (const YAML::Node metrics = root["metrics"]) {
    if (!metrics.IsSequence()) r.Fail(metrics, "metrics must be a list");
    std::set<std::string> names;
    for (const YAML::Node& m : metrics) {
      MetricSpec metric = ParseMetric(r, m);
      if (seen.count(metric.name) || metric.name == "run" || metric.name == "status" ||
          metric.name == "error" || !names.insert(metric.name).second)
        r.Fail(m["name"], "metric name '" + metric.name + "' is already a column");
      spec.metrics.push_back(std::move(metric));
    }
  }
  if (spec.runs() > 1000000000LL) Fail(file, LineOf(root), "more than 1e9 runs");
  return spec;
}

BatchSpec LoadSpec(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw SpecError(path + ": a folder, not a batch spec (a YAML file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SpecError(path + ": cannot read the batch spec");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseSpec(text.str(), path);
}

}  // namespace handsim::batch
