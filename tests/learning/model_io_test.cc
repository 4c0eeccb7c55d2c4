// Model files: a written model reads back exactly (weights, means, covariances, units,
// regression spec) and regresses the same; files that are malformed, miss keys, or give a
// limited-generalisation model non-SI input units are refused with the file and what to fix.
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>

#include "learning/gmr.h"
#include "learning/model_io.h"
#include "sampling.h"

using namespace handsim::learning;
using handsim_test::Mat;
using handsim_test::Vec;
using Catch::Contains;

namespace {

LearnedModel Example() {
  // Awkward numbers (1/3, 0.1) that only round-trip with full precision.
  const GaussianMixture mixture({1.0 / 3, 2.0 / 3}, {Vec({0.1, 1.0 / 7}), Vec({-0.25, 2.0})},
                                {Mat(2, 2, {0.01, 1.0 / 300, 1.0 / 300, 0.5}),
                                 Mat(2, 2, {0.04, -0.001, -0.001, 0.3})});
  RegressionSpec r;
  r.inputs = {0};
  r.outputs = {1};
  r.generalisation_c = std::expm1(1.0);
  r.default_output = Vec({0.7});
  return {mixture, {{"x", "m"}, {"k", "N/m"}}, "test model", r};
}

}  // namespace

TEST_CASE("a written model file reads back exactly, with its units") {
  const LearnedModel model = Example();
  const std::string path =
      (std::filesystem::temp_directory_path() / "handsim_learning_model_test.json").string();
  WriteModel(path, model);
  const LearnedModel read = ReadModel(path);
  std::remove(path.c_str());
  REQUIRE(read.mixture.num_components() == 2);
  for (int k = 0; k < 2; ++k) {
    CHECK(read.mixture.weight(k) == model.mixture.weight(k));
    CHECK(read.mixture.mean(k) == model.mixture.mean(k));
    CHECK(read.mixture.covariance(k) == model.mixture.covariance(k));
  }
  CHECK(read.variables[0].unit == "m");
  CHECK(read.variables[1].name == "k");
  CHECK(read.variables[1].unit == "N/m");
  CHECK(read.description == "test model");
  REQUIRE(read.regression);
  CHECK(read.regression->inputs == std::vector<int>{0});
  CHECK(*read.regression->generalisation_c == *model.regression->generalisation_c);
  CHECK(read.regression->default_output == model.regression->default_output);
  // The same predictions, bit for bit.
  const GaussianMixtureRegression a(model.mixture, 1), b(read.mixture, 1);
  Eigen::VectorXd ya(1), yb(1);
  a.PredictLimited(Vec({0.3}), 1.7, Vec({0.7}), ya);
  b.PredictLimited(Vec({0.3}), 1.7, Vec({0.7}), yb);
  CHECK(ya == yb);
}

TEST_CASE("bad model files are refused naming the file and what to fix") {
  CHECK_THROWS_WITH(ReadModel("/nonexistent/model.json"),
                    Contains("ReadModel") && Contains("/nonexistent/model.json"));
  CHECK_THROWS_WITH(ModelFromJson("{ not json", "bad.json"), Contains("bad.json") && Contains("parse"));
  CHECK_THROWS_WITH(ModelFromJson(R"({"format": "handsim.learning.model", "version": 1})", "empty.json"),
                    Contains("empty.json") && Contains("mixture"));
  // Limited generalisation with inputs in mm: eq 24a is not unit-invariant.
  LearnedModel model = Example();
  model.variables[0].unit = "mm";
  CHECK_THROWS_WITH(ModelToJson(model), Contains("unit \"mm\"") && Contains("eq 24a"));
  std::string text = ModelToJson(Example());
  text.replace(text.find("\"unit\": \"m\""), 11, "\"unit\": \"deg\"");
  CHECK_THROWS_WITH(ModelFromJson(text, "deg.json"), Contains("deg.json") && Contains("unit \"deg\""));
  // Plain GMR (no c) accepts any input unit: it is unit-invariant.
  model.regression->generalisation_c.reset();
  CHECK_NOTHROW(ModelFromJson(ModelToJson(model)));
}
