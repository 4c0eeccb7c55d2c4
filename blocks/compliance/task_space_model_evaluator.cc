#include "blocks/compliance/task_space_model_evaluator.h"

#include <string>

#include "framework/check.h"

namespace handsim {

TaskSpaceModelEvaluator::TaskSpaceModelEvaluator(std::shared_ptr<const TaskSpaceModel> model)
    : model_(std::move(model)) {
  num_dofs_ = CheckedNumDofs(model_.get(), *this);
  const int n = num_dofs_;
  DeclareVectorInputPort("q", n);
  DeclareVectorInputPort("qd", n);
  // The model value gives the port its type and a context its (fixed-capacity) storage; every
  // field is overwritten by Compute.
  TaskSpaceTerms shape;
  shape.mass = DofMatrix::Zero(n, n);
  shape.coriolis = DofVector::Zero(n);
  shape.gravity = DofVector::Zero(n);
  shape.jacobian = DofVector::Zero(n);
  DeclareAbstractOutputPort("terms", shape, &TaskSpaceModelEvaluator::CalcTerms,
                            DependsOn::AllInputs());
}

void TaskSpaceModelEvaluator::CalcTerms(const Context& context, TaskSpaceTerms* terms) const {
  // The same conversion as the controllers' own evaluation, so that the terms are bit-identical.
  const DofVector q = EvalVectorInput(context, InputPortIndex{0});
  const DofVector qd = EvalVectorInput(context, InputPortIndex{1});
  model_->Compute(q, qd, terms);
}

int CheckedNumDofs(const TaskSpaceModel* model, const System& who) {
  HANDSIM_THROW_UNLESS(model != nullptr, who, "the task-space model must not be null");
  const int n = model->num_dofs();
  HANDSIM_THROW_UNLESS(n >= 1 && n <= kMaxTaskDofs, who,
                       "the model must have 1 to " + std::to_string(kMaxTaskDofs) + " dofs, got " +
                           std::to_string(n));
  return n;
}

const TaskSpaceTerms& SampledModelTerms(const Context& context, InputPortIndex terms_input,
                                        const TaskSpaceModel& model, const DofVector& q,
                                        const DofVector& qd, TaskSpaceTerms* own,
                                        const System& who) {
  if (!terms_input.is_valid()) {
    model.Compute(q, qd, own);
    return *own;
  }
  const TaskSpaceTerms& terms = context.EvalAbstractInput(terms_input).get<TaskSpaceTerms>();
  HANDSIM_THROW_UNLESS(terms.jacobian.size() == model.num_dofs(), who,
                       "model_terms has " + std::to_string(terms.jacobian.size()) +
                           " dofs, the controller's model " + std::to_string(model.num_dofs()) +
                           " (connect the evaluator of the same finger's model)");
  return terms;
}

}  // namespace handsim
