// Paper 004 Fig 2 as a diagram: the KUKA LWR 4 (URDF) under Cartesian impedance (eq 2-4, damping
// from the stiffness's eigenbasis) whose translational stiffness K_P comes online from the
// perturbation interface (eq 7-10; with `pressure` also the skin and eq 11-12), while a simulated
// teacher holds the flange and wiggles it. The default run is Fig 3's example: a 2-10 Hz band and
// a wiggle at 3 -> 12 -> 6 -> 1 Hz; the stiffness along the wiggle must fall while the frequency
// is in band (3 and 6 Hz) and stay at k_max outside it (12 and 1 Hz). Registered as
// "teaching_fig2" (and "teaching_fig2_pressure": a squeeze phase added).
//
// Chosen, with reasons (the paper gives none of these):
//  - The interaction signal is the teacher's force at the flange as an ideal wrist force sensor
//    reads it (the paper prefers sensed interaction to the position error on the LWR, section
//    4.1): its variance then follows from the wiggle alone, not from the stiffness it changes.
//  - Wiggle amplitude A = 10 N (a gentle shake); in band its variance is A^2 / 2 = 50 N^2.
//  - Each band edge an 8th-order Butterworth (sections_per_edge = 4): 12 Hz lies only 20 % above
//    the 10 Hz edge, and order 8 passes |H(12 Hz)|^2 = 0.05 of its variance (2.5 N^2; order 4
//    would pass 0.19, 9.4 N^2).
//  - lambda_low = 5 N^2: twice the 12 Hz leakage, the variance of a 3.2 N sinusoid (holding the
//    arm without wiggling stays below it); lambda_high = 40 N^2: 80 % of the in-band 50 N^2, so
//    a steady wiggle reaches k_min.
//  - Window S = 1 s: at least two periods of the slowest in-band wiggle (2 Hz).
//  - K_R = 0.0025 N*m/rad, so that D_R = nu K_R^1/2 = 0.1 N*m*s/rad, the rotational damping the
//    light LWR wrist tolerates at the 1 kHz control rate (as in lwr_impedance).
#pragma once

#include <memory>

#include "framework/diagram.h"

namespace handsim {

struct TeachingFig2Options {
  Vector frequencies = (Vector(4) << 3.0, 12.0, 6.0, 1.0).finished();  ///< [Hz], Fig 3
  Vector grip_forces = Vector::Zero(4);                                ///< [N] per phase
  double phase_duration = 3.0;                                         ///< [s] each
  double wiggle_amplitude = 10.0;                                      ///< [N]
  /// Base axes. Along base y (as lwr_impedance's push): K_P's yy entry is then the stiffness
  /// along the wiggle, xx and zz across it.
  Eigen::Vector3d wiggle_direction = Eigen::Vector3d(0, 1, 0);
  double band_low = 2.0;    ///< [Hz], Fig 3's example
  double band_high = 10.0;  ///< [Hz]
  int sections_per_edge = 4;
  double window = 1.0;        ///< S [s]
  double lambda_low = 5.0;    ///< [N^2]
  double lambda_high = 40.0;  ///< [N^2]
  bool pressure = false;      ///< add the skin and eq 12 (default stiffness k_d)
  double psi_low = 2500.0;    ///< [Pa]: a 10 N hold over the 4e-3 m^2 palm (eq 12's threshold)
  double psi_high = 12500.0;  ///< [Pa]: a firm 50 N squeeze
  double rotational_stiffness = 0.0025;  ///< K_R [N*m/rad], each axis
  double controller_period = 1e-3;       ///< [s]
  double interface_period = 0.002;       ///< [s], paper 004's dt
};

/// Exported outputs: "stiffness" (9) K_P [N/m] (column-major), "covariance" (9) [N^2],
/// "interaction" (3) [N] the teacher's force, "frequency" (1) [Hz], "grip_force" (1) [N],
/// "flange_position" (3) [m], "q" (7) [rad], "torque" (7) [N*m]; with `pressure` also
/// "grasp_pressure" (1) [Pa].
std::unique_ptr<Diagram> BuildTeachingFig2(const TeachingFig2Options& options = {});

}  // namespace handsim
