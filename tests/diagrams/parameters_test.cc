// Every parameter a registered diagram lists must act: set to another value inside its range, it
// changes the log of a run, or it is refused with an error naming it. A parameter that changes
// nothing must not be listed (issue 20, item 13). Values that must agree between blocks have one
// parameter (item 14): the ISMC controller reads K_s and K_i from the reference model.
//
// The moved value (MovedValue) of each element x: x + 1 for a count or seed (a parameter whose
// description says "the fraction is ignored"), else 1.1 x, or 0.1 for x = 0; when that leaves the
// range, halfway from x to the range's end on that side, and when that end is infinite or the
// halfway point is x itself, the same rule downwards (x - 1, 0.9 x, -0.1). Every element of a
// vector or matrix is moved.
//
// Each diagram runs for min(duration, 0.3 s), or the longer time of kRunLengths (the diagrams in
// which nothing moves before a push at 1 s). Parameters that act only later than that (contact
// with the object, a phase of the strategy) are listed in kLateParameters with the time they need
// and why, are run that long, and are checked NOT to act in the short run, so that the list
// cannot keep stale entries. Parameters that act only together with another (a seed with the
// noise on) are in kConditionalParameters. Parameters whose limit a default run never meets (a
// saturation, a joint limit) are in kUnreachedParameters, with why, and are checked to change
// nothing in a whole default run. A parameter fixed at construction (its range is its value) must
// refuse any other value, naming itself. The Bullet bolt's late strategy parameters
// (kCostlyParameters) are checked in bolt_insertion, which has the same strategy block. Nothing is
// skipped silently.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <set>

#include "diagrams/run.h"

using namespace handsim;
using Catch::Contains;

namespace {

constexpr double kShortRun = 0.3;  // [s]

struct LateParameter {
  const char* diagram;  ///< a diagram name, or a prefix ending in '*'
  const char* path;     ///< a parameter path, or its last components after a '.'
  double t_final;       ///< [s] a run long enough for it to act
  const char* why;
};

// clang-format off
const LateParameter kLateParameters[] = {
    // paper 002's bulb demonstration: phi passes the break point 0.8 at 6.4 s (the moved 0.72
    // at 5.8 s), the bulb seats at 8.0 s and the reference stops at 8.1 s (the moved goal later).
    {"bulb_demonstration_trial", "bulb.seat_torque", 7.0, "the resistance rises after phi = 0.8 (6.4 s)"},
    {"bulb_demonstration_trial", "bulb.break_point", 7.0, "phi reaches 0.8 at 6.4 s"},
    {"bulb_demonstration_trial", "bulb.stop_stiffness", 9.1, "the bulb seats at 8.0 s"},
    {"bulb_demonstration_trial", "demonstrator.goal", 9.1, "the reference reaches the goal at 8.1 s"},
    // paper 001: the door's tries last 2.5 s; the supervisor steps after the first, the palm
    // stops at 2.1 s, and the default 13.4 N door opens in the fifth try (at 10-12.5 s).
    {"door_opening", "supervisor.coarse_step", 5.1, "the first rise comes after the first try"},
    {"door_opening", "grasp.stroke", 2.5, "the palm reaches the stroke's end at 2.1 s"},
    {"door_opening", "door.magnet_gap_scale", 12.6, "the door lifts off the frame in try 5"},
    {"door_opening", "monitor.open_distance", 12.6, "the door opens in try 5"},
    {"door_opening_stepwise", "supervisor.coarse_step", 5.1, "the first rise comes after the first try"},
    {"door_opening_stepwise", "grasp.stroke", 2.5, "the palm reaches the stroke's end at 2.1 s"},
    {"door_opening_stepwise", "door.magnet_gap_scale", 12.6, "the door lifts off the frame in try 5"},
    {"door_opening_stepwise", "monitor.open_distance", 12.6, "the door opens in try 5"},
    // The full-dynamics hand opens the default door in its first try (at about 2 s).
    {"door_opening_full_dynamics", "bar.stroke", 2.5, "the palm reaches the stroke's end at 2.1 s"},
    {"door_opening_full_dynamics", "door.magnet_gap_scale", 2.5, "the door lifts off in try 1"},
    {"door_opening_full_dynamics", "monitor.open_distance", 2.5, "the door opens in try 1"},
    {"door_opening", "task_oriented_setting.grasp_behaviour", 12.6,
     "at K_task% = 0 (the first try) the softest entry wins for a small K_grasp% too"},
    // paper 003: the fingertip reaches the object after the first 0.3 s; the object's contact
    // law, the sensor's scaling of a force (0 before contact) and the tuner (which moves only
    // with a force above F_L1) act from then on.
    {"ismc_finger", "object.pad_radius", 2.0, "the finger reaches the ball at about 1 s"},
    {"ismc_finger", "object.stiffness", 2.0, "the finger reaches the ball at about 1 s"},
    {"ismc_finger", "object.reference_penetration", 2.0, "the finger reaches the ball at about 1 s"},
    {"ismc_finger", "object.exponent", 2.0, "the finger reaches the ball at about 1 s"},
    {"ismc_finger", "object.damping", 2.0, "the finger reaches the ball at about 1 s"},
    {"ismc_finger", "sensor.gain", 2.0, "f_s is 0 before contact"},
    {"ismc_finger", "volts_to_newtons.K", 2.0, "f_s is 0 before contact"},
    {"berul_case2_posture", "object.*", 3.0, "the fingers reach the ball after 0.3 s"},
    {"berul_case2_posture", "sensor.gain", 3.0, "f_s is 0 before contact"},
    {"berul_case2_posture", "volts_to_newtons.K", 3.0, "f_s is 0 before contact"},
    {"berul_grasp*", "object.pad_radius", 3.0, "the fingers reach the object after 0.3 s"},
    {"berul_grasp*", "object.stiffness", 3.0, "the fingers reach the object after 0.3 s"},
    {"berul_grasp*", "object.reference_penetration", 3.0, "the fingers reach the object after 0.3 s"},
    {"berul_grasp*", "object.exponent", 3.0, "the fingers reach the object after 0.3 s"},
    {"berul_grasp*", "object.damping", 3.0, "the fingers reach the object after 0.3 s"},
    {"berul_grasp*", "sensor.gain", 3.0, "f_s is 0 before contact"},
    {"berul_grasp*", "volts_to_newtons.K", 3.0, "f_s is 0 before contact"},
    // From the large start the tuner runs for most of its 40 s (section 5.4's protocol).
    {"berul_grasp*", "tuner.F_L1", 40.0, "the tuner runs from the contact to 40 s"},
    {"berul_grasp*", "tuner.F_L2", 40.0, "the tuner runs from the contact to 40 s"},
    {"berul_grasp*", "tuner.decay", 40.0, "the tuner runs from the contact to 40 s"},
    // The protocol's opening (from 40 s) and re-grasp (from 60 s), checked in the one grasp whose
    // ring finger still tunes at 40 s (kCostlyParameters for the others).
    {"berul_grasp_rubber_40mV", "tuner.tuning_end", 45.0, "G_f is frozen from 40 s"},
    {"berul_grasp_rubber_40mV", "demand_open.end", 45.0, "the fingers open from 40 s"},
    {"berul_grasp_rubber_40mV", "demand_open.start_time", 45.0, "the fingers open from 40 s"},
    {"berul_grasp_rubber_40mV", "demand_open.duration", 45.0, "the fingers open from 40 s"},
    {"berul_grasp_rubber_40mV", "demand_reclose.end", 65.0, "the fingers close from 60 s"},
    {"berul_grasp_rubber_40mV", "demand_reclose.start_time", 65.0, "the fingers close from 60 s"},
    {"berul_grasp_rubber_40mV", "demand_reclose.duration", 65.0, "the fingers close from 60 s"},
    // paper 004's match: it touches the strip from about 1.5 s; the teacher wiggles from 2 s.
    {"match_lighting_*", "match.*", 5.0, "the match touches the strip from about 1.5 s"},
    {"match_lighting_*", "head_velocity.K", 5.0, "the head's velocity acts through friction"},
    {"match_teaching", "teacher.*", 5.0, "the teacher wiggles from 2 s"},
    {"berul_grasp_spongy", "object.radius", 3.0, "the fingers reach the ball after 0.3 s"},
    {"berul_grasp_balloon", "object.radius", 3.0, "the fingers reach the balloon after 0.3 s"},
    // paper 000: the strategy's later phases (edge found, centring, rotation, insertion).
    {"bolt_insertion", "hole.*", 40.0, "the hole is met after the first 0.3 s of search"},
    {"bolt_insertion", "bolt.edge_depth", 40.0, "the hole's edge is met after 0.3 s"},
    {"bolt_insertion", "bolt.alignment_tolerance", 40.0, "the hole is met after 0.3 s"},
    {"bolt_insertion", "bolt.centring_tolerance", 40.0, "the hole is met after 0.3 s"},
    {"bolt_insertion", "bolt.engagement_depth", 40.0, "the bolt goes in after 0.3 s"},
    {"bolt_insertion", "bolt.groove_angle", 40.0, "the hole is met after 0.3 s"},
    {"bolt_insertion", "bolt.groove_lock_stiffness", 40.0, "the bolt goes in after 0.3 s"},
    {"bolt_insertion", "bolt.hole_radius", 40.0, "the hole is met after 0.3 s"},
    {"bolt_insertion", "bolt.insertion_damping", 40.0, "the bolt goes in after 0.3 s"},
    {"bolt_insertion", "bolt.rotational_damping", 40.0, "the rotation of step 3"},
    {"bolt_insertion", "strategy.force_noise_std", 40.0,
     "0.1 N of noise acts where the force dips at the hole's edge, after 0.3 s"},
    {"bolt_insertion", "strategy.position_noise_std", 40.0,
     "the sampled positions steer the centring, after the hole's edge"},
    {"bolt_insertion", "strategy.noise_seed", 40.0, "as force_noise_std"},
    {"bolt_insertion", "bolt.wall_stiffness", 40.0, "the bolt goes in after 0.3 s"},
    {"bolt_insertion", "strategy.centring_speed", 40.0, "centring starts when the edge is found"},
    {"bolt_insertion", "strategy.detection_ratio", 40.0, "the edge is met after the approach"},
    {"bolt_insertion", "strategy.settle_time", 40.0, "step 3 starts once centred"},
    {"bolt_insertion", "strategy.required_depth", 40.0, "insertion is the last phase"},
    {"bolt_insertion", "strategy.rotation_speed", 40.0, "the rotation of step 3"},
    // paper 004: the interface's window (1 s) and band-pass must fill with the 3 Hz wiggle
    // before the stiffness can leave k_max; the phases change at 3 s; the squeeze is at 9 s.
    {"teaching_fig2*", "perturbation_interface.k_min", 3.0, "the window fills after 1 s"},
    {"teaching_fig2*", "perturbation_interface.lambda_low", 3.0, "the window fills after 1 s"},
    {"teaching_fig2*", "perturbation_interface.lambda_high", 3.0, "the window fills after 1 s"},
    {"teaching_fig2*", "teacher.durations", 4.0, "the first phase ends at 3 s"},
    {"teaching_fig2_pressure", "perturbation_interface.k_max", 12.0, "eq 12 reaches k_max only under the squeeze (9-12 s)"},
    {"teaching_fig2_pressure", "perturbation_interface.psi_low", 12.0, "the squeeze starts at 9 s"},
    {"teaching_fig2_pressure", "perturbation_interface.psi_high", 12.0, "the squeeze starts at 9 s"},
    {"teaching_fig2_pressure", "skin.contact_area", 12.0, "the skin reads 0 Pa until the squeeze at 9 s"},
    // paper 004's pouring: the bottle comes within the teaching data (15 cm of the glass) after
    // about 2 s; the glass moves from 1.5 s; the pushes start at 1 s and 10 s; the wiggle of the
    // default teaching ends at 4 s; the teacher's grip closes from 15 cm, reached at about 2.2 s.
    {"pouring", "stiffness_model.c", 6.0, "the regression leaves its default only near the data"},
    {"pouring_glass_moved", "stiffness_model.c", 6.0, "the regression leaves its default only near the data"},
    {"pouring_push_*", "stiffness_model.c", 6.0, "the regression leaves its default only near the data"},
    {"pouring_glass_moved", "glass_shift.end", 4.0, "the glass moves from 1.5 s to 3.5 s"},
    {"pouring_glass_moved", "glass_shift.start_time", 4.0, "the glass moves from 1.5 s to 3.5 s"},
    {"pouring_glass_moved", "glass_shift.duration", 4.0, "the glass moves from 1.5 s to 3.5 s"},
    {"pouring_glass_moved", "glass_direction.K", 4.0, "the glass moves from 1.5 s to 3.5 s"},
    {"pouring_push_reaching", "push_on.end", 2.5, "the push starts at 1 s"},
    {"pouring_push_reaching", "push_on.start_time", 2.5, "the push starts at 1 s"},
    {"pouring_push_reaching", "push_on.duration", 2.5, "the push starts at 1 s"},
    {"pouring_push_reaching", "push_off.end", 2.5, "the push starts at 1 s"},
    {"pouring_push_reaching", "push_off.start_time", 2.5, "the push starts at 1 s"},
    {"pouring_push_reaching", "push_off.duration", 2.5, "the push starts at 1 s"},
    {"pouring_push_reaching", "push.K", 2.5, "the push starts at 1 s"},
    {"pouring_push_pouring", "push_on.end", 11.5, "the push starts at 10 s"},
    {"pouring_push_pouring", "push_on.start_time", 11.5, "the push starts at 10 s"},
    {"pouring_push_pouring", "push_on.duration", 11.5, "the push starts at 10 s"},
    {"pouring_push_pouring", "push_off.end", 11.5, "the push starts at 10 s"},
    {"pouring_push_pouring", "push_off.start_time", 11.5, "the push starts at 10 s"},
    {"pouring_push_pouring", "push_off.duration", 11.5, "the push starts at 10 s"},
    {"pouring_push_pouring", "push.K", 11.5, "the push starts at 10 s"},
    {"pouring_default_stiffness", "teacher_x.durations", 5.0, "the wiggle ends at 4 s"},
    {"pouring_default_stiffness", "teacher_y.durations", 5.0, "the wiggle ends at 4 s"},
    {"pouring_default_stiffness", "teacher_z.durations", 5.0, "the wiggle ends at 4 s"},
    {"pouring_teaching", "teacher_grip.*", 6.0, "the grip closes from 15 cm of the glass, after 2 s"},
    {"pouring_teaching", "perturbation_interface.k_max", 6.0, "eq 12 reaches k_max under the full grip"},
    {"pouring_teaching", "perturbation_interface.psi_low", 6.0, "the skin reads 0 Pa until the grip"},
    {"pouring_teaching", "perturbation_interface.psi_high", 6.0, "the skin reads 0 Pa until the grip"},
    {"pouring_teaching", "skin.contact_area", 6.0, "the skin reads 0 Pa until the grip"},
    {"pouring_push_pouring", "wam.lower_limits", 14.0, "pushed while pouring, the wrist's pitch (joint 6) touches its -1.6 rad limit"},
    {"pouring_push_pouring", "wam.limit_stiffness", 14.0, "pushed while pouring, the wrist's pitch (joint 6) touches its -1.6 rad limit"},
    {"pouring_push_pouring", "wam.limit_damping", 14.0, "pushed while pouring, the wrist's pitch (joint 6) touches its -1.6 rad limit"},
    {"pouring_glass_moved", "wam.upper_limits", 14.0, "the wrist's roll (joint 7) meets its 3 rad limit as the bottle turns over the moved glass"},
    {"pouring_glass_moved", "wam.limit_stiffness", 14.0, "the wrist's roll (joint 7) meets its 3 rad limit as the bottle turns over the moved glass"},
    {"pouring_glass_moved", "wam.limit_damping", 14.0, "the wrist's roll (joint 7) meets its 3 rad limit as the bottle turns over the moved glass"},
};
// clang-format on

// Diagrams whose short run is longer than 0.3 s, and why.
struct RunLength {
  const char* diagram;
  double t_final;  ///< [s]
  const char* why;
};
const RunLength kRunLengths[] = {
    {"ismc_case1*", 3.0,
     "the ring finger rests at its demand until the first push (1 s to 2.5 s): before it s = 0, "
     "r = r_d and no friction, gain or push parameter can act"},
    {"lwr_impedance", 1.5,
     "the arm holds its pose until the push ramps in at 1 s: before it nothing moves"},
    {"teaching_drawing", 2.0, "the line starts at 1 s and the first impulse at 1.5 s"},
};

// Parameters the diagram does not reach in any run of its defaults: the limit they set is
// never met (a saturation, a joint limit), or a branch of the strategy the default hole does not
// need. They are checked to change nothing in a whole default run, so that the list cannot keep
// a parameter that acts.
struct UnreachedParameter {
  const char* diagram;
  const char* path;
  const char* why;
};
const UnreachedParameter kUnreachedParameters[] = {
    {"door_opening*", "supervisor.fine_step",
     "the default door opens at K_task% 24 (0.7), "
     "far below the fine steps near the top"},
    {"door_opening*", "supervisor.fine_zone", "the default door opens far below the top"},
    {"door_opening*", "supervisor.top", "the default door opens far below the top"},
    {"door_opening_full_dynamics", "supervisor.coarse_step",
     "the default door opens in the "
     "first try (the index fingers' proximal joints reach their extension stop)"},
    {"door_opening_full_dynamics", "task_oriented_setting.grasp_behaviour",
     "the first try is at K_task% = 0, where the softest entry wins for a small K_grasp% too"},
    {"door_opening_full_dynamics", "contact.slip_velocity", "the pads are frictionless"},
    {"door_opening_full_dynamics", "hand.effort_limits", "the joints' torques stay below 1.5 N*m"},
    {"door_opening_full_dynamics", "hand.upper_limits", "the fingers stay far from full flexion"},
    {"mass_spring_pid*", "controller.u_min", "the force stays within +-60 N (run_test.cc)"},
    {"mass_spring_pid*", "controller.u_max", "the force stays within +-60 N (run_test.cc)"},
    {"mass_spring_pid", "controller.Kb", "anti-windup acts only while the force saturates"},
    {"allegro_grasp", "allegro.effort_limits", "the grasp's torques stay below 0.7 N*m"},
    {"lwr_impedance", "lwr.effort_limits", "the hold's torques stay below the efforts"},
    {"lwr_impedance", "lwr.lower_limits", "the arm stays far from its joint limits"},
    {"lwr_impedance", "lwr.upper_limits", "the arm stays far from its joint limits"},
    {"lwr_impedance", "lwr.limit_stiffness", "the arm stays far from its joint limits"},
    {"lwr_impedance", "lwr.limit_damping", "the arm stays far from its joint limits"},
    {"teaching_drawing", "lwr.effort_limits", "the drawing's torques stay below the efforts"},
    {"teaching_drawing", "lwr.lower_limits", "the arm stays far from its joint limits"},
    {"teaching_drawing", "lwr.upper_limits", "the arm stays far from its joint limits"},
    {"teaching_drawing", "lwr.limit_stiffness", "the arm stays far from its joint limits"},
    {"teaching_drawing", "lwr.limit_damping", "the arm stays far from its joint limits"},
    {"teaching_fig2*", "lwr.effort_limits", "the wiggle's torques stay below the efforts"},
    {"teaching_fig2*", "lwr.lower_limits", "the arm stays far from its joint limits"},
    {"teaching_fig2*", "lwr.upper_limits", "the arm stays far from its joint limits"},
    {"match_*", "lwr.upper_limits", "the arm stays far from its joint limits"},
    {"match_*", "lwr.lower_limits", "the arm stays far from its joint limits"},
    {"match_*", "lwr.limit_stiffness", "the arm stays far from its joint limits"},
    {"match_*", "lwr.limit_damping", "the arm stays far from its joint limits"},
    {"match_*", "lwr.effort_limits", "the torques stay below the LWR's effort limits"},
    {"match_teaching", "teacher.grip_forces", "the teacher only wiggles: nothing reads a grip"},
    {"pouring*", "wam.effort_limits", "the torques stay below the WAM's efforts"},
    {"pouring", "wam.lower_limits", "the arm stays within its joint limits"},
    {"pouring_glass_moved", "wam.lower_limits", "the arm stays within its joint limits"},
    {"pouring_push_reaching", "wam.lower_limits", "the arm stays within its joint limits"},
    {"pouring_default_stiffness", "wam.lower_limits", "the arm stays within its joint limits"},
    {"pouring_teaching", "wam.lower_limits", "the arm stays within its joint limits"},
    {"pouring", "wam.upper_limits", "the arm stays within its joint limits"},
    {"pouring", "wam.limit_stiffness", "the arm stays within its joint limits"},
    {"pouring", "wam.limit_damping", "the arm stays within its joint limits"},
    {"pouring_push_*", "wam.upper_limits", "the arm stays within its upper joint limits"},
    {"pouring_push_reaching", "wam.limit_stiffness", "the arm stays within its joint limits"},
    {"pouring_push_reaching", "wam.limit_damping", "the arm stays within its joint limits"},
    {"pouring_default_stiffness", "wam.upper_limits", "the arm stays within its joint limits"},
    {"pouring_default_stiffness", "wam.limit_stiffness", "the arm stays within its joint limits"},
    {"pouring_default_stiffness", "wam.limit_damping", "the arm stays within its joint limits"},
    {"pouring_teaching", "wam.upper_limits", "the arm stays within its joint limits"},
    {"pouring_teaching", "wam.limit_stiffness", "the arm stays within its joint limits"},
    {"pouring_teaching", "wam.limit_damping", "the arm stays within its joint limits"},
    {"pouring_default_stiffness", "teacher_x.grip_forces", "the teachers only wiggle: nothing reads a grip"},
    {"pouring_default_stiffness", "teacher_y.grip_forces", "the teachers only wiggle: nothing reads a grip"},
    {"pouring_default_stiffness", "teacher_z.grip_forces", "the teachers only wiggle: nothing reads a grip"},
    {"pouring_teaching", "perturbation_interface.k_min",
     "the teacher does not wiggle: eq 12 never goes below k_d"},
    {"pouring_teaching", "perturbation_interface.lambda_low",
     "the teacher does not wiggle: the window's variance stays 0"},
    {"pouring_teaching", "perturbation_interface.lambda_high",
     "the teacher does not wiggle: the window's variance stays 0"},
    {"pouring_teaching", "skin.epsilon", "the grip presses both sides alike: no mismatch"},
    {"pouring_teaching", "skin.full_scale", "the 50 N grip is 12500 Pa, below the 1e5 Pa scale"},
    {"match_lighting_*", "match.break_force",
     "at the demonstrated strip the force stays well below 2.7 N (the Monte Carlo moves it)"},
    {"match_lighting_low", "match.light_force",
     "the soft elbow presses with 0.38 N at most, below the 1 N (match_lighting_test.cc)"},
    {"match_lighting_low", "match.ignition_distance",
     "the soft elbow presses with 0.38 N at most, below the 1 N (match_lighting_test.cc)"},
    {"teaching_fig2*", "lwr.limit_stiffness", "the arm stays far from its joint limits"},
    {"teaching_fig2*", "lwr.limit_damping", "the arm stays far from its joint limits"},
    {"teaching_fig2_pressure", "skin.full_scale",
     "the squeeze's 1e4 Pa stays below the 1e5 Pa full scale"},
    {"teaching_fig2_pressure", "skin.epsilon",
     "the squeeze is symmetric: the two sides differ by 0 Pa < epsilon"},
    {"bolt_insertion", "strategy.e_max",
     "it clips the search path at the disc's edge; the default hole (2 cm) is found inside the "
     "2.5 cm disc"},
    {"bolt_insertion", "strategy.timeout", "the default run is done at about 2 s"},
    {"bolt_insertion", "strategy.max_repeats",
     "the default run needs no repeat of the centring (and a count moved to 3.3 acts as 3)"},
    {"bolt_insertion", "strategy.centring_range",
     "no effect at +10 % in the default run (the "
     "500 Hz supervisor's decisions are unchanged; not analysed further)"},
    {"bolt_insertion", "strategy.hysteresis_ratio",
     "no effect at +10 % in the default run (the "
     "500 Hz supervisor's decisions are unchanged; not analysed further)"},
    {"bolt_insertion", "strategy.settle_tolerance",
     "no effect at +10 % in the default run (the "
     "500 Hz supervisor's decisions are unchanged; not analysed further)"},
    {"bolt_insertion", "strategy.engaged_depth",
     "no effect at +10 % in the default run (the "
     "500 Hz supervisor's decisions are unchanged; not analysed further)"},
    // Found by this test: on the hard rubber ball at F_L2 = 0.01 V the force passes F_L1 and
    // F_L2 within about samples_above_F_L1 samples, so the tuner freezes G_f at or next to its
    // start (the ring finger's 50 ppm below it) and only the ring's decay and F_L2 and the thumb's
    // F_L2 change anything. At 0.04 V the thumb and the index finger chatter (contact lost and
    // regained, study gf_tuner_fixed_point), so their tuners are not tuning at 40 s, and the ring
    // finger, still tuning at 40 s, never reaches F_L2.
    {"berul_grasp", "tuner.F_L1", "the tuner freezes before it lowers G_f (see above)"},
    {"berul_grasp", "thumb.tuner.decay", "the tuner freezes before it lowers G_f (see above)"},
    {"berul_grasp", "index.tuner.decay", "the tuner freezes before it lowers G_f (see above)"},
    {"berul_grasp", "index.tuner.F_L2", "the tuner freezes before it lowers G_f (see above)"},
    {"berul_grasp_rubber_40mV", "thumb.tuner.tuning_end", "the thumb chatters (see above)"},
    {"berul_grasp_rubber_40mV", "index.tuner.tuning_end", "the index finger chatters (see above)"},
    {"berul_grasp_rubber_40mV", "index.tuner.F_L1", "the index finger chatters (see above)"},
    {"berul_grasp_rubber_40mV", "ring.tuner.F_L2", "the ring finger is still tuning (see above)"},
    {"bolt_insertion", "bolt.hole_depth",
     "the task is done at the strategy's required_depth (5 mm), short of the 20 mm bottom"},
    {"bolt_insertion", "bolt.groove_count",
     "no effect at 2 in the default run (the rotation from 0 meets the groove at groove_angle "
     "= 1 rad first either way; not analysed further)"},
    {"assembly_stiffness_control*", "supply_voltage",
     "a saturation: the servos' voltage stays below the 12 V supply"},
    {"berul_case3_tracking", "sensor.gain", "no object and no pushes: the force is always 0"},
    {"berul_case3_tracking", "volts_to_newtons.K",
     "no object and no pushes: the force is always 0"},
};

// Parameters that act only when another parameter of the same block has left its default (a
// noise seed while the noise is off): moved together with it, and compared with the run where
// only that other one is moved.
struct ConditionalParameter {
  const char* diagram;  ///< as LateParameter
  const char* path;
  /// The other parameter, relative to the diagram holding the block, or ".name" in the block.
  const char* needs;
  const char* why;
};

const ConditionalParameter kConditionalParameters[] = {
    {"ismc_*", "sensor.seed", "sensor.noise_std", "the seed selects the noise, off by default"},
    {"assembly_stiffness_control_no_perturbation", "seed", ".amplitude",
     "the perturbation sources are there with amplitude 0"},
    {"assembly_stiffness_control_no_perturbation", "sample_period", ".amplitude",
     "the perturbation sources are there with amplitude 0"},
    {"berul_*", "sensor.seed", "sensor.noise_std", "the seed selects the noise, off by default"},
    {"bolt_insertion", "strategy.noise_seed", "strategy.force_noise_std",
     "the seed selects the sensor noise, off by default"},
};

// Late parameters of a diagram too slow to run long enough for each (bolt_insertion_bullet
// simulates at about 0.7x real time, and its search reaches the edge after seconds): checked not
// to act in the short run, and checked in `checked_in`, which has the same block and parameter
// (where it acts, or is listed as unreached with why: then it acts in neither default run).
struct CostlyParameter {
  const char* diagram;
  const char* path;
  const char* checked_in;  ///< null: in no diagram's run (said why beside it)
};
#define HANDSIM_BULLET_STRATEGY(name) \
  { "bolt_insertion_bullet", "strategy." name, "bolt_insertion" }
#define HANDSIM_GRASP_PROTOCOL(name)                             \
  {"berul_grasp", name, "berul_grasp_rubber_40mV"},              \
      {"berul_grasp_spongy", name, "berul_grasp_rubber_40mV"}, { \
    "berul_grasp_balloon", name, "berul_grasp_rubber_40mV"       \
  }
const CostlyParameter kCostlyParameters[] = {
    // Paper 003's grasps: 40-80 s per parameter; each acts the same way in every grasp.
    HANDSIM_GRASP_PROTOCOL("tuner.tuning_end"),
    HANDSIM_GRASP_PROTOCOL("demand_open.end"),
    HANDSIM_GRASP_PROTOCOL("demand_open.start_time"),
    HANDSIM_GRASP_PROTOCOL("demand_open.duration"),
    HANDSIM_GRASP_PROTOCOL("demand_reclose.end"),
    HANDSIM_GRASP_PROTOCOL("demand_reclose.start_time"),
    HANDSIM_GRASP_PROTOCOL("demand_reclose.duration"),
    HANDSIM_BULLET_STRATEGY("e_max"),
    HANDSIM_BULLET_STRATEGY("centring_speed"),
    HANDSIM_BULLET_STRATEGY("centring_range"),
    HANDSIM_BULLET_STRATEGY("detection_ratio"),
    HANDSIM_BULLET_STRATEGY("hysteresis_ratio"),
    HANDSIM_BULLET_STRATEGY("settle_tolerance"),
    HANDSIM_BULLET_STRATEGY("settle_time"),
    HANDSIM_BULLET_STRATEGY("required_depth"),
    HANDSIM_BULLET_STRATEGY("engaged_depth"),
    HANDSIM_BULLET_STRATEGY("rotation_speed"),
    HANDSIM_BULLET_STRATEGY("max_repeats"),
    HANDSIM_BULLET_STRATEGY("timeout"),
    HANDSIM_BULLET_STRATEGY("force_noise_std"),
    HANDSIM_BULLET_STRATEGY("position_noise_std"),
    HANDSIM_BULLET_STRATEGY("noise_seed"),
    // The bolt's terms once in the hole (the search reaches it at about 28 s).
    {"bolt_insertion_bullet", "bolt.engagement_depth", "bolt_insertion"},
    {"bolt_insertion_bullet", "bolt.groove_angle", "bolt_insertion"},
    {"bolt_insertion_bullet", "bolt.groove_count", "bolt_insertion"},
    {"bolt_insertion_bullet", "bolt.groove_lock_stiffness", "bolt_insertion"},
    {"bolt_insertion_bullet", "bolt.hole_depth", "bolt_insertion"},
    {"bolt_insertion_bullet", "bolt.insertion_damping", "bolt_insertion"},
    {"bolt_insertion_bullet", "bolt.rotational_damping", "bolt_insertion"},
    {"bolt_insertion_bullet", "bolt.wall_stiffness", "bolt_insertion"},
    // Only this diagram has it (the drop when the Bullet surface stops carrying the force, at
    // about 28 s): checked in no run here; tests/plants/bolt_on_surface_test.cc shows it moving
    // the drop threshold against the closed form 1 - SmoothStep(F_env / (ratio F_cmd)).
    {"bolt_insertion_bullet", "bolt.drop_force_ratio", nullptr},
};
#undef HANDSIM_BULLET_STRATEGY

bool Matches(const char* pattern, const std::string& name) {
  const std::string p(pattern);
  if (!p.empty() && p.back() == '*') return name.rfind(p.substr(0, p.size() - 1), 0) == 0;
  return name == p;
}

bool PathMatches(const char* pattern, const std::string& path) {
  std::string p(pattern);
  if (p.size() > 2 && p.compare(p.size() - 2, 2, ".*") == 0) {  // every parameter of a block
    const size_t dot = path.rfind('.');
    if (dot == std::string::npos) return false;
    return PathMatches(p.substr(0, p.size() - 2).c_str(), path.substr(0, dot));
  }
  return path == p ||
         (path.size() > p.size() && path.compare(path.size() - p.size(), p.size(), p) == 0 &&
          path[path.size() - p.size() - 1] == '.');
}

// The entry of `list` for `path` in `diagram`, or null.
template <class Entry, std::size_t N>
const Entry* FindListed(const Entry (&list)[N], const std::string& diagram,
                        const std::string& path) {
  for (const Entry& entry : list)
    if (Matches(entry.diagram, diagram) && PathMatches(entry.path, path)) return &entry;
  return nullptr;
}

double ShortRun(const DiagramEntry& entry) {
  for (const RunLength& r : kRunLengths)
    if (Matches(r.diagram, entry.name)) return std::min(entry.duration, r.t_final);
  return std::min(entry.duration, kShortRun);
}

double MovedElement(double x, const ParameterSpec& spec) {
  const bool integral = spec.description.find("fraction is ignored") != std::string::npos;
  for (const int direction : {1, -1}) {
    const double step = integral ? x + direction
                        : x != 0 ? (direction > 0 ? 1.1 * x : 0.9 * x)
                                 : 0.1 * direction;
    if (spec.Contains(step)) return step;
    if (integral) continue;
    const double end = step > x ? spec.max : spec.min;
    const double halfway = x + (end - x) / 2;
    if (std::isfinite(end) && halfway != x && spec.Contains(halfway)) return halfway;
  }
  FAIL("no other value inside the range " << spec.RangeText() << " of '" << spec.name
                                          << "' by the rule, from " << x);
  return x;
}

Matrix MovedValue(const Matrix& value, const ParameterSpec& spec) {
  Matrix moved = value;
  for (Eigen::Index i = 0; i < moved.size(); ++i)
    moved.data()[i] = MovedElement(value.data()[i], spec);
  return moved;
}

bool SameLog(const SignalLog& a, const SignalLog& b) {
  return a.columns == b.columns && a.times == b.times && a.values == b.values;
}

// Runs `name` once per listed parameter moved by the rule and checks that each changes the log
// or is refused naming itself.
void CheckEveryParameterActs(const std::string& name) {
  const auto start = std::chrono::steady_clock::now();
  const PreparedDiagram prepared(BuiltinDiagrams().Find(name));
  const double short_run = ShortRun(prepared.entry());
  std::map<double, SignalLog> defaults;  // the default run's log, by duration
  auto run = [&](double t_final, std::vector<ParameterAssignment> set) {
    RunRequest request = prepared.DefaultRequest();
    request.t_final = t_final;
    request.parameters = std::move(set);
    return prepared.Run(request);
  };
  auto default_log = [&](double t_final) -> const SignalLog& {
    auto it = defaults.find(t_final);
    if (it == defaults.end()) {
      RunResult r = run(t_final, {});
      INFO(name << " with its defaults for " << t_final << " s: " << r.error);
      REQUIRE(r.ok);
      it = defaults.emplace(t_final, std::move(r.log)).first;
    }
    return it->second;
  };
  int late_count = 0, conditional_count = 0, unreached_count = 0, failed_count = 0,
      costly_count = 0, fixed_count = 0;
  for (const ParameterInfo& p : prepared.parameters()) {
    if (p.spec->min == p.spec->max) {
      // A value fixed at construction (its range is that value): any other is refused, naming
      // the parameter.
      ++fixed_count;
      RunRequest request = prepared.DefaultRequest();
      request.t_final = short_run;
      request.parameters = {{p.path, 1.1 * p.spec->default_value.array() + 0.1}};
      CHECK_THROWS_WITH(prepared.Run(request), Contains(p.path) && Contains("out of range"));
      continue;
    }
    const Matrix moved = MovedValue(p.spec->default_value, *p.spec);
    const LateParameter* late = FindListed(kLateParameters, name, p.path);
    const UnreachedParameter* unreached = FindListed(kUnreachedParameters, name, p.path);
    const double t_final = late ? late->t_final : unreached ? prepared.entry().duration : short_run;
    INFO(name << ": parameter " << p.path << " [" << p.spec->unit << "] range "
              << p.spec->RangeText() << ", default " << p.spec->default_value.transpose()
              << ", moved to " << moved.transpose() << ", run for " << t_final << " s");
    // A conditional parameter: its companion moved in both runs.
    std::vector<ParameterAssignment> base_set;
    const ConditionalParameter* conditional = FindListed(kConditionalParameters, name, p.path);
    if (conditional) {
      const std::string block = p.path.substr(0, p.path.rfind('.'));
      const size_t dot = block.rfind('.');
      const std::string needs = conditional->needs;
      const std::string companion =
          needs[0] == '.' ? block + needs  // a parameter of the same block
                          : (dot == std::string::npos ? "" : block.substr(0, dot + 1)) + needs;
      const ParameterInfo& other = FindParameter(prepared.parameters(), companion);
      base_set.push_back({companion, MovedValue(other.spec->default_value, *other.spec)});
      ++conditional_count;
    }
    INFO((conditional
              ? std::string("moved together with ") + conditional->needs + ": " + conditional->why
              : std::string("alone")));
    std::vector<ParameterAssignment> set = base_set;
    set.push_back({p.path, moved});
    RunResult result;
    try {
      result = run(t_final, set);
    } catch (const DiagramError& e) {
      // Refused before running: the message must name the parameter.
      CHECK_THAT(e.what(), Contains(p.path));
      continue;
    }
    INFO("error: " << result.error);
    if (const CostlyParameter* costly = FindListed(kCostlyParameters, name, p.path)) {
      ++costly_count;
      INFO("acts only after the short run; checked in "
           << (costly->checked_in ? costly->checked_in : "no diagram's run")
           << " (or listed as unreached there)");
      CHECK(result.ok);
      CHECK(SameLog(result.log, default_log(t_final)));
      continue;
    }
    if (unreached) {
      // Listed as never reached: checked to change nothing in a whole default run (else it
      // belongs to no list).
      ++unreached_count;
      INFO("listed as unreached: " << unreached->why);
      CHECK(result.ok);
      CHECK(SameLog(result.log, default_log(t_final)));
      continue;
    }
    // A run that fails has acted too: it must say why (a solver failure or a NaN names the
    // block and time), and is reported.
    if (!result.ok) {
      ++failed_count;
      CHECK_FALSE(result.error.empty());
      std::cout << name << ": " << p.path << " moved to " << moved.transpose()
                << " makes the run fail: " << result.error.substr(0, 200) << "\n";
      continue;
    }
    if (conditional) {
      const RunResult base = run(t_final, base_set);
      REQUIRE(base.ok);
      CHECK_FALSE(SameLog(result.log, base.log));
      // And alone it does nothing, or it would not need the list.
      const RunResult alone = run(t_final, {{p.path, moved}});
      CHECK(SameLog(alone.log, default_log(t_final)));
      continue;
    }
    CHECK_FALSE(SameLog(result.log, default_log(t_final)));
    if (late) {
      ++late_count;
      INFO("listed as acting only after " << short_run << " s: " << late->why);
      const RunResult early = run(short_run, {{p.path, moved}});
      CHECK(early.ok);
      CHECK(SameLog(early.log, default_log(short_run)));
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << name << ": " << prepared.parameters().size() << " parameters checked (" << late_count
            << " in a longer run, " << conditional_count << " with another, " << unreached_count
            << " listed as unreached, " << costly_count << " checked in another diagram, "
            << failed_count << " failing, " << fixed_count << " fixed and refused) in " << seconds
            << " s\n";
}

// Every registered diagram, each its own test case below (CTest runs them in parallel).
const char* const kDiagrams[] = {
    "mass_spring_pid",
    "mass_spring_pid_discrete",
    "assembly_stiffness_control",
    "assembly_stiffness_control_no_perturbation",
    "bolt_insertion",
    "bolt_insertion_bullet",
    "allegro_grasp",
    "ismc_finger",
    "ismc_case1a",
    "ismc_case1b",
    "ismc_case1c",
    "berul_case2_posture",
    "berul_case3_tracking",
    "berul_grasp",
    "berul_grasp_rubber_40mV",
    "berul_grasp_spongy",
    "berul_grasp_balloon",
    "lwr_impedance",
    "teaching_fig2",
    "teaching_fig2_pressure",
    "teaching_drawing",
    "grasp_demonstration",
    "bulb_demonstration_trial",
    "door_opening",
    "door_opening_stepwise",
    "door_opening_full_dynamics",
    "match_lighting_high",
    "match_lighting_low",
    "match_lighting_learned",
    "match_teaching",
    "pouring",
    "pouring_glass_moved",
    "pouring_push_pouring",
    "pouring_push_reaching",
    "pouring_default_stiffness",
    "pouring_teaching",
};

}  // namespace

TEST_CASE("the parameters test covers every registered diagram") {
  std::set<std::string> registered, listed(std::begin(kDiagrams), std::end(kDiagrams));
  for (const DiagramEntry& e : BuiltinDiagrams().entries()) registered.insert(e.name);
  CHECK(registered == listed);
}

namespace {
bool ListedParameterExists(const char* diagram, const char* path) {
  bool found = false;
  for (const char* name : kDiagrams) {
    if (!Matches(diagram, name)) continue;
    const PreparedDiagram prepared(BuiltinDiagrams().Find(name));
    for (const ParameterInfo& p : prepared.parameters()) found = found || PathMatches(path, p.path);
  }
  return found;
}

}  // namespace

TEST_CASE("every late, conditional and unreached parameter of the lists exists") {
  for (const LateParameter& late : kLateParameters) {
    INFO(late.diagram << ": " << late.path);
    CHECK(ListedParameterExists(late.diagram, late.path));
  }
  for (const ConditionalParameter& c : kConditionalParameters) {
    INFO(c.diagram << ": " << c.path);
    CHECK(ListedParameterExists(c.diagram, c.path));
  }
  for (const UnreachedParameter& u : kUnreachedParameters) {
    INFO(u.diagram << ": " << u.path);
    CHECK(ListedParameterExists(u.diagram, u.path));
  }
  for (const CostlyParameter& c : kCostlyParameters) {
    INFO(c.diagram << ": " << c.path << ", checked in "
                   << (c.checked_in ? c.checked_in : "no diagram's run"));
    CHECK(ListedParameterExists(c.diagram, c.path));
    if (c.checked_in) CHECK(ListedParameterExists(c.checked_in, c.path));
  }
}

#define HANDSIM_PARAMETERS_ACT(diagram)                                                 \
  TEST_CASE("every parameter of " diagram " changes its log when moved in its range") { \
    CheckEveryParameterActs(diagram);                                                   \
  }

HANDSIM_PARAMETERS_ACT("mass_spring_pid")
HANDSIM_PARAMETERS_ACT("mass_spring_pid_discrete")
HANDSIM_PARAMETERS_ACT("assembly_stiffness_control")
HANDSIM_PARAMETERS_ACT("assembly_stiffness_control_no_perturbation")
HANDSIM_PARAMETERS_ACT("bolt_insertion")
HANDSIM_PARAMETERS_ACT("bolt_insertion_bullet")
HANDSIM_PARAMETERS_ACT("allegro_grasp")
HANDSIM_PARAMETERS_ACT("ismc_finger")
HANDSIM_PARAMETERS_ACT("ismc_case1a")
HANDSIM_PARAMETERS_ACT("ismc_case1b")
HANDSIM_PARAMETERS_ACT("ismc_case1c")
HANDSIM_PARAMETERS_ACT("berul_case2_posture")
HANDSIM_PARAMETERS_ACT("berul_case3_tracking")
HANDSIM_PARAMETERS_ACT("berul_grasp")
HANDSIM_PARAMETERS_ACT("berul_grasp_rubber_40mV")
HANDSIM_PARAMETERS_ACT("berul_grasp_spongy")
HANDSIM_PARAMETERS_ACT("berul_grasp_balloon")
HANDSIM_PARAMETERS_ACT("lwr_impedance")
HANDSIM_PARAMETERS_ACT("teaching_fig2")
HANDSIM_PARAMETERS_ACT("teaching_fig2_pressure")
HANDSIM_PARAMETERS_ACT("teaching_drawing")
HANDSIM_PARAMETERS_ACT("grasp_demonstration")
HANDSIM_PARAMETERS_ACT("bulb_demonstration_trial")
HANDSIM_PARAMETERS_ACT("door_opening")
HANDSIM_PARAMETERS_ACT("door_opening_stepwise")
HANDSIM_PARAMETERS_ACT("door_opening_full_dynamics")
HANDSIM_PARAMETERS_ACT("match_lighting_high")
HANDSIM_PARAMETERS_ACT("match_lighting_low")
HANDSIM_PARAMETERS_ACT("match_lighting_learned")
HANDSIM_PARAMETERS_ACT("match_teaching")
HANDSIM_PARAMETERS_ACT("pouring")
HANDSIM_PARAMETERS_ACT("pouring_glass_moved")
HANDSIM_PARAMETERS_ACT("pouring_push_pouring")
HANDSIM_PARAMETERS_ACT("pouring_push_reaching")
HANDSIM_PARAMETERS_ACT("pouring_default_stiffness")
HANDSIM_PARAMETERS_ACT("pouring_teaching")

TEST_CASE("a gain the ISMC loop takes from an input is not a parameter, and says which one acts") {
  const PreparedDiagram prepared(BuiltinDiagrams().Find("ismc_finger"));
  RunRequest request = prepared.DefaultRequest();
  request.parameters = {{"reference_model.G_f", Matrix::Constant(1, 1, 1.0)}};
  CHECK_THROWS_WITH(prepared.Run(request), Contains("set G_f.value instead"));
  request.parameters = {{"controller.K_s", Matrix::Constant(1, 1, 5.0)}};
  CHECK_THROWS_WITH(prepared.Run(request), Contains("set reference_model.K_s instead"));
  request.parameters = {{"controller.K_i", Matrix::Constant(1, 1, 5.0)}};
  CHECK_THROWS_WITH(prepared.Run(request), Contains("set reference_model.K_i instead"));
  // With the tuner, G_f comes from the tuner's output: its parameters are named.
  const PreparedDiagram tuned(BuiltinDiagrams().Find("berul_grasp"));
  request = tuned.DefaultRequest();
  request.parameters = {{"index.controller.G_f", Matrix::Constant(1, 1, 1.0)}};
  CHECK_THROWS_WITH(tuned.Run(request), Contains("fed by output 'G_f' of index.tuner") &&
                                            Contains("index.tuner.initial_G_f"));
}

TEST_CASE("one parameter sets the gain of both the reference model and the ISMC controller") {
  // Case 1a and 1b are one loop with K_s 4 and 25 (K_i 5 both): case 1a with
  // reference_model.K_s = 25 must be case 1b, to the bit, only if the controller's sliding
  // surface follows the reference model's gain.
  const double t_final = 2.0;  // the first push starts at 1 s
  const PreparedDiagram a(BuiltinDiagrams().Find("ismc_case1a"));
  const PreparedDiagram b(BuiltinDiagrams().Find("ismc_case1b"));
  RunRequest request = a.DefaultRequest();
  request.t_final = t_final;
  request.parameters = {{"reference_model.K_s", Matrix::Constant(1, 1, 25.0)}};
  const RunResult moved = a.Run(request);
  RunRequest b_request = b.DefaultRequest();
  b_request.t_final = t_final;
  const RunResult reference = b.Run(b_request);
  REQUIRE(moved.ok);
  REQUIRE(reference.ok);
  CHECK(SameLog(moved.log, reference.log));
  // And 1c is 1a with K_i 25.
  const PreparedDiagram c(BuiltinDiagrams().Find("ismc_case1c"));
  request.parameters = {{"reference_model.K_i", Matrix::Constant(1, 1, 25.0)}};
  RunRequest c_request = c.DefaultRequest();
  c_request.t_final = t_final;
  CHECK(SameLog(a.Run(request).log, c.Run(c_request).log));
}
