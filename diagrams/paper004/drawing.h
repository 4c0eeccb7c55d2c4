// Paper 004's drawing task (section 6.2, Fig 10): the KUKA LWR 4 under Cartesian impedance
// (eq 2-4, D from K's eigenbasis, nu = 2) draws a straight line along base y on a horizontal
// board with a pen whose reference lies behind the board's surface, so that the contact force is
// about k_z times that depth; force impulses along base x push the pen off its line. The task
// succeeds when the contact force never exceeds 15 N (the paper's abort) and the line's standard
// deviation along x stays below a threshold: the paper argues that this needs a high k_x and a low
// k_z, and that k_y does not matter. Registered as "teaching_drawing"; the study
// "drawing_stiffness_map" runs it over a grid of constant (k_x, k_z).
//
// Chosen, with reasons (the paper gives none of these):
//  - The pen's tip is a 2 mm sphere centred on the flange's origin (a marker held along the
//    flange's axis, shortened to the flange): its contact and friction forces then have no
//    moment about the flange, and the nearly free wrist (K_R as in teaching_fig2) holds it.
//  - Depth of the reference behind the surface 2 cm: k_min = 70 N/m then presses with 1.4 N and
//    k_max = 1000 N/m with 20 N, so the range the interfaces span straddles the 15 N abort, the
//    situation the task is built on (section 6.2).
//  - The board: stiffness 1e5 N/m (10 N press a whiteboard and a felt tip together 0.1 mm),
//    damping 50 N*s/m, friction 0.2 (a felt tip on a melamine board slides easily), regularised
//    below a slip speed of 1 cm/s: the regularisation acts as a damper mu F_n / v_s on the
//    flange's light effective mass, which the explicit 1 ms step must resolve. Measured at 20 N
//    pressed and at rest: 3 mm/s chatters (the friction force jumps to +-mu F_n from step to
//    step), 5 mm/s is stable; 1 cm/s leaves a factor 2 (the drawing moves at up to 7.9 cm/s).
//  - The line: 0.3 m along base y in 6 s (half-cosine profile, at most 7.9 cm/s), after the pen
//    is lowered onto the board in the first 0.5 s.
//  - Impulses: 5 N along base x for 0.1 s (0.5 N*s, a light tap), every second from 1.5 s.
//  - Threshold on the standard deviation along x: 2 mm, the width of a marker's stroke (a line
//    whose wobble stays inside its own width looks straight).
#pragma once

#include <memory>

#include "blocks/sinks/signal_log.h"
#include "framework/diagram.h"

namespace handsim {

struct DrawingOptions {
  Eigen::Vector3d stiffness = Eigen::Vector3d(1000, 535, 70);  ///< K_P diagonal [N/m], base axes
  double rotational_stiffness = 0.0025;  ///< K_R [N*m/rad], each axis (as teaching_fig2)
  double depth = 0.02;                   ///< of the reference behind the board [m]
  double line_length = 0.3;              ///< along base y [m]
  double line_start = 1.0;               ///< [s]
  double line_duration = 6.0;            ///< [s]
  double lowering_time = 0.5;            ///< the pen is lowered onto the board in this [s]
  double impulse_force = 5.0;            ///< [N], along base x
  double impulse_duration = 0.1;         ///< [s]
  double impulse_period = 1.0;           ///< [s]
  double first_impulse = 1.5;            ///< [s]
  double tip_radius = 0.002;             ///< [m]
  double board_stiffness = 1e5;          ///< [N/m]
  double board_damping = 50;             ///< [N*s/m]
  double board_friction = 0.2;           ///< [1]
  double board_slip_speed = 0.01;        ///< friction's regularisation [m/s]
  double controller_period = 1e-3;       ///< [s]
};

/// The paper's abort: the task stops when the contact force exceeds it [N] (section 6.2).
inline constexpr double kDrawingAbortForce = 15.0;
/// Success needs the line's standard deviation along x below this [m] (chosen, see above).
inline constexpr double kDrawingDeviationThreshold = 0.002;

/// Exported outputs: "flange_position" (3) [m], "pose_d" (12) [m] the reference [p_d; R_d],
/// "contact_force" (1) [N] the board's normal force on the pen, "impulse" (1) [N] along x,
/// "board_wrench" (6) [N, N*m] the board's wrench on the pen about the tip's centre, "q" (7)
/// [rad], "torque" (7) [N*m]. Parameters of note: "stiffness.value" (9) = K_P [N/m],
/// column-major (the diagonal of `stiffness` by default), "impulse.amplitude" [N], "depth.end"
/// [m], "line.end" [m].
std::unique_ptr<Diagram> BuildDrawing(const DrawingOptions& options = {});

/// What one drawing run gives, from its log (the columns above).
struct DrawingOutcome {
  double max_contact_force = 0;  ///< over the whole run [N]
  double deviation_std = 0;      ///< of flange x from the line's x while drawing [m]
  bool aborted = false;          ///< max_contact_force > kDrawingAbortForce
  bool success = false;          ///< not aborted and deviation_std < the threshold
};
/// "While drawing" is read from the log: the rows at which the reference has left the line's
/// start and not yet reached its end, so that parameters set by path are honoured.
DrawingOutcome EvaluateDrawing(const SignalLog& log);

class PreparedDiagram;
/// K_P (9, column-major) [N/m] as paper 004's two interfaces leave it after a simulated teacher
/// has wiggled the arm along base z with force amplitude `wiggle` [N] at 3 Hz (inside the 2-10 Hz
/// band) while squeezing it with `grip` [N], for 4 s: the last sample of `teaching` (the
/// registered teaching_fig2_pressure), whose 1 s window then holds only the steady wiggle. The
/// study "drawing_teaching" sets teaching_drawing's stiffness this way between trials.
Matrix TaughtDrawingStiffness(const PreparedDiagram& teaching, double wiggle, double grip);

}  // namespace handsim
