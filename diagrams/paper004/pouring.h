// Paper 004's pouring task (section 5.1, Figs 4-7): the 7-joint Barrett WAM (URDF) holds a bottle
// and brings it to a glass under Cartesian impedance (eq 2-4) at 500 Hz. Everything the paper
// taught by hand is simulated here, step by step:
//  1. the reach: minimum-jerk demonstrations from four starts, learned as a stable dynamical
//     system (SEDS, section 5.1.1) relative to the glass;
//  2. the default stiffness (Fig 5): the arm holds its start while the simulated teacher wiggles
//     it along all three axes at once (a "spherical" perturbation); eq 8 lowers K_P from k_max;
//     the K_P when the wiggle stops is the default;
//  3. three teaching runs (Fig 6a-b): the arm reaches from three starts at the default stiffness
//     while the teacher grips the forearm's skin as it comes near the glass; eq 12 stiffens it;
//     the samples (x - x*, Cholesky vector l of K_P, eq 15) where the grip is felt give a GMM
//     with K = 2 (eq 16);
//  4. the autonomous runs: the DS's set point (eq 13) and the slerped orientation (eq 14), K_P
//     from the limited-generalisation GMR (eq 24-26, going back to the default far from the data)
//     at every sample. Registered as "pouring", "pouring_glass_moved" (Fig 6c),
//     "pouring_push_pouring" (Fig 6d) and "pouring_push_reaching" (Fig 6e); the teaching steps as
//     "pouring_default_stiffness" (Fig 5) and "pouring_teaching" (Fig 6a-b). The study
//     "pouring_fig7" gives Fig 7 (the largest eigenvalue of K_P against the distance to the glass
//     in the xy-plane) and "pouring_pushes" compares the two pushes.
//
// Chosen, with reasons (the paper gives none of these):
//  - The bottle: 0.6 kg (a full 0.5 l soda bottle), 0.25 m long, gripped at its middle 0.04 m
//    beyond the flange with its axis across the flange; the controlled frame is its mouth, 0.125 m
//    from the grip, so that tilting it to pour turns it about the mouth, which stays over the
//    glass. The gravity compensation knows the bottle (the load is identified).
//  - The glass: the pouring point x* (the mouth while pouring) at (0.65, 0, 0) m in the WAM's base
//    frame (its shoulder); the glass's radius 0.035 m (a tumbler) is the success measure's
//    tolerance.
//  - Orientations: r^a the bottle upright at the start (the paper recorded it from the robot, as
//    here), the hand (the flange's z) pointing forward along base x; r^b the bottle turned by -90
//    degrees about base x (the wrist's roll), its neck horizontal towards +y: a full bottle pours.
//    (+90 degrees, towards -y, is out of the WAM's reach within its wrist's limits.)
//  - The demonstrations: four starts 0.27-0.44 m from x*, 0.15-0.3 m above it (a bottle is
//    carried above the table), each a minimum-jerk reach of 3 s with a 5 cm rise on the way (over
//    the table's clutter) and 1 s at rest at x*, sampled at 50 Hz; SEDS with K = 2. The starts
//    are where the WAM holds the bottle upright with the hand forward: nearer the shoulder the
//    wrist's pitch (joint 6) runs out of range. The first is the autonomous runs' start, the first
//    three the teaching runs'.
//  - K_R = 1 N*m/rad about each of the mouth's axes: D_R = nu K_R^1/2 = 2 N*m*s/rad keeps the
//    sampled damping D T / I below 2 for the bottle's 3.3e-3 kg*m^2 on the wrist's roll at 500 Hz
//    (1.2, plus 0.6 from the translational damping at k_max through the mouth's 0.125 m lever).
//    Eq 4c's nu = 2 (critical damping of 1 kg*m^2) overdamps this light wrist: the bottle follows
//    the slerped orientation with a lag of about D_R / K_R = 2 s, so the runs last 14 s.
//  - The default teaching: wiggles of 8 N along x, y and z at 2, 3 and 5 Hz (inside the paper's
//    0.5-10 Hz band, each a whole number of cycles in the 1 s window, so the window's covariance
//    is isotropic: 32 N^2 on each axis), for 4 s; lambda_low = 5 N^2, lambda_high = 40 N^2 as in
//    teaching_fig2 (the interaction is the teacher's force, as a wrist sensor reads it). Eq 8 then
//    gives about 283 N/m, "uniformly low": below k_d = 535 N/m. The amplitude is what sets it.
//  - The teaching grip: 50 N from 5 cm of x* on, closing from 15 cm (ProximityGrip): with the skin
//    (4e-3 m^2 palm) 12500 Pa = psi_high, so eq 12 reaches k_max = 1000 N/m at the glass;
//    psi_low = 2500 Pa (teaching_fig2's). Samples are recorded every 20 ms where psi > psi_low
//    (the "interaction detected" of section 5.1.3) for 8 s per run. The teaching runs' k_d is the
//    mean of the default's eigenvalues (the interface's k_d is one number; the default is
//    isotropic to 1 %, tested, so the rotation onto Q_def changes nothing).
//  - The GMM's covariance floor (1 cm)^2 = 1e-4 on every variable: the teaching runs track the
//    set point within millimetres, and the stiffness taught at the glass should hold over the
//    centimetre that a push or the glass's tracking moves the bottle, not only on the
//    millimetre-wide path the runs took (the floor's effect on l, ~17-32 sqrt(N/m), is nil).
//  - z = 0.5 in eq 25 (c = 1.72): the middle of the map's range.
//  - The push (Fig 6d-e): 10 N along base y at the mouth, 0.2 s up, 0.6 s held, 0.2 s down (a
//    firm nudge; at k_max it moves the mouth by 1 cm, at the default by 3.5 cm): while reaching
//    from 1 s (0.3 m from the glass), while pouring from 10 s (tilted by about 70 degrees).
//  - The glass moved (Fig 6c): 0.1 m along base x from 1.5 s to 3.5 s, while the bottle reaches.
//    Pouring there, the wrist's roll (joint 7) meets its 3 rad limit.
//  - rk4 with a 2 ms step, one per control sample (the controller holds its torque between
//    samples).
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "framework/diagram.h"
#include "learning/model_io.h"
#include "learning/stable_ds.h"
#include "plants/robots/robot_model.h"

namespace handsim {

/// The task's geometry, its demonstrations and the learned reach, computed once.
struct PouringTask {
  std::shared_ptr<const RobotModel> arm_and_bottle;  ///< the WAM with the bottle, "bottle_mouth"
  Eigen::Vector3d pouring_point = Eigen::Vector3d::Zero();  ///< x* at the start [m], base frame
  std::vector<Eigen::Vector3d> starts;  ///< the mouth's demonstrated starts, relative to x* [m]
  std::vector<Vector> start_poses;      ///< joint positions with the mouth there, upright [rad]
  Eigen::Quaterniond rest = Eigen::Quaterniond::Identity();      ///< r^a, the mouth upright
  Eigen::Quaterniond pour = Eigen::Quaterniond::Identity();      ///< r^b, turned to pour
  Vector pour_pose;                                              ///< joints at x*, turned to pour
  Eigen::MatrixXd demo_positions, demo_velocities;               ///< relative to x* [m, m/s]
  std::shared_ptr<const learning::StableDynamicalSystem> reach;  ///< SEDS, target at 0
};
const PouringTask& ThePouringTask();

/// The glass's radius [m]: the mouth must be within it, horizontally, when pouring starts.
inline constexpr double kGlassRadius = 0.035;
/// The run's length [s].
inline constexpr double kPouringDuration = 14.0;

/// Step 2 (Fig 5): the default stiffness K_P [N/m] taught by the spherical wiggle.
Eigen::Matrix3d TaughtDefaultStiffness();

/// Step 3: the samples of the three teaching runs (rows: x - x* (3) [m], l (6) [sqrt(N/m)]) and
/// the learned model (GMM with K = 2, limited generalisation back to the default's l).
struct PouringStiffnessModel {
  Eigen::MatrixXd samples;
  std::vector<int> samples_per_run;
  std::shared_ptr<const learning::LearnedModel> model;
};
const PouringStiffnessModel& TaughtPouringStiffness();

enum class PouringVariant {
  kNominal,       ///< "pouring"
  kGlassMoved,    ///< "pouring_glass_moved", Fig 6c
  kPushPouring,   ///< "pouring_push_pouring", Fig 6d
  kPushReaching,  ///< "pouring_push_reaching", Fig 6e
};

/// The push's timing [s] for a push variant: from `start`, 0.2 s up, held, 0.2 s down by `end`.
struct PouringPush {
  double start = 0, end = 0;
};
PouringPush PushOf(PouringVariant variant);

/// An autonomous run. Exported outputs: "mouth_position" (3) [m], "mouth_rotation" (9),
/// "pose_d" (12) (the set point and R_d), "w" (1), "glass" (3) x* [m], "relative_position" (3)
/// x - x* [m], "stiffness" (9) K_P [N/m], "q" (7) [rad], "torque" (7) [N*m], and with a push
/// "push" (6) [N, N*m].
std::unique_ptr<Diagram> BuildPouring(PouringVariant variant);

/// Step 2's run (Fig 5): the arm holding its start while the teacher wiggles it. Outputs
/// "stiffness" (9) [N/m], "covariance" (9) [N^2], "interaction" (3) [N], "mouth_position" (3).
std::unique_ptr<Diagram> BuildPouringDefaultTeaching();

/// Step 3's teaching run from start `run` (0, 1, 2) at the default stiffness. Outputs
/// "stiffness" (9) [N/m], "grasp_pressure" (1) [Pa], "grip_force" (1) [N],
/// "relative_position" (3) [m], "mouth_position" (3) [m], "w" (1).
std::unique_ptr<Diagram> BuildPouringTeaching(int run);

/// The bottle's tilt from upright [rad], from the mouth's rotation (9, column-major): the angle
/// between the bottle's axis (the mouth frame's x) and base z.
double BottleTilt(const double* rotation);

}  // namespace handsim
