#include "blocks/stiffness/stiffness_subsystem.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "framework/check.h"

namespace handsim {

namespace {

[[noreturn]] void Refuse(const std::string& what) {
  throw DiagramError("StiffnessSubsystem: " + what);
}

void RequirePositive(const std::string& name, double value, const std::string& unit) {
  if (!(value > 0) || !std::isfinite(value))
    Refuse(name + " must be finite and > 0 " + unit + ", not " + FormatNumber(value));
}

void CheckSettings(const StiffnessStrategySettings& s) {
  RequirePositive("k_high", s.k_high, "N/m");
  RequirePositive("k_low", s.k_low, "N/m");
  RequirePositive("k_axial", s.k_axial, "N/m");
  RequirePositive("k_rot_high", s.k_rot_high, "N*m/rad");
  RequirePositive("k_rot_low", s.k_rot_low, "N*m/rad");
  if (s.k_low > s.k_high)
    Refuse("k_low (" + FormatNumber(s.k_low) + " N/m) must not exceed k_high (" +
           FormatNumber(s.k_high) + " N/m)");
  if (s.k_rot_low > s.k_rot_high)
    Refuse("k_rot_low (" + FormatNumber(s.k_rot_low) + " N*m/rad) must not exceed k_rot_high (" +
           FormatNumber(s.k_rot_high) + " N*m/rad)");
  if (!(s.compliance_centre_offset >= 0) || !std::isfinite(s.compliance_centre_offset))
    Refuse("compliance_centre_offset must be finite and >= 0 m, not " +
           FormatNumber(s.compliance_centre_offset));
  RequirePositive("joint_stiffness_min", s.joint_stiffness_min, "N*m/rad");
  RequirePositive("joint_stiffness_max", s.joint_stiffness_max, "N*m/rad");
  if (s.joint_stiffness_min > s.joint_stiffness_max)
    Refuse("joint_stiffness_min (" + FormatNumber(s.joint_stiffness_min) +
           " N*m/rad) must not exceed joint_stiffness_max (" + FormatNumber(s.joint_stiffness_max) +
           " N*m/rad)");
  RequirePositive("the sample period", s.period, "s");
  if (s.initial_step < 1 || s.initial_step > 3)
    Refuse("initial_step must be 1, 2 or 3, not " + std::to_string(s.initial_step));
}

void CopyRowMajor(const stiffness::Matrix6d& K, Vector* rows) {
  rows->resize(36);
  Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(rows->data()) = K;
}

}  // namespace

stiffness::Matrix6d StiffnessSubsystem::DesiredGraspStiffness(int step,
                                                              const StiffnessStrategySettings& s) {
  stiffness::Vector6d diagonal;
  switch (step) {
    case 1:  // search along Oy: stiff along it, soft across it (Ox) so that the bolt can centre
      diagonal << s.k_low, s.k_high, s.k_axial, s.k_rot_high, s.k_rot_high, s.k_rot_high;
      return diagonal.asDiagonal();
    case 2:  // search along Ox: the roles of Ox and Oy swap
      diagonal << s.k_high, s.k_low, s.k_axial, s.k_rot_high, s.k_rot_high, s.k_rot_high;
      return diagonal.asDiagonal();
    case 3: {  // penetration: everything soft, diagonal about the bolt tip (compliance centre)
      diagonal << s.k_low, s.k_low, s.k_low, s.k_rot_low, s.k_rot_low, s.k_rot_low;
      stiffness::FramePose tip_in_object;
      tip_in_object.position = Eigen::Vector3d(0, 0, s.compliance_centre_offset);
      return stiffness::TransformStiffness(diagonal.asDiagonal(), tip_in_object);
    }
    default:
      Refuse("there is no step " + std::to_string(step) + " (the strategy has steps 1, 2, 3)");
  }
}

StiffnessSubsystem::StiffnessSubsystem(const stiffness::HandStiffnessModel& model,
                                       const StiffnessStrategySettings& settings)
    : settings_(settings), model_(model) {
  CheckSettings(settings_);
  stiffness::InverseStiffnessOptions options;
  options.k_min = settings_.joint_stiffness_min;
  options.k_max = settings_.joint_stiffness_max;
  for (int step = 1; step <= 3; ++step) {
    const int i = step - 1;
    desired_[i] = DesiredGraspStiffness(step, settings_);
    try {
      solutions_[i] = stiffness::SolveJointStiffness(model_, desired_[i], options);
    } catch (const std::invalid_argument& e) {
      Refuse("the inverse model refused step " + std::to_string(step) + ": " + e.what());
    }
    CopyRowMajor(desired_[i], &desired_rows_[i]);
    CopyRowMajor(solutions_[i].grasp_stiffness, &realised_rows_[i]);
    joint_stiffness_[i] = solutions_[i].joint_stiffness;
  }

  // The settings are listed as parameters so that they appear, with units, wherever parameters
  // are shown; each range is its one value because the inverse model was solved for it.
  const std::string fixed =
      " (fixed: the joint stiffnesses are solved for it at construction; "
      "build a new StiffnessSubsystem to change it)";
  auto declare = [&](const std::string& name, double value, const std::string& unit,
                     const std::string& description) {
    DeclareNumericParameter(name, value, unit, value, value, description + fixed);
  };
  declare("k_high", settings_.k_high, "N/m",
          "translational stiffness of the stiff lateral axis (Oy in step 1, Ox in step 2), > 0");
  declare("k_low", settings_.k_low, "N/m",
          "translational stiffness of the soft axes (Ox in step 1, Oy in step 2, all in step 3), "
          "in (0, k_high]");
  declare("k_axial", settings_.k_axial, "N/m",
          "stiffness along the bolt axis Oz in steps 1 and 2, > 0");
  declare("k_rot_high", settings_.k_rot_high, "N*m/rad",
          "rotational stiffness about Ox, Oy, Oz in steps 1 and 2, > 0");
  declare("k_rot_low", settings_.k_rot_low, "N*m/rad",
          "rotational stiffness in step 3, in (0, k_rot_high]");
  declare("compliance_centre_offset", settings_.compliance_centre_offset, "m",
          "step 3's compliance centre (the bolt tip) along +Oz from the object frame, >= 0");
  declare("joint_stiffness_min", settings_.joint_stiffness_min, "N*m/rad",
          "smallest joint stiffness of the inverse model, > 0");
  declare("joint_stiffness_max", settings_.joint_stiffness_max, "N*m/rad",
          "largest joint stiffness of the inverse model, >= joint_stiffness_min");

  DeclareVectorInputPort("step", 1);
  DeclareDiscreteState(Vector::Constant(1, settings_.initial_step));
  DeclarePeriodicDiscreteUpdateEvent(settings_.period, 0.0, &StiffnessSubsystem::Update);
  DeclareVectorOutputPort("grasp_stiffness", 36, &StiffnessSubsystem::CalcGraspStiffness,
                          DependsOn::NoInputs().Sampled());
  DeclareVectorOutputPort("joint_stiffness", model_.num_joints(),
                          &StiffnessSubsystem::CalcJointStiffness, DependsOn::NoInputs().Sampled());
  DeclareVectorOutputPort("realised_grasp_stiffness", 36,
                          &StiffnessSubsystem::CalcRealisedGraspStiffness,
                          DependsOn::NoInputs().Sampled());
}

const stiffness::InverseStiffnessResult& StiffnessSubsystem::solution(int step) const {
  if (step < 1 || step > 3) Refuse("there is no step " + std::to_string(step));
  return solutions_[step - 1];
}

const stiffness::Matrix6d& StiffnessSubsystem::desired_grasp_stiffness(int step) const {
  if (step < 1 || step > 3) Refuse("there is no step " + std::to_string(step));
  return desired_[step - 1];
}

void StiffnessSubsystem::Update(const Context& context, DiscreteValues* next) const {
  const double u = EvalVectorInput(context, InputPortIndex{0})[0];
  VectorView step = next->get_mutable_vector(kStepState);
  step[0] = context.get_discrete_state(kStepState)[0];
  // Only a value within round-off of 1, 2 or 3 selects a step; anything else holds.
  if (!std::isfinite(u)) return;
  const double nearest = std::round(u);
  if (std::abs(u - nearest) <= 1e-6 && nearest >= 1 && nearest <= 3) step[0] = nearest;
}

int StiffnessSubsystem::HeldStep(const Context& context) const {
  // The update keeps it in {1, 2, 3}; clamp anyway, should someone set the state by hand.
  const double step = context.get_discrete_state(kStepState)[0];
  return step >= 3 ? 3 : step >= 2 ? 2 : 1;
}

void StiffnessSubsystem::CalcGraspStiffness(const Context& context, VectorView y) const {
  y = desired_rows_[HeldStep(context) - 1];
}

void StiffnessSubsystem::CalcJointStiffness(const Context& context, VectorView y) const {
  y = joint_stiffness_[HeldStep(context) - 1];
}

void StiffnessSubsystem::CalcRealisedGraspStiffness(const Context& context, VectorView y) const {
  y = realised_rows_[HeldStep(context) - 1];
}

}  // namespace handsim
