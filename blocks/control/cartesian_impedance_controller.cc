#include "blocks/control/cartesian_impedance_controller.h"

#include <string>

namespace handsim {

CartesianImpedanceController::CartesianImpedanceController(int num_joints, double period)
    : n_(num_joints), sampled_(period > 0) {
  if (num_joints < 1)
    throw DiagramError("CartesianImpedanceController: num_joints must be >= 1, got " +
                       std::to_string(num_joints));
  DeclareVectorInputPort("frame", 18 + 6 * n_);
  DeclareVectorInputPort("pose_d", 12);
  DeclareVectorInputPort("stiffness", 6);
  DeclareVectorInputPort("damping", 6);
  DeclareVectorInputPort("feedforward", n_);
  if (!(period >= 0))
    throw DiagramError("CartesianImpedanceController: period must be >= 0 s (0: continuous)");
  if (sampled_) {
    DeclareDiscreteState(n_);
    DeclareVectorOutputPort("torque", n_, &CartesianImpedanceController::CalcTorque,
                            DependsOn::NoInputs().Sampled());
    DeclarePeriodicDiscreteUpdateEvent(period, 0.0, &CartesianImpedanceController::Update);
  } else {
    DeclareVectorOutputPort("torque", n_, &CartesianImpedanceController::CalcTorque);
  }
}

void CartesianImpedanceController::Update(const Context& context, DiscreteValues* next) const {
  CalcLaw(context, next->get_mutable_vector(DiscreteStateIndex{0}).data());
}

void CartesianImpedanceController::CalcLaw(const Context& context, double* tau) const {
  const ConstVectorView frame = EvalVectorInput(context, InputPortIndex{0});
  const ConstVectorView pose_d = EvalVectorInput(context, InputPortIndex{1});
  const ConstVectorView k = EvalVectorInput(context, InputPortIndex{2});
  const ConstVectorView d = EvalVectorInput(context, InputPortIndex{3});
  const ConstVectorView feedforward = EvalVectorInput(context, InputPortIndex{4});
  const double* p = frame.data();
  const double* R = frame.data() + 3;
  const double* v = frame.data() + 12;
  const double* J = frame.data() + 18;
  const double* pd = pose_d.data();
  const double* Rd = pose_d.data() + 3;
  // Wrench F = K e - D v in base axes.
  double F[6];
  for (int i = 0; i < 3; ++i) F[i] = k[i] * (pd[i] - p[i]) - d[i] * v[i];
  double eR[3] = {0, 0, 0};
  for (int c = 0; c < 3; ++c) {
    const double* r = R + 3 * c;
    const double* rd = Rd + 3 * c;
    eR[0] += 0.5 * (r[1] * rd[2] - r[2] * rd[1]);
    eR[1] += 0.5 * (r[2] * rd[0] - r[0] * rd[2]);
    eR[2] += 0.5 * (r[0] * rd[1] - r[1] * rd[0]);
  }
  for (int i = 0; i < 3; ++i) F[3 + i] = k[3 + i] * eR[i] - d[3 + i] * v[3 + i];
  for (int j = 0; j < n_; ++j) {
    double s = feedforward[j];
    for (int r = 0; r < 6; ++r) s += J[6 * j + r] * F[r];
    tau[j] = s;
  }
}

void CartesianImpedanceController::CalcTorque(const Context& context, VectorView torque) const {
  if (sampled_) {
    torque = context.get_discrete_state(DiscreteStateIndex{0});
  } else {
    CalcLaw(context, torque.data());
  }
}

}  // namespace handsim
