// GaussianMixtureRegressionBlock: evaluates a learned model (handsim::learning::LearnedModel, e.g.
// read from a JSON model file) at run time. Input "x" (the model's regression inputs, in the
// units the file states; SI for limited generalisation). Output "y": E{y | x} by GMR (paper 004
// eq 22) or, if the model has a generalisation parameter, by the limited-generalisation regression
// of eq 26 (default m_b far from the data). For a model whose outputs are a Cholesky stiffness
// vector, a second output "stiffness" gives K = L^T L (eq 15), 9 elements in column-major order
// [N/m], symmetric positive semidefinite by construction.
//
// Parameter "c" [1], (0, inf): the generalisation of eq 24 (only for models that have one; its
// default is the file's). The output callback allocates nothing; the model is shared, immutable.
#pragma once

#include <memory>
#include <string>

#include "framework/leaf_system.h"
#include "learning/gmr.h"
#include "learning/model_io.h"

namespace handsim {

class GaussianMixtureRegressionBlock final : public LeafSystem {
 public:
  /// Throws std::invalid_argument if the model has no regression spec.
  explicit GaussianMixtureRegressionBlock(std::shared_ptr<const learning::LearnedModel> model);
  /// Reads a model file (learning::ReadModel).
  static std::unique_ptr<GaussianMixtureRegressionBlock> FromFile(const std::string& path);

  const learning::LearnedModel& model() const { return *model_; }

 private:
  void CalcOutput(const Context& context, VectorView y) const;
  void CalcStiffness(const Context& context, VectorView k) const;

  std::shared_ptr<const learning::LearnedModel> model_;
  learning::GaussianMixtureRegression regression_;
  ParameterIndex c_;  // the parameter c; invalid for plain GMR
  OutputPortIndex y_;
};

}  // namespace handsim
