// The task-space models of the BERUL fingers and thumb for the controllers of paper 003
// (IsmcTaskController, PostureController): rigid-body dynamics without friction (the controller
// does not know it) and the radial task coordinate r -- cylindrical for the fingers, spherical for
// the thumb -- with J = dr/dq and (dJ/dt) qd, all analytic. Also the controller settings chosen
// for the factory fingers of berul_finger.h / berul_thumb.h, with the reasoning.
#pragma once

#include "blocks/compliance/ismc_task_controller.h"
#include "blocks/compliance/posture_controller.h"
#include "blocks/compliance/task_space_model.h"
#include "plants/berul/berul_finger.h"
#include "plants/berul/berul_thumb.h"

namespace handsim {

/// A BerulFinger's model in its generalised coordinates theta (the plant's "q" output):
/// M = C^T M(q) C, V qd and G likewise reduced (ReduceDynamics), r = |tip - object_center| in the
/// finger plane, J = C^T dr/dq. Friction is not part of it.
class FingerTaskSpaceModel final : public TaskSpaceModel {
 public:
  /// Uses the geometry, masses, coupling, offsets, gravity and object_center of `p`. Throws
  /// DiagramError (naming FingerTaskSpaceModel) for inconsistent sizes or non-positive links.
  explicit FingerTaskSpaceModel(const BerulFingerParameters& p);
  int num_dofs() const override { return num_dofs_; }
  void Compute(const DofVector& q, const DofVector& qd, TaskSpaceTerms* terms) const override;

 private:
  berul::PlanarChain chain_;
  berul::CouplingMatrix coupling_;
  berul::JointVector offset_;
  Eigen::Vector2d center_;
  berul::JointVector actuator_inertia_;
  int num_dofs_;
};

/// A BerulThumb's model in (theta_0, psi) (the plant's "q" output): ComputeThumbDynamics and the
/// spherical radius r = |tip - object_center| in 3D.
class ThumbTaskSpaceModel final : public TaskSpaceModel {
 public:
  /// Throws DiagramError (naming ThumbTaskSpaceModel) for inconsistent sizes.
  explicit ThumbTaskSpaceModel(const BerulThumbParameters& p);
  int num_dofs() const override { return 2; }
  void Compute(const DofVector& q, const DofVector& qd, TaskSpaceTerms* terms) const override;

 private:
  berul::ThumbModel model_;
  Eigen::Vector3d center_;
  Eigen::Vector2d actuator_inertia_;
};

/// ISMC settings for the factory index finger, ring finger and thumb (K_s = 8, K_i = 18 of
/// case 3, G_f = 0.5 m/(N s^2)); Gamma_0 and delta: see the .cc.
IsmcSettings IndexFingerIsmcSettings();
IsmcSettings RingFingerIsmcSettings();
IsmcSettings ThumbIsmcSettings();
/// Posture settings. The paper's (section 5.2): K_v = 4, the index finger's cost (w = 3, 3,
/// phi = 0.45, 1.5 rad) and the thumb's weights (w = 2, 2). Chosen: the thumb's phi = 0.4, 0.6 rad
/// (the paper's -2.5, 1.5 rad is in its own thumb convention: see the .cc), and K_dp, K_SL,
/// delta_SL for these fingers without actuator inertia (the paper's K_dp 2, K_SL 16 / 160 and
/// the loops' values: see the .cc and diagrams/paper003/berul_experiments.cc, Case2Loops).
PostureSettings IndexFingerPostureSettings();
PostureSettings ThumbPostureSettings();

}  // namespace handsim
