// Paper 002's set-up in its simplest form: three fingers of the Allegro hand (thumb, index,
// middle; URDF) holding a free sphere by their fingertips, each fingertip under a Cartesian
// impedance that pulls it towards the sphere's centre (so it squeezes with about K times the
// distance), gravity compensated; six contact spheres (the three tips and the three distal
// phalanges) against the sphere through plants/bullet. Registered as
// "allegro_grasp"; bench/allegro_grasp runs it for 10 s.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "framework/diagram.h"
#include "plants/robots/robot_model.h"

namespace handsim {

struct AllegroGraspOptions {
  double stiffness = 40;      ///< fingertip impedance K [N/m] (squeeze ~ K * 0.045 m ~ 1.8 N)
  double damping = 0.5;       ///< fingertip D [N*s/m]
  double object_mass = 0.05;  ///< [kg]
  double friction = 0.8;      ///< mu
  /// Controller sample period [s]; 0 (the default): continuous, so that cvode-bdf, which the
  /// stiff contacts need, is not restarted at every sample.
  double period = 0;
};

/// Exported outputs: "object_pose" (7) [m; w, x, y, z], "object_velocity" (6), "normal_force_<tip>"
/// (1) [N] and "point_<tip>" (3) [m] for each of the six contact spheres (thumb_tip, index_tip,
/// middle_tip, thumb_link_3, index_link_3, middle_link_3), "object_contact_wrench" (6)
/// [N, N*m] (the fingertips' total on the sphere), "q" (16) [rad].
std::unique_ptr<Diagram> BuildAllegroGrasp(const AllegroGraspOptions& options = {});

/// The Allegro hand (URDF) as paper 002 grasps with it: the ring finger locked straight, 12
/// joints (index, middle, thumb). Loaded once.
std::shared_ptr<const RobotModel> AllegroThreeFingerHand();
/// The grasping fingertips' frames: "thumb_tip", "index_tip", "middle_tip".
const std::vector<std::string>& AllegroGraspTips();
/// The pre-grasp pose (chosen): index and middle flexed towards the palm normal, the thumb turned
/// into opposition.
Vector AllegroPreGraspPose(const RobotModel& hand);

}  // namespace handsim
