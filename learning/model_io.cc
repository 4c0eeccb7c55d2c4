#include "learning/model_io.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "learning/validation.h"

namespace handsim::learning {

namespace {

using Json = nlohmann::json;
constexpr const char* kFormat = "handsim.learning.model";

// SI units accepted for the inputs of a limited-generalisation regression (eq 24a mixes a
// density in 1 / (input units) with a dimensionless term, so the input unit must be fixed).
const std::set<std::string>& SiInputUnits() {
  static const std::set<std::string> units = {"m", "rad", "s", "N", "N*m", "1"};
  return units;
}

void Check(const LearnedModel& model, const std::string& source) {
  const std::string learner = "LearnedModel " + source;
  if (static_cast<int>(model.variables.size()) != model.mixture.dimension()) {
    ThrowInvalidInput(learner, "variables",
                      std::to_string(model.variables.size()) + " names/units for a mixture of dimension " +
                          std::to_string(model.mixture.dimension()) + "; give one per dimension");
  }
  for (const ModelVariable& v : model.variables) {
    if (v.name.empty() || v.unit.empty()) {
      ThrowInvalidInput(learner, "variables", "every variable needs a name and a unit (\"1\" if none)");
    }
  }
  if (!model.regression) return;
  const RegressionSpec& r = *model.regression;
  std::set<int> seen;
  for (const std::vector<int>* indices : {&r.inputs, &r.outputs}) {
    if (indices->empty()) ThrowInvalidInput(learner, "regression", "needs inputs and outputs");
    for (int i : *indices) {
      if (i < 0 || i >= model.mixture.dimension() || !seen.insert(i).second) {
        ThrowInvalidInput(learner, "regression", "index " + std::to_string(i) +
                                                     " is out of range or used twice");
      }
    }
  }
  if (r.output_kind == RegressionOutputKind::kCholeskyStiffness && r.outputs.size() != 6) {
    ThrowInvalidInput(learner, "regression.output_kind",
                      "cholesky_stiffness needs 6 outputs (L1 ... L6 of paper 004 eq 15)");
  }
  if (r.generalisation_c) {
    if (!(*r.generalisation_c > 0.0)) {
      ThrowInvalidInput(learner, "regression.generalisation_c", "must be > 0");
    }
    if (r.default_output.size() != static_cast<Eigen::Index>(r.outputs.size())) {
      ThrowInvalidInput(learner, "regression.default_output",
                        "m_b needs one value per output (" + std::to_string(r.outputs.size()) + ")");
    }
    for (int i : r.inputs) {
      const std::string& unit = model.variables[static_cast<std::size_t>(i)].unit;
      if (!SiInputUnits().count(unit)) {
        ThrowInvalidInput(learner, "variable " + model.variables[static_cast<std::size_t>(i)].name,
                          "unit \"" + unit + "\": the limited-generalisation weights (paper 004 eq "
                          "24a) are not unit-invariant, so inputs must be in m, rad, s, N, N*m or 1; "
                          "convert the data and refit");
      }
    }
  }
}

Json ToJson(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

Eigen::VectorXd VectorFrom(const Json& j, const std::string& what, const std::string& source) {
  if (!j.is_array()) ThrowInvalidInput("ReadModel " + source, what, "must be an array of numbers");
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number()) ThrowInvalidInput("ReadModel " + source, what, "must be an array of numbers");
    v[static_cast<Eigen::Index>(i)] = j[i].get<double>();
  }
  return v;
}

Json MatrixToJson(const Eigen::MatrixXd& m) {
  Json rows = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) rows.push_back(ToJson(m.row(i).transpose()));
  return rows;
}

// A square matrix from an array of rows.
Eigen::MatrixXd SquareFrom(const Json& rows, const std::string& what, const std::string& source) {
  if (!rows.is_array()) ThrowInvalidInput("ReadModel " + source, what, "must be an array of rows");
  const auto d = static_cast<Eigen::Index>(rows.size());
  Eigen::MatrixXd m(d, d);
  for (Eigen::Index i = 0; i < d; ++i) {
    const Eigen::VectorXd row = VectorFrom(rows.at(static_cast<std::size_t>(i)), what, source);
    if (row.size() != d) ThrowInvalidInput("ReadModel " + source, what, "must be square");
    m.row(i) = row.transpose();
  }
  return m;
}

Json MixtureToJson(const GaussianMixture& mixture) {
  Json j;
  j["weights"] = Json::array();
  for (int k = 0; k < mixture.num_components(); ++k) {
    j["weights"].push_back(mixture.weight(k));
    j["means"].push_back(ToJson(mixture.mean(k)));
    j["covariances"].push_back(MatrixToJson(mixture.covariance(k)));
  }
  return j;
}

GaussianMixture MixtureFromJson(const Json& mixture, const std::string& source) {
  std::vector<double> weights = mixture.at("weights").get<std::vector<double>>();
  std::vector<Eigen::VectorXd> means;
  std::vector<Eigen::MatrixXd> covariances;
  for (std::size_t k = 0; k < weights.size(); ++k) {
    const std::string which = "mixture component " + std::to_string(k);
    means.push_back(VectorFrom(mixture.at("means").at(k), which + " mean", source));
    covariances.push_back(
        SquareFrom(mixture.at("covariances").at(k), which + " covariance", source));
  }
  return GaussianMixture(weights, means, covariances);
}

std::vector<ModelVariable> VariablesFromJson(const Json& variables) {
  std::vector<ModelVariable> out;
  for (const Json& v : variables)
    out.push_back({v.at("name").get<std::string>(), v.at("unit").get<std::string>()});
  return out;
}

void CheckHeader(const Json& j, const std::string& learner) {
  if (j.value("format", "") != kFormat) {
    ThrowInvalidInput(learner, "format", std::string("is not \"") + kFormat + "\"");
  }
  if (j.value("version", 0) != 1) ThrowInvalidInput(learner, "version", "only version 1 is known");
}

Json ParseOrThrow(const std::string& text, const std::string& learner) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& error) {
    ThrowInvalidInput(learner, "JSON", std::string("does not parse: ") + error.what());
  }
}

std::string ReadText(const std::string& path, const std::string& reader) {
  std::ifstream in(path);
  if (!in) ThrowInvalidInput(reader, path, "cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void WriteText(const std::string& path, const std::string& text, const std::string& writer) {
  std::ofstream out(path);
  out << text << '\n';
  if (!out) ThrowInvalidInput(writer, path, "cannot write the file");
}

}  // namespace

std::string ModelToJson(const LearnedModel& model) {
  Check(model, "(to write)");
  Json j;
  j["format"] = kFormat;
  j["version"] = 1;
  j["description"] = model.description;
  for (const ModelVariable& v : model.variables) j["variables"].push_back({{"name", v.name}, {"unit", v.unit}});
  j["mixture"] = MixtureToJson(model.mixture);
  if (model.regression) {
    const RegressionSpec& r = *model.regression;
    Json& reg = j["regression"];
    reg["inputs"] = r.inputs;
    reg["outputs"] = r.outputs;
    reg["output_kind"] = r.output_kind == RegressionOutputKind::kCholeskyStiffness ? "cholesky_stiffness" : "vector";
    if (r.generalisation_c) {
      reg["generalisation_c"] = *r.generalisation_c;
      reg["default_output"] = ToJson(r.default_output);
    }
  }
  return j.dump(2);
}

void WriteModel(const std::string& path, const LearnedModel& model) {
  WriteText(path, ModelToJson(model), "WriteModel");
}

LearnedModel ModelFromJson(const std::string& text, const std::string& source) {
  const std::string learner = "ReadModel " + source;
  const Json j = ParseOrThrow(text, learner);
  try {
    CheckHeader(j, learner);
    LearnedModel model{MixtureFromJson(j.at("mixture"), source),
                       VariablesFromJson(j.at("variables")),
                       j.value("description", ""),
                       {}};
    if (j.contains("regression")) {
      const Json& reg = j.at("regression");
      RegressionSpec r;
      r.inputs = reg.at("inputs").get<std::vector<int>>();
      r.outputs = reg.at("outputs").get<std::vector<int>>();
      const std::string kind = reg.value("output_kind", "vector");
      if (kind == "cholesky_stiffness") {
        r.output_kind = RegressionOutputKind::kCholeskyStiffness;
      } else if (kind != "vector") {
        ThrowInvalidInput(learner, "regression.output_kind",
                          "\"" + kind + "\" is neither \"vector\" nor \"cholesky_stiffness\"");
      }
      if (reg.contains("generalisation_c")) {
        r.generalisation_c = reg.at("generalisation_c").get<double>();
        r.default_output = VectorFrom(reg.at("default_output"), "regression.default_output", source);
      }
      model.regression = r;
    }
    Check(model, source);
    return model;
  } catch (const Json::exception& error) {
    ThrowInvalidInput(learner, "contents", std::string("missing or mistyped key: ") + error.what());
  }
}

LearnedModel ReadModel(const std::string& path) {
  return ModelFromJson(ReadText(path, "ReadModel"), path);
}

std::string DynamicalSystemToJson(const LearnedDynamicalSystem& model) {
  const StableDynamicalSystem& ds = model.system;
  if (static_cast<int>(model.variables.size()) != ds.dimension()) {
    ThrowInvalidInput("WriteDynamicalSystem", "variables",
                      std::to_string(model.variables.size()) +
                          " names/units for a system of dimension " +
                          std::to_string(ds.dimension()) + "; give one per position");
  }
  Json j;
  j["format"] = kFormat;
  j["version"] = 1;
  j["description"] = model.description;
  for (const ModelVariable& v : model.variables) {
    if (v.name.empty() || v.unit.empty()) {
      ThrowInvalidInput("WriteDynamicalSystem", "variables",
                        "every position needs a name and a unit");
    }
    j["variables"].push_back({{"name", v.name}, {"unit", v.unit}});
  }
  j["mixture"] = MixtureToJson(ds.gating());  // the gating h_k(x): a mixture over the positions
  Json& system = j["dynamical_system"];
  system["kind"] = "seds";
  system["target"] = ToJson(ds.target());
  system["matrices"] = Json::array();
  for (const Eigen::MatrixXd& a : ds.matrices()) system["matrices"].push_back(MatrixToJson(a));
  // x'_i = sum_k h_k sum_j A_k,ij (x_j - x*_j): A_k,ij is in (unit_i / unit_j) / s.
  for (const ModelVariable& v : model.variables) {
    system["velocities"].push_back({{"name", v.name + "'"}, {"unit", v.unit + "/s"}});
  }
  return j.dump(2);
}

void WriteDynamicalSystem(const std::string& path, const LearnedDynamicalSystem& model) {
  WriteText(path, DynamicalSystemToJson(model), "WriteDynamicalSystem");
}

LearnedDynamicalSystem DynamicalSystemFromJson(const std::string& text, const std::string& source) {
  const std::string learner = "ReadDynamicalSystem " + source;
  const Json j = ParseOrThrow(text, learner);
  try {
    CheckHeader(j, learner);
    if (!j.contains("dynamical_system")) {
      ThrowInvalidInput(
          learner, "dynamical_system",
          "is missing: the file holds no stable dynamical system (a GMR model? use ReadModel)");
    }
    const Json& system = j.at("dynamical_system");
    if (system.value("kind", "") != "seds")
      ThrowInvalidInput(learner, "dynamical_system.kind", "is not \"seds\"");
    GaussianMixture gating = MixtureFromJson(j.at("mixture"), source);
    std::vector<Eigen::MatrixXd> matrices;
    for (std::size_t k = 0; k < system.at("matrices").size(); ++k) {
      matrices.push_back(SquareFrom(system.at("matrices").at(k),
                                    "dynamical_system A_" + std::to_string(k), source));
    }
    Eigen::VectorXd target = VectorFrom(system.at("target"), "dynamical_system.target", source);
    LearnedDynamicalSystem model{
        StableDynamicalSystem(std::move(gating), std::move(matrices), std::move(target)),
        VariablesFromJson(j.at("variables")), j.value("description", "")};
    if (static_cast<int>(model.variables.size()) != model.system.dimension()) {
      ThrowInvalidInput(learner, "variables", "need one name and unit per position");
    }
    return model;
  } catch (const Json::exception& error) {
    ThrowInvalidInput(learner, "contents", std::string("missing or mistyped key: ") + error.what());
  }
}

LearnedDynamicalSystem ReadDynamicalSystem(const std::string& path) {
  return DynamicalSystemFromJson(ReadText(path, "ReadDynamicalSystem"), path);
}

}  // namespace handsim::learning
