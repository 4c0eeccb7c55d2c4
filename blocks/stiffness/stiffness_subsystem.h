// StiffnessSubsystem: the stiffness subsystem of paper 000's Fig 3, switched by the assembly
// strategy of its section 2. It holds the strategy's three desired grasp stiffnesses and the
// joint stiffnesses that best realise each (the inverse model, solved once at construction).
#pragma once

#include <array>

#include "blocks/stiffness/grasp_stiffness.h"
#include "framework/leaf_system.h"

namespace handsim {

/// The strategy's settings. Units and valid ranges are given per field; the constructor refuses
/// anything else. All are structural: the inverse model is solved for them at construction.
struct StiffnessStrategySettings {
  /// Translational stiffness of the stiff lateral axis [N/m], > 0: Oy in step 1, Ox in step 2.
  double k_high = 5000;
  /// Translational stiffness of the soft axes [N/m], in (0, k_high]: Ox in step 1, Oy in step 2,
  /// all three in step 3.
  double k_low = 500;
  /// Stiffness along the bolt axis Oz in steps 1 and 2 [N/m], > 0 (the axis the bolt is pushed
  /// along with F_c; the paper does not set it: chosen between k_low and k_high).
  double k_axial = 2000;
  /// Rotational stiffness about Ox, Oy (and Oz) in steps 1 and 2 [N m/rad], > 0: keeps the
  /// bolt's orientation while it searches for the hole.
  double k_rot_high = 0.1;
  /// Rotational stiffness about the three axes in step 3 [N m/rad], in (0, k_rot_high].
  double k_rot_low = 0.01;
  /// Step 3's compliance centre: the bolt tip at (0, 0, offset) in the object frame C, i.e.
  /// `offset` [m] >= 0 along the bolt axis from the contacts' plane (ThreeFingerBoltGrasp's C).
  double compliance_centre_offset = 0.04;
  /// Bounds of every joint stiffness of the inverse model [N m/rad]: 0 < min <= max < inf.
  double joint_stiffness_min = 0.05;
  double joint_stiffness_max = 50;
  /// Sample period of the "step" input [s], > 0.
  double period = 1e-3;
  /// The step held until the input first gives a valid one: 1, 2 or 3.
  int initial_step = 1;
};

class StiffnessSubsystem final : public LeafSystem {
 public:
  /// `model`: the hand holding the object in the grasp configuration (Jacobians, links, contact
  /// frames; see stiffness::HandStiffnessModel). The three desired grasp stiffnesses (about C's
  /// origin, in C; see DesiredGraspStiffness) are turned into joint stiffnesses by
  /// stiffness::SolveJointStiffness within [joint_stiffness_min, joint_stiffness_max].
  ///
  /// Input "step" (size 1): the strategy's step, sampled every `period` s (from t = 0). A sample
  /// within 1e-6 of 1, 2 or 3 selects that step; anything else (0, 2.5, NaN, ...) holds the last
  /// valid step (initially `initial_step`).
  /// Outputs (the held step's values, so they do not depend on the input directly; they change
  /// at the sample after the input does):
  ///   "grasp_stiffness" (36): the desired 6 x 6 grasp stiffness, row-major [N/m, N/rad,
  ///     N m/rad];
  ///   "joint_stiffness" (m = model.num_joints(), 9 for ThreeFingerBoltGrasp: finger after finger,
  ///     joint after joint) [N m/rad], from the inverse model;
  ///   "realised_grasp_stiffness" (36): the grasp stiffness these joint stiffnesses give (eq 11),
  ///     row-major.
  /// Parameters (listed with their units; each fixed to its construction value, its range is
  /// that one value, because the joint stiffnesses are solved for it at construction):
  /// "k_high", "k_low", "k_axial" [N/m], "k_rot_high", "k_rot_low" [N*m/rad],
  /// "compliance_centre_offset" [m], "joint_stiffness_min", "joint_stiffness_max" [N*m/rad].
  ///
  /// Throws DiagramError for a setting outside its range or a model the inverse model refuses
  /// (a singular configuration, a finger without structural compliance that cannot yield).
  /// `model` is the hand's grasp (paper 000's: assembly::ThreeFingerBoltGrasp() in
  /// plants/assembly): the block knows no hand of its own.
  explicit StiffnessSubsystem(const stiffness::HandStiffnessModel& model,
                              const StiffnessStrategySettings& settings = {});

  /// The desired grasp stiffness of `step` (1, 2, 3) about C's origin, in C coordinates:
  ///   step 1: diag(k_low, k_high, k_axial, k_rot_high, k_rot_high, k_rot_high);
  ///   step 2: diag(k_high, k_low, k_axial, k_rot_high, k_rot_high, k_rot_high);
  ///   step 3: diag(k_low, k_low, k_low, k_rot_low, k_rot_low, k_rot_low) about the bolt tip
  ///     (0, 0, compliance_centre_offset), moved to C (stiffness::TransformStiffness), so that a
  ///     force through the tip translates the bolt without turning it.
  /// No range checks (the constructor does them).
  static stiffness::Matrix6d DesiredGraspStiffness(int step,
                                                   const StiffnessStrategySettings& settings);

  const StiffnessStrategySettings& settings() const { return settings_; }
  const stiffness::HandStiffnessModel& model() const { return model_; }
  /// The inverse model's result for `step` (1, 2, 3).
  const stiffness::InverseStiffnessResult& solution(int step) const;
  const stiffness::Matrix6d& desired_grasp_stiffness(int step) const;
  int num_joints() const { return model_.num_joints(); }

  /// Discrete state group 0 holds the step (1, 2 or 3).
  static constexpr DiscreteStateIndex kStepState{0};

 private:
  void Update(const Context& context, DiscreteValues* next) const;
  int HeldStep(const Context& context) const;
  void CalcGraspStiffness(const Context& context, VectorView y) const;
  void CalcJointStiffness(const Context& context, VectorView y) const;
  void CalcRealisedGraspStiffness(const Context& context, VectorView y) const;

  StiffnessStrategySettings settings_;
  stiffness::HandStiffnessModel model_;
  std::array<stiffness::Matrix6d, 3> desired_;
  std::array<stiffness::InverseStiffnessResult, 3> solutions_;
  // Row-major copies of the outputs, so that the hot path only copies a vector.
  std::array<Vector, 3> desired_rows_, realised_rows_, joint_stiffness_;
};

}  // namespace handsim
