// Paper 002's bulb demonstration (section V.C, Figs 11-12), simulated: a person turns the bulb
// (BulbInSocket) with two fingers, the torque about the axis recorded like SynTouch's reading and
// the angle like OptiTrack's, and eq 13-14 (windowed least squares, dx_lim = 60 deg,
// k_lim = 100 N*mm/deg) give the stiffness K(phi) and the reference x_r(phi) per window.
// Registered as the diagram "bulb_demonstration_trial" (one trial) and the study
// "bulb_demonstration" (10 trials with varied resistance).
//
// The demonstrator (TwistingDemonstrator) is a torsional spring-damper about a reference angle
// that advances at a steady pace and stops at a goal past the seat: its stiffness is constant
// through the whole turn. Whether eq 13-14 find a stiffness that rises in the last phase is what
// the study asks of the data; the demonstrator is never told to stiffen.
//
// Chosen, with reasons (the paper gives no human data):
//  - Grip stiffness 1.8 N*m/rad about the axis: two fingertip pads of 1 N/mm tangential stiffness
//    each (a fingertip's shear stiffness is of that order) at the bulb's 30 mm radius,
//    2 k_t r^2. Below k_lim (5.73 N*m/rad), so eq 14 could return it.
//  - Damping ratio 0.7 with the bulb's inertia (a finger grip is well damped): 2 0.7 sqrt(k I).
//  - Pace pi/2 rad/s (a quarter turn a second: an unhurried twist; the two turns in 8 s).
//  - Goal: the seat plus 10 deg (the person twists until the bulb feels tight), then holds.
//  - Recording at 100 Hz (SynTouch BioTac's electrode rate; the angle logged at the same instants).
//  - Windows of 20 samples (0.2 s, 18 deg of turn), not overlapping: short against the 8 s task.
//
// What the study finds (README): in a steady turn the torque does not change with the angle, so
// eq 14's dx_lim places x_r (60 deg past each window's first angle) and K is about the torque over
// 60 deg: it rises past phi = 0.8 with the resistance, not with the grip.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "framework/diagram.h"
#include "framework/leaf_system.h"
#include "learning/windowed_impedance.h"

namespace handsim {

struct SignalLog;

struct TwistingDemonstratorOptions {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< the bulb's axis, unit (world axes)
  double stiffness = 1.8;            ///< k_d [N*m/rad] of the grip about the axis, >= 0
  double damping = 8e-3;             ///< d [N*m*s/rad], >= 0
  double pace = 1.5707963267948966;  ///< omega_r [rad/s] of the reference, > 0
  double goal = 12.740903539558605;  ///< [rad] where the reference stops (4 pi + 10 deg), > 0
};

/// The person's fingers on the bulb: with the reference theta_r(t) = min(omega_r t, goal) and its
/// rate (omega_r, then 0), the torque about the axis
///   tau = k_d (theta_r - theta) + d (theta_r' - theta'),
/// Inputs "angle" (1) theta [rad] and "velocity" (6) [v; w] [m/s, rad/s] (BulbInSocket's; the
/// rate is w . axis). Outputs "thumb_wrench" and "index_wrench" (6 each) = [0; tau axis / 2]
/// [N, N*m] (two fingers on opposite sides, each half the torque; the net force is zero) for the
/// bulb's two wrench inputs, "torque" (1) tau [N*m] (what the fingertip sensors give about the
/// axis) and "reference" (1) theta_r [rad]. Parameters "stiffness", "damping", "pace", "goal".
class TwistingDemonstrator final : public LeafSystem {
 public:
  explicit TwistingDemonstrator(const TwistingDemonstratorOptions& options = {});

 private:
  double Torque(const Context& context) const;
  void CalcReference(const Context& context, VectorView reference) const;

  Eigen::Vector3d axis_;
  ParameterIndex stiffness_, damping_, pace_, goal_;
};

/// One trial: the bulb's run and seating torques [N*m].
struct BulbTrial {
  double run_torque = 5e-3;
  double seat_torque = 0.06;
};

/// Exported outputs: "angle", "reference", "torque" [rad, rad, N*m], "resistance" [N*m],
/// "completion" [1], "pose" (7) [m; w, x, y, z]. Parameters "bulb.*" (BulbInSocket's) and
/// "demonstrator.*".
std::unique_ptr<Diagram> BuildBulbDemonstration(const BulbTrial& trial = {});

/// Eq 13-14's settings for the bulb: N_t = 20, hop 20, k_lim = 100 N*mm/deg (in N*m/rad),
/// dx_lim = 60 deg (in rad), K positive semidefinite.
learning::WindowedImpedanceOptions BulbEstimationOptions();

/// One window of a trial's estimate, in the paper's terms.
struct BulbWindow {
  double completion = 0;     ///< phi of the window's mean angle [1]
  double angle = 0;          ///< the window's mean angle [rad]
  double stiffness = 0;      ///< K [N*m/rad]
  double reference = 0;      ///< x_r [rad]
  double mean_torque = 0;    ///< [N*m]
  bool constrained = false;  ///< eq 14's bounds active
};

/// Eq 13-14 over a logged trial (columns "angle", "torque"): the windows of which every sample is
/// before the seat (completion < 1) and not degenerate. `max_angle` [rad] gives phi.
std::vector<BulbWindow> EstimateBulbImpedance(const SignalLog& log, double max_angle,
                                              const learning::WindowedImpedanceOptions& options);

}  // namespace handsim
