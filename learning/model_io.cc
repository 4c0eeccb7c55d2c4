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

}  // namespace

std::string ModelToJson(const LearnedModel& model) {
  Check(model, "(to write)");
  Json j;
  j["format"] = kFormat;
  j["version"] = 1;
  j["description"] = model.description;
  for (const ModelVariable& v : model.variables) j["variables"].push_back({{"name", v.name}, {"unit", v.unit}});
  Json& mixture = j["mixture"];
  mixture["weights"] = Json::array();
  for (int k = 0; k < model.mixture.num_components(); ++k) {
    mixture["weights"].push_back(model.mixture.weight(k));
    mixture["means"].push_back(ToJson(model.mixture.mean(k)));
    Json rows = Json::array();
    const Eigen::MatrixXd& c = model.mixture.covariance(k);
    for (Eigen::Index i = 0; i < c.rows(); ++i) rows.push_back(ToJson(c.row(i).transpose()));
    mixture["covariances"].push_back(rows);
  }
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
  const std::string text = ModelToJson(model);
  std::ofstream out(path);
  out << text << '\n';
  if (!out) ThrowInvalidInput("WriteModel", path, "cannot write the file");
}

LearnedModel ModelFromJson(const std::string& text, const std::string& source) {
  const std::string learner = "ReadModel " + source;
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& error) {
    ThrowInvalidInput(learner, "JSON", std::string("does not parse: ") + error.what());
  }
  try {
    if (j.value("format", "") != kFormat) {
      ThrowInvalidInput(learner, "format", std::string("is not \"") + kFormat + "\"");
    }
    if (j.value("version", 0) != 1) ThrowInvalidInput(learner, "version", "only version 1 is known");
    const Json& mixture = j.at("mixture");
    std::vector<double> weights = mixture.at("weights").get<std::vector<double>>();
    std::vector<Eigen::VectorXd> means;
    std::vector<Eigen::MatrixXd> covariances;
    for (std::size_t k = 0; k < weights.size(); ++k) {
      const std::string which = "mixture component " + std::to_string(k);
      means.push_back(VectorFrom(mixture.at("means").at(k), which + " mean", source));
      const Json& rows = mixture.at("covariances").at(k);
      const auto d = static_cast<Eigen::Index>(rows.size());
      Eigen::MatrixXd c(d, d);
      for (Eigen::Index i = 0; i < d; ++i) {
        const Eigen::VectorXd row = VectorFrom(rows.at(static_cast<std::size_t>(i)), which + " covariance", source);
        if (row.size() != d) ThrowInvalidInput(learner, which + " covariance", "must be square");
        c.row(i) = row.transpose();
      }
      covariances.push_back(c);
    }
    LearnedModel model{GaussianMixture(weights, means, covariances), {}, j.value("description", ""), {}};
    for (const Json& v : j.at("variables")) {
      model.variables.push_back({v.at("name").get<std::string>(), v.at("unit").get<std::string>()});
    }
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
  std::ifstream in(path);
  if (!in) ThrowInvalidInput("ReadModel", path, "cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  return ModelFromJson(text.str(), path);
}

}  // namespace handsim::learning
