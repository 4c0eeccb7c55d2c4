#include "blocks/control/joint_pd_controller.h"

#include <string>

namespace handsim {

JointPdController::JointPdController(int num_joints) : n_(num_joints) {
  if (num_joints < 1)
    throw DiagramError("JointPdController: num_joints must be >= 1, got " +
                       std::to_string(num_joints));
  for (const char* name : {"q", "qd", "q_d", "qd_d", "kp", "kd", "feedforward"})
    DeclareVectorInputPort(name, n_);
  DeclareVectorOutputPort("torque", n_, &JointPdController::CalcTorque);
}

void JointPdController::CalcTorque(const Context& context, VectorView torque) const {
  const ConstVectorView q = EvalVectorInput(context, InputPortIndex{0}),
                        qd = EvalVectorInput(context, InputPortIndex{1});
  const ConstVectorView q_d = EvalVectorInput(context, InputPortIndex{2}),
                        qd_d = EvalVectorInput(context, InputPortIndex{3});
  const ConstVectorView kp = EvalVectorInput(context, InputPortIndex{4}),
                        kd = EvalVectorInput(context, InputPortIndex{5});
  const ConstVectorView ff = EvalVectorInput(context, InputPortIndex{6});
  for (int i = 0; i < n_; ++i)
    torque[i] = kp[i] * (q_d[i] - q[i]) + kd[i] * (qd_d[i] - qd[i]) + ff[i];
}

}  // namespace handsim
