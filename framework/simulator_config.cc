#include "framework/simulator_config.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "framework/types.h"

namespace handsim {
namespace {

using Kind = SimulatorConfigField::Kind;

std::string Shortest(double x) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, result.ptr);
}

std::string Joined(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  return list;
}

bool InRange(const SimulatorConfigField& f, double x) {
  if (!std::isfinite(x)) return false;
  return x > 0 || (x == 0 && !f.zero_means.empty());
}

}  // namespace

bool SampledOutputCheckDefault() {
  static const bool on = [] {
    const char* env = std::getenv("HANDSIM_CHECK_SAMPLED");
    if (env != nullptr && (std::string_view(env) == "1" || std::string_view(env) == "0"))
      return std::string_view(env) == "1";
#ifdef HANDSIM_CHECK_SAMPLED_OUTPUTS
    return true;
#else
    return false;
#endif
  }();
  return on;
}

const std::vector<SimulatorConfigField>& SimulatorConfigFields() {
  static const std::vector<SimulatorConfigField> fields = [] {
    std::vector<SimulatorConfigField> f;
    f.push_back({"integrator", Kind::kName, "", "integrator", "", &SimulatorConfig::integrator});
    f.push_back({"rtol", Kind::kReal, "1", "relative tolerance (adaptive integrators)", "", nullptr,
                 &SimulatorConfig::rtol});
    f.push_back({"atol", Kind::kReal, "1", "absolute tolerance (adaptive integrators)", "", nullptr,
                 &SimulatorConfig::atol});
    f.push_back({"max_step", Kind::kReal, "s", "largest integrator step", "no limit", nullptr,
                 &SimulatorConfig::max_step});
    f.push_back({"fixed_step", Kind::kReal, "s", "step of the fixed-step integrators rk4, rk2 and euler",
                 "", nullptr, &SimulatorConfig::fixed_step});
    f.push_back({"max_steps", Kind::kCount, "1", "most integrator steps of one run", "no limit",
                 nullptr, nullptr, &SimulatorConfig::max_steps});
    return f;
  }();
  return fields;
}

const SimulatorConfigField& FindSimulatorConfigField(std::string_view key) {
  std::vector<std::string> keys;
  for (const SimulatorConfigField& f : SimulatorConfigFields()) {
    if (f.key == key) return f;
    keys.emplace_back(f.key);
  }
  throw DiagramError("unknown simulator setting '" + std::string(key) +
                     "'; known: " + Joined(keys));
}

std::string SimulatorConfigField::Range() const {
  if (kind == Kind::kName) return "one of " + Joined(IntegratorNames());
  const std::string positive =
      std::string(kind == Kind::kCount ? "a whole number > 0" : "a number > 0") +
      (unit.empty() || unit == "1" ? "" : " [" + std::string(unit) + "]");
  return zero_means.empty() ? positive : "0 (" + std::string(zero_means) + ") or " + positive;
}

std::string SimulatorConfigField::Text(const SimulatorConfig& config) const {
  switch (kind) {
    case Kind::kName:
      return config.*name;
    case Kind::kReal:
      return Shortest(config.*real);
    case Kind::kCount:
      return std::to_string(config.*count);
  }
  return {};
}

void SimulatorConfigField::Set(SimulatorConfig* config, std::string_view text) const {
  const std::string shown(text.substr(0, 40));
  auto refuse = [&] {
    throw DiagramError(std::string(key) + " must be " + Range() + ", not '" + shown +
                       (text.size() > 40 ? "...'" : "'"));
  };
  if (kind == Kind::kName) {
    const auto& names = IntegratorNames();
    if (std::find(names.begin(), names.end(), text) == names.end()) refuse();
    config->*name = std::string(text);
    return;
  }
  double x = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (error != std::errc() || end != text.data() + text.size() || !InRange(*this, x)) refuse();
  if (kind == Kind::kCount) {
    if (x != std::floor(x) || x > 1e15) refuse();
    config->*count = static_cast<long>(x);
  } else {
    config->*real = x;
  }
}

void ValidateSimulatorConfig(const SimulatorConfig& config) {
  for (const SimulatorConfigField& f : SimulatorConfigFields()) {
    SimulatorConfig copy;
    f.Set(&copy, f.Text(config));  // the text of a number round-trips: the same checks apply
  }
}

}  // namespace handsim
