// The KUKA LWR 4 holding its flange's pose under Cartesian impedance (sampled at 1 kHz, gravity
// compensation as feedforward) while a wrench pushes the flange: the arm of paper 004's match
// task and drawing study. Registered as "lwr_impedance"; bench/arm_impedance runs it for 60 s.
#pragma once

#include <memory>

#include "framework/diagram.h"
#include "plants/robots/robot_model.h"

namespace handsim {

class Constant;
class DiagramBuilder;
class CartesianImpedanceController;
class GravityCompensation;
class RigidBodyTreePlant;

/// The KUKA LWR 4 read once from plants/robots/models/kuka_lwr4.urdf, shared by the diagrams.
std::shared_ptr<const RobotModel> LwrModel();
/// Elbow and wrist bent, away from the singular upright pose (chosen) [rad].
Vector LwrStartPose();

/// The LWR at LwrStartPose with its flange as frame output and wrench input ("lwr"), gravity
/// compensation reading its q ("gravity_compensation"), and the flange's start pose [p; R
/// column-major] (12) as the Constant "pose_d": what paper 004's arm diagrams share.
struct LwrArm {
  RigidBodyTreePlant* plant;
  GravityCompensation* gravity;
  Constant* pose_d;
};
LwrArm AddLwrArm(DiagramBuilder* builder);
/// Closes the arm's loop through a Cartesian impedance controller: the flange frame and the
/// desired pose in (`pose_source`, or the arm's constant pose_d if null), the gravity torque as
/// its feedforward, its torque to the arm. The gains are the caller's.
void ConnectImpedanceController(DiagramBuilder* builder, const LwrArm& arm,
                                const CartesianImpedanceController& controller,
                                const OutputPort* pose_source = nullptr);

struct LwrImpedanceOptions {
  double stiffness = 1000;           ///< translational K [N/m], each axis
  double rotational_stiffness = 10;  ///< [N*m/rad], each axis
  double damping = 60;               ///< translational D [N*s/m]
  double rotational_damping = 0.1;   ///< [N*m*s/rad] (light wrist: D h / I < 2 at 1 kHz)
  double push = 20;                  ///< the push along base y [N]
  double push_start = 1.0;           ///< [s]
  double push_rise = 0.5;            ///< [s], half-cosine ramp
  double period = 1e-3;              ///< controller sample period [s]
};

/// Exported outputs: "q" (7) [rad], "flange_position" (3) [m], "flange_velocity" (6),
/// "torque" (7) [N*m], "push" (6) [N, N*m], "position_d" (3) [m].
std::unique_ptr<Diagram> BuildLwrImpedance(const LwrImpedanceOptions& options = {});

}  // namespace handsim
