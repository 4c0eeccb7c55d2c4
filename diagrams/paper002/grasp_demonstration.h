// Paper 002's robust-grasp demonstrations (section IV.A and V.B, Figs 6-9), simulated: a human
// demonstrator holds the object (PoseSpringDamper: the demonstrator's own anisotropic grasp
// stiffness about the object's start pose x_r, well damped) while another person perturbs it with
// random pushes and twists; the object's displacements are recorded at 240 Hz (more than 10,000
// samples, as in the paper), and eq 9, K = alpha Sigma^-1 (diagonal, in the object's axes; the
// orientation as roll-pitch-yaw), gives the relative stiffness. Registered as
// "grasp_demonstration" (the glass); the study "robust_grasp_relative_stiffness" runs the four
// grasps of Figs 6-9 and compares the orderings eq 9 recovers with the demonstrator's.
//
// Chosen, with reasons (the paper gives no human data):
//  - The demonstrator's stiffness per grasp realises the ordering each figure's caption states,
//    and nothing of the paper's own values (its section V.B controller setting is the result
//    the paper learned): the axes in tiers, "~" the same tier and "<" the next at 3x (a third
//    of an order of magnitude: a difference a hand shows clearly). The softest axis yields 10 mm
//    to a 1-sigma push and 5 deg to a 1-sigma twist (50 N/m, 0.057 N*m/rad): a give a holding
//    hand shows without regrasping, far above a motion capture's 0.1 mm.
//  - Damping ratio 0.7 on every axis (a human grasp is well damped), from each axis's stiffness
//    and the object's mass or moment of inertia.
//  - The objects: a glass 0.25 kg (7 cm across, 12 cm tall), a cup 0.3 kg (8 cm, 10 cm), a
//    screwdriver 0.1 kg (3 cm, 20 cm): uniform cylinders along the object's z axis.
//  - The perturbation: force 0.5 N and torque 5e-3 N*m (standard deviations per axis), a new
//    random value every 0.05 s (a person's pushes, about 20 a second), independent per axis.
//  - Gravity is off: the demonstrator carries the weight; eq 9 sees only the perturbed motion.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "framework/diagram.h"

namespace handsim {

/// One grasp of Figs 6-9.
struct DemonstrationGrasp {
  std::string name;               ///< "glass"
  std::string figure;             ///< "Fig 6"
  Eigen::Vector3d translational;  ///< the demonstrator's k_t [N/m], object axes
  Eigen::Vector3d rotational;     ///< k_r [N*m/rad], object axes
  double mass;                    ///< [kg]
  double radius, length;          ///< of the cylinder [m]
  std::string ordering;           ///< the caption's claim, as printed (typos corrected)
};
/// The four grasps: the glass, the cup, the screwdriver's side and top grasps.
std::vector<DemonstrationGrasp> DemonstrationGrasps();

/// Exported outputs: "pose" (7) [m; w, x, y, z] of the object (its axes at x_r are the world's,
/// x_r at the origin), "perturbation" (6) [N, N*m]. Parameters of note: "grasp.stiffness",
/// "grasp.damping" (6 each), "object.mass", "object.inertia", "push_<axis>.amplitude" and
/// ".seed" (axes fx, fy, fz, tx, ty, tz).
std::unique_ptr<Diagram> BuildGraspDemonstration(const DemonstrationGrasp& grasp);

struct SignalLog;
/// The displacements x - x_r = [p; roll, pitch, yaw] (R = Rz(yaw) Ry(pitch) Rx(roll)) of every
/// logged row (N x 6) [m, rad].
Matrix DemonstrationDisplacements(const SignalLog& log);

}  // namespace handsim
