// Paper 004's match-lighting task (section 5.2, Fig 8, Table 1): the KUKA LWR 4 under joint
// impedance (eq 5-6) holds a match and strikes it along a matchbox's strip. The joint reference
// comes from one demonstration encoded by a Gaussian process over time (eq 17); the elbow's
// stiffness is constant high (1000 N*m/rad, every joint), constant low (50 N*m/rad at the elbow)
// or the profile taught by wiggling the elbow in the striking phase, encoded by a second GP.
// Per trial the box's strip lies a little off where it was demonstrated and the match's strength
// varies (MatchStrike's parameters), so Table 1's outcomes are a Monte Carlo over trials.
//
// Chosen, with reasons (the paper gives neither the task's geometry nor its match):
//  - the tool: a 0.2 kg match holder on the flange, the match head 0.12 m beyond it;
//  - the gravity compensation knows the arm and the holder (correct load data);
//  - damping D_i = 2 zeta sqrt(K_i M_ii(q_0)) with zeta = 0.7, the LWR joint impedance's
//    damping ratio (eq 6 with nu_i = 2 zeta sqrt(M_ii));
//  - the strip's normal along the head's motion for the elbow alone (the paper: elbow motion is
//    about perpendicular to the box), the stroke 40 mm along the strip;
//  - the demonstration: the teacher guided the arm so that the match pressed the strip with
//    1.85 N, the middle of the window between lighting (1 N) and breaking (2.7 N): the recorded
//    path runs 1.85 N / 600 N/m = 3.1 mm inside the strip;
//  - per trial the strip is off by N(0, 2 mm) along its normal and the match breaks at
//    N(2.7 N, 16 %) (the coefficient of variation of wood's bending strength, USDA Wood Handbook
//    FPL-GTR-190, Table 5-6).
#pragma once

#include <memory>
#include <random>
#include <string>

#include "framework/diagram.h"
#include "learning/gaussian_process.h"
#include "plants/robots/robot_model.h"

namespace handsim {

enum class MatchStiffness {
  kConstantHigh,      ///< 1000 N*m/rad at every joint
  kConstantLowElbow,  ///< 50 N*m/rad at the elbow, 1000 elsewhere
  kLearned,           ///< the taught elbow profile (GP), 1000 elsewhere
};
const char* MatchStiffnessName(MatchStiffness regime);

/// A trial's length [s]: hold, approach, strike, retract.
inline constexpr double kMatchDuration = 5.0;

/// The task's geometry and its demonstration, computed once.
struct MatchTask {
  std::shared_ptr<const RobotModel> arm_and_tool;  ///< the LWR with the holder and "match_head"
  Vector q0;                                       ///< start pose [rad]
  Eigen::Vector3d surface_point;                   ///< on the strip, as demonstrated [m]
  Eigen::Vector3d surface_normal;                  ///< out of the box
  Eigen::Vector3d stroke_direction;                ///< along the strip
  double demonstrated_depth = 0;                   ///< [m] inside the strip
  double strike_start = 0, strike_end = 0;         ///< the striking phase [s]
  double duration = 0;                             ///< [s]
  std::shared_ptr<const learning::GaussianProcess> reference;  ///< q_d(t), 7 outputs [rad]
  Vector damping_factor;                                       ///< nu_i [kg^(1/2)*m]
};
const MatchTask& TheMatchTask();

/// The elbow's taught stiffness profile: the teaching run (the arm at 1000 N*m/rad following
/// the reference without a match, the teacher wiggling the elbow in the striking phase, paper
/// 004's joint-space perturbation interface) recorded and encoded by a GP over time.
std::shared_ptr<const learning::GaussianProcess> TaughtElbowStiffness();

std::unique_ptr<Diagram> BuildMatchLighting(MatchStiffness regime);

}  // namespace handsim
