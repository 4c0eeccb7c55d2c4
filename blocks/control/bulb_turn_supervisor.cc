#include "blocks/control/bulb_turn_supervisor.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "blocks/control/object_impedance_controller.h"
#include "framework/check.h"

namespace handsim {

namespace {
// The discrete state.
constexpr int kPhase = 0, kStart = 1, kTurns = 2, kStage = 3, kFirstSlip = 4, kSlipped = 5,
              kRotation = 6, kOrigin = 15, kDistance = 18, kOpenPose = 21;
// The inputs.
constexpr int kAnySlip = 3, kImpedanceTorque = 4, kPositionTorque = 5, kJoints = 6;

int PhaseOf(const Context& context) {
  return static_cast<int>(context.get_discrete_state()[kPhase]);
}
}  // namespace

BulbTurnSupervisor::BulbTurnSupervisor(const BulbTurnSupervisorOptions& o)
    : n_(static_cast<int>(o.grasp_pose.size())),
      extra_turns_(o.extra_turns),
      max_turns_(o.max_turns),
      grasp_pose_(o.grasp_pose),
      open_pose_(o.open_pose) {
  HANDSIM_THROW_UNLESS(n_ > 0, *this, "option 'grasp_pose' is empty");
  HANDSIM_THROW_UNLESS(o.open_pose.size() == n_, *this,
                       "option 'open_pose' has " + std::to_string(o.open_pose.size()) +
                           " joints, 'grasp_pose' " + std::to_string(n_));
  HANDSIM_THROW_UNLESS(o.extra_turns >= 0 && o.max_turns >= 1, *this,
                       "options 'extra_turns' must be >= 0 and 'max_turns' >= 1");
  k1_ = DeclarePositiveParameter("turn_stiffness", o.turn_stiffness, "N*m/rad",
                                 "k_ry of stage one (Algorithm 1: 1e-3 N*m/deg)", 10);
  dk_ = DeclareNumericParameter("turn_stiffness_step", o.turn_stiffness_step, "N*m/rad", 0, 10,
                                "k_ry's rise per stage-two turn (errata: 0.75e-3 N*m/deg)");
  d_ = DeclareNumericParameter("turn_damping", o.turn_damping, "N*m*s/rad", 0, 1,
                               "d_ry about the virtual frame's y axis");
  kg1_ = DeclarePositiveParameter("grasp_stiffness", o.grasp_stiffness, "N/m",
                                  "K_gi of stage one (Algorithm 1: 12 N/m)", 1e4);
  dkg_ = DeclareNumericParameter("grasp_stiffness_step", o.grasp_stiffness_step, "N/m", 0, 1e4,
                                 "K_gi's rise per stage-two turn (errata: 2.5 N/m)");
  ratio_ = DeclareNumericParameter(
      MakeParameterSpec("grasp_distance_ratio", Matrix::Constant(1, 1, o.grasp_distance_ratio), "1",
                        0, 1, "L_i / |dp_i| at the turn's start (Algorithm 1: 0.5)", true));
  angle_ = DeclarePositiveParameter("turn_angle", o.turn_angle, "rad",
                                    "x_r, the reference's turn per re-grasp (Algorithm 1: 60 deg)",
                                    3.14159265358979323846);
  turn_time_ = DeclarePositiveParameter("turn_duration", o.turn_duration, "s",
                                        "the turn phase (the paper's 1000 slerp steps)", 1e3);
  open_time_ = DeclarePositiveParameter("open_duration", o.open_duration, "s",
                                        "the fingers opening off the bulb", 1e3);
  return_time_ =
      DeclarePositiveParameter("return_duration", o.return_duration, "s",
                               "the fingers going to the open pose, clear of the bulb", 1e3);
  reach_time_ = DeclarePositiveParameter("reach_duration", o.reach_duration, "s",
                                         "the fingers going back to the grasp pose", 1e3);
  for (int i = 1; i <= 3; ++i) DeclareVectorInputPort("point_" + std::to_string(i), 3);
  DeclareVectorInputPort("any_slip", 1);
  DeclareVectorInputPort("impedance_torque", n_);
  DeclareVectorInputPort("position_torque", n_);
  DeclareVectorInputPort("q", n_);
  Vector initial = Vector::Zero(kOpenPose + n_);
  initial.tail(n_) = open_pose_;
  initial[kPhase] = kReach;
  initial[kFirstSlip] = -1;
  DeclareDiscreteState(initial);
  DeclareVectorOutputPort("torque", n_, &BulbTurnSupervisor::CalcTorque,
                          DependsOn::Inputs({"impedance_torque", "position_torque"}));
  DeclareVectorOutputPort("joint_reference", n_, &BulbTurnSupervisor::CalcJointReference,
                          DependsOn::NoInputs().Sampled());
  DeclareVectorOutputPort("x_r", 12, &BulbTurnSupervisor::CalcReference, DependsOn::NoInputs());
  DeclareVectorOutputPort("xd_r", 6, &BulbTurnSupervisor::CalcReferenceRate, DependsOn::NoInputs());
  DeclareVectorOutputPort("stiffness", 6, &BulbTurnSupervisor::CalcStiffness,
                          DependsOn::NoInputs().Sampled());
  DeclareVectorOutputPort("damping", 6, &BulbTurnSupervisor::CalcDamping,
                          DependsOn::NoInputs().Sampled());
  DeclareVectorOutputPort("grasp_stiffness", 3, &BulbTurnSupervisor::CalcGraspStiffness,
                          DependsOn::NoInputs().Sampled());
  DeclareVectorOutputPort("grasp_distance", 3, &BulbTurnSupervisor::CalcGraspDistance,
                          DependsOn::NoInputs().Sampled());
  DeclareVectorOutputPort("progress", 5, &BulbTurnSupervisor::CalcProgress,
                          DependsOn::NoInputs().Sampled());
  DeclareVectorOutputPort(
      "finished", 1, [](const Context& c, VectorView y) { y[0] = PhaseOf(c) == kDone; },
      DependsOn::NoInputs().Sampled());
  DeclareWitnessFunction("phase_end", WitnessDirection::kRising, &BulbTurnSupervisor::PhaseEndGuard,
                         &BulbTurnSupervisor::OnPhaseEnd);
  DeclareWitnessFunction("slip", WitnessDirection::kRising, &BulbTurnSupervisor::SlipGuard,
                         &BulbTurnSupervisor::OnSlip);
}

double BulbTurnSupervisor::PhaseDuration(const Context& context, int phase) const {
  switch (phase) {
    case kReach:
      return context.get_numeric_parameter_scalar(reach_time_);
    case kTurn:
      return context.get_numeric_parameter_scalar(turn_time_);
    case kOpen:
      return context.get_numeric_parameter_scalar(open_time_);
    case kReturn:
      return context.get_numeric_parameter_scalar(return_time_);
    default:
      return kInfinity;
  }
}

double BulbTurnSupervisor::PhaseEndGuard(const Context& context) const {
  const ConstVectorView d = context.get_discrete_state();
  const int phase = static_cast<int>(d[kPhase]);
  if (phase == kDone) return -1;
  return context.get_time() - (d[kStart] + PhaseDuration(context, phase));
}

// Once the turn has slipped the guard stays below zero: later slips of the same turn change
// nothing, so they need no event.
double BulbTurnSupervisor::SlipGuard(const Context& context) const {
  const ConstVectorView d = context.get_discrete_state();
  if (PhaseOf(context) != kTurn || d[kSlipped] != 0) return -0.5;
  return EvalVectorInput(context, InputPortIndex(kAnySlip))[0] - 0.5;
}

void BulbTurnSupervisor::OnSlip(const Context& /*context*/, State* state) const {
  VectorView d = state->get_mutable_discrete_state();
  d[kSlipped] = 1;
  if (d[kFirstSlip] < 0) d[kFirstSlip] = d[kTurns];
}

void BulbTurnSupervisor::OnPhaseEnd(const Context& context, State* state) const {
  VectorView d = state->get_mutable_discrete_state();
  d[kStart] = context.get_time();
  switch (static_cast<int>(d[kPhase])) {
    case kReach: {  // SetGrasp: the virtual frame and L_i where the fingers now touch
      const ObjectImpedanceController::VirtualFrame vf =
          ObjectImpedanceController::ComputeVirtualFrame(
              EvalVectorInput(context, InputPortIndex(0)),
              EvalVectorInput(context, InputPortIndex(1)),
              EvalVectorInput(context, InputPortIndex(2)));
      const double ratio = context.get_numeric_parameter_scalar(ratio_);
      for (int i = 0; i < 3; ++i)
        d[kDistance + i] =
            ratio *
            (vf.origin - Eigen::Vector3d(EvalVectorInput(context, InputPortIndex(i)))).norm();
      Eigen::Map<Eigen::Matrix3d>(d.data() + kRotation) = vf.rotation;
      d.segment<3>(kOrigin) = vf.origin;
      d[kSlipped] = 0;
      d[kPhase] = kTurn;
      break;
    }
    case kTurn: {
      // Open from where the turn left the fingers, so that they leave the bulb instead of
      // dragging it back along the way to the open pose.
      d.segment(kOpenPose, n_) =
          Eigen::VectorXd(EvalVectorInput(context, InputPortIndex(kJoints))) + open_pose_ -
          grasp_pose_;
      d[kTurns] += 1;
      d[kPhase] = kOpen;
      if (d[kStage] == 0) {
        if (d[kSlipped] != 0 && extra_turns_ > 0)
          d[kStage] = 1;  // Algorithm 1: DetectSlip ends stage one
        else if (d[kSlipped] != 0 || d[kTurns] >= max_turns_)
          d[kPhase] = kDone;
      } else if (d[kStage] >= extra_turns_) {
        d[kPhase] = kDone;
      } else {
        d[kStage] += 1;
      }
      break;
    }
    case kOpen:
      d[kPhase] = kReturn;
      break;
    case kReturn:
      d[kPhase] = kReach;
      break;
    default:
      break;
  }
}

double BulbTurnSupervisor::TurnFraction(const Context& context) const {
  const ConstVectorView d = context.get_discrete_state();
  if (PhaseOf(context) != kTurn) return 0;
  return std::clamp(
      (context.get_time() - d[kStart]) / context.get_numeric_parameter_scalar(turn_time_), 0.0,
      1.0);
}

void BulbTurnSupervisor::CalcTorque(const Context& context, VectorView y) const {
  const bool impedance = PhaseOf(context) == kTurn;
  y = EvalVectorInput(context, InputPortIndex(impedance ? kImpedanceTorque : kPositionTorque));
}

void BulbTurnSupervisor::CalcJointReference(const Context& context, VectorView y) const {
  const int phase = static_cast<int>(context.get_discrete_state()[kPhase]);
  if (phase == kOpen || phase == kDone)
    y = context.get_discrete_state().segment(kOpenPose, n_);
  else if (phase == kReturn)
    y = open_pose_;
  else
    y = grasp_pose_;
}

// x_r(t) = Rot(r_y, s angle) R_0: the slerp from R_0 to the turned frame, about R_0's y axis.
void BulbTurnSupervisor::CalcReference(const Context& context, VectorView y) const {
  const ConstVectorView d = context.get_discrete_state();
  const Eigen::Matrix3d R0 = Eigen::Map<const Eigen::Matrix3d>(d.data() + kRotation);
  y.head<3>() = d.segment<3>(kOrigin);
  if (R0.isZero()) {  // before the first grasp: no frame yet, and the output is not used
    y.tail<9>() << 1, 0, 0, 0, 1, 0, 0, 0, 1;
    return;
  }
  const double turned = TurnFraction(context) * context.get_numeric_parameter_scalar(angle_);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(turned, R0.col(1)).toRotationMatrix() * R0;
  for (int c = 0; c < 3; ++c) y.segment<3>(3 + 3 * c) = R.col(c);
}

void BulbTurnSupervisor::CalcReferenceRate(const Context& context, VectorView y) const {
  const ConstVectorView d = context.get_discrete_state();
  y.setZero();
  // Zero once the turn is complete: the integrator may step past the phase's end before the
  // witness stops it there, and must see the reference at rest.
  if (PhaseOf(context) != kTurn || TurnFraction(context) >= 1) return;
  const double rate = context.get_numeric_parameter_scalar(angle_) /
                      context.get_numeric_parameter_scalar(turn_time_);
  y.tail<3>() = rate * d.segment<3>(kRotation + 3);  // about R_0's y axis
}

void BulbTurnSupervisor::CalcStiffness(const Context& context, VectorView y) const {
  y.setZero();
  y[4] = context.get_numeric_parameter_scalar(k1_) +
         context.get_discrete_state()[kStage] * context.get_numeric_parameter_scalar(dk_);
}

void BulbTurnSupervisor::CalcDamping(const Context& context, VectorView y) const {
  y.setZero();
  y[4] = context.get_numeric_parameter_scalar(d_);
}

void BulbTurnSupervisor::CalcGraspStiffness(const Context& context, VectorView y) const {
  y.setConstant(context.get_numeric_parameter_scalar(kg1_) +
                context.get_discrete_state()[kStage] * context.get_numeric_parameter_scalar(dkg_));
}

void BulbTurnSupervisor::CalcGraspDistance(const Context& context, VectorView y) const {
  y = context.get_discrete_state().segment<3>(kDistance);
}

void BulbTurnSupervisor::CalcProgress(const Context& context, VectorView y) const {
  const ConstVectorView d = context.get_discrete_state();
  y[0] = d[kPhase];
  y[1] = d[kTurns];
  y[2] = d[kStage];
  y[3] = d[kFirstSlip];
  y[4] = d[kSlipped];
}

}  // namespace handsim
