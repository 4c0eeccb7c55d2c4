#include "plants/robots/gravity_compensation.h"

namespace handsim {

GravityCompensation::GravityCompensation(std::shared_ptr<const RobotModel> model,
                                         const Eigen::Vector3d& gravity)
    : model_(std::move(model)) {
  const int n = model_->num_joints();
  gravity_ = DeclareNumericParameter(MakeParameterSpec("gravity", Vector(gravity), "m/s^2", -100,
                                                       100, "gravity the model compensates"));
  DeclareVectorInputPort("q", n);
  // Scratch space per Context (a record: nothing the dynamics depend on is kept in it), so one
  // diagram can run in many threads; allocated with the Context, reused at every evaluation.
  workspace_ = DeclareRecord(Workspace{model_->MakeEvaluation()});
  DeclareVectorOutputPort("torque", n, &GravityCompensation::CalcTorque);
}

void GravityCompensation::CalcTorque(const Context& context, VectorView torque) const {
  Workspace& w = context.get_mutable_record<Workspace>(workspace_);
  const ConstVectorView q = EvalVectorInput(context, InputPortIndex(0));
  const ConstVectorView g = context.get_numeric_parameter(gravity_);
  model_->GravityTorque(q.data(), Eigen::Vector3d(g[0], g[1], g[2]), &w.scratch, torque.data());
}

}  // namespace handsim
