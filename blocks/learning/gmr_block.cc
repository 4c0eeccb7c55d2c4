#include "blocks/learning/gmr_block.h"

#include <stdexcept>

#include "learning/cholesky_stiffness.h"

namespace handsim {

namespace {

const learning::RegressionSpec& SpecOf(const learning::LearnedModel& model) {
  if (!model.regression) {
    throw std::invalid_argument(
        "GaussianMixtureRegressionBlock: model \"" + model.description +
        "\": has no regression (inputs/outputs); add a \"regression\" section to the model file");
  }
  return *model.regression;
}

}  // namespace

GaussianMixtureRegressionBlock::GaussianMixtureRegressionBlock(
    std::shared_ptr<const learning::LearnedModel> model)
    : model_(std::move(model)),
      regression_(model_->mixture, SpecOf(*model_).inputs, SpecOf(*model_).outputs) {
  const learning::RegressionSpec& spec = *model_->regression;
  if (spec.generalisation_c) {
    c_ = DeclareNumericParameter({"c", Matrix::Constant(1, 1, *spec.generalisation_c), "1", 0.0,
                                  kInfinity, "generalisation of paper 004 eq 24 (large: plain GMR)",
                                  true, false});
  }
  DeclareVectorInputPort("x", regression_.input_size());
  y_ = DeclareVectorOutputPort("y", regression_.output_size(),
                               &GaussianMixtureRegressionBlock::CalcOutput,
                               DependsOn::AllInputs().Sampled())
           .index();
  if (spec.output_kind == learning::RegressionOutputKind::kCholeskyStiffness) {
    DeclareVectorOutputPort("stiffness", 9, &GaussianMixtureRegressionBlock::CalcStiffness,
                            DependsOn::AllInputs().Sampled());
  }
}

std::unique_ptr<GaussianMixtureRegressionBlock> GaussianMixtureRegressionBlock::FromFile(
    const std::string& path) {
  return std::make_unique<GaussianMixtureRegressionBlock>(
      std::make_shared<const learning::LearnedModel>(learning::ReadModel(path)));
}

void GaussianMixtureRegressionBlock::CalcOutput(const Context& context, VectorView y) const {
  const ConstVectorView x = EvalVectorInput(context, InputPortIndex{0});
  if (c_.is_valid()) {
    regression_.PredictLimited(x, context.get_numeric_parameter_scalar(c_),
                               model_->regression->default_output, y);  // paper 004, eq 26
  } else {
    regression_.Predict(x, y);  // paper 004, eq 22
  }
}

void GaussianMixtureRegressionBlock::CalcStiffness(const Context& context, VectorView k) const {
  // The Cholesky vector through the block's own output "y" (computed once per input, cached).
  const ConstVectorView l = get_output_port(y_).Eval(context);
  const Eigen::Matrix3d stiffness = learning::StiffnessFromCholeskyVector(l);  // eq 15
  for (int i = 0; i < 9; ++i) k[i] = stiffness.data()[i];
}

}  // namespace handsim
