// One BERUL finger under the control loop of paper 003's Fig 4, as a Diagram: demand r_d, virtual
// reference model (eq 19), ISMC task controller (eq 3-8) and posture controller (eq 10-13) at
// 1 kHz with held torques, the finger plant (eq 1) with friction and stiction, an optional grasped
// object and fingertip pressure sensor, optional external force bursts and the G_f tuner (Fig 5).
// The diagrams of paper 003 (ismc_finger, berul_grasp and the cases) are built from it.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "blocks/compliance/gf_tuner.h"
#include "blocks/compliance/ismc_task_controller.h"
#include "blocks/compliance/posture_controller.h"
#include "blocks/compliance/virtual_reference_model.h"
#include "framework/diagram.h"
#include "plants/berul/berul_finger.h"
#include "plants/berul/berul_thumb.h"
#include "plants/berul/grasped_object.h"

namespace handsim {

enum class BerulDigit { kIndex, kRing, kThumb };

/// "index", "ring", "thumb".
const char* DigitName(BerulDigit digit);

/// The demand r_d(t), relative to the fingertip's initial radius r(0).
struct DemandProfile {
  /// r_d goes to r(0) - depth [m] (positive depth: towards the object)...
  double depth = 0;
  /// ...at once (0) or along a half-cosine of this duration [s] (SmoothRamp), with its
  /// derivatives fed to the controller and the reference model.
  double approach_time = 0;
  /// Opening/closing (case 3), instead of the approach: r_d = r(0) - depth - amplitude (1 -
  /// cos(2 pi f t)) / 2, a smooth close and open starting at rest. 0: none.
  double close_amplitude = 0;    ///< [m]
  double close_frequency = 0.2;  ///< f [Hz]
  /// Section 5.4's protocol (with approach_time > 0): the finger opens back to r(0) from this
  /// time [s] along the same half-cosine of approach_time, and closes again from reclose_time
  /// (> reopen_time + approach_time). 0: no reopening.
  double reopen_time = 0;
  double reclose_time = 0;  ///< [s]
};

/// Short calibrated pushes on the fingertip (case 1): a pulse train of force along +r (out of the
/// object, as a contact pushes), felt by the finger and sensed by the pressure sensor.
struct ForceBursts {
  double force = 0;    ///< [N], 0: none (the paper caps them at 0.025 V = 0.108 N)
  double period = 6;   ///< [s] between burst starts
  double width = 1.5;  ///< [s] each burst lasts
  double delay = 1;    ///< [s] start of the first burst
};

struct FingerLoopOptions {
  BerulDigit digit = BerulDigit::kIndex;
  /// Reference model and sliding surface gains (eq 8, 19), SI (f_s in N).
  ReferenceModelGains gains{8, 18, 0.5};
  /// ISMC settings; gains, period, demand_derivative_inputs, G_f_input and gains_input are set
  /// by the loop (the controller takes K_s, K_i from the reference model and G_f from the source
  /// both share: the parameters reference_model.K_s, reference_model.K_i and G_f.value or the
  /// tuner's set both blocks).
  IsmcSettings ismc;
  /// Posture control (eq 11-13); ignored for the one-actuator ring finger (N = 0).
  bool posture = true;
  PostureSettings posture_settings;
  /// Scales the plant's viscous, Coulomb and stiction friction (0: frictionless).
  double friction_scale = 1;
  /// Plant friction smoothing velocity [rad/s] (see berul::FrictionParameters).
  double smoothing_velocity = 0.01;
  /// Reflected actuator inertia on each actuated coordinate [kg*m^2] (plant and controller
  /// model). The paper's BERUL fingers are driven by motors through lead screws and push-rods;
  /// their rotors seen through the transmission dominate the light links' inertia. Chosen: see
  /// DefaultFingerLoopOptions.
  double actuator_inertia = 0;
  /// The grasped object; none: free motion (f_s = the bursts only).
  std::optional<GraspedObjectParameters> object;
  /// Gap between the pad and the object at the start [m]: the object centre is placed this far
  /// beyond R + pad along the fingertip's closing direction.
  double object_gap = 0.004;
  /// Without an object, the centre of the task frame is placed this far [m] along the closing
  /// direction, so that r(0) is this and closing strokes of a few cm stay clear of the
  /// kinematic minimum of r (where J = 0).
  double free_center_distance = 0.05;
  DemandProfile demand;
  ForceBursts bursts;
  /// The G_f tuner of Fig 5; none: G_f is the constant gains.G_f.
  std::optional<GfTunerSettings> tuner;
  double sensor_noise = 0;  ///< [V] standard deviation of the pressure sensor's noise
  std::uint64_t seed = 0;
  /// Initial actuated coordinates [rad] (empty: the digit's default open pose).
  Vector theta0;
};

/// The default options of each digit: its controller gains (chosen for the human-scale masses of
/// plants/berul, see the .cc), its open start pose and its posture target.
FingerLoopOptions DefaultFingerLoopOptions(BerulDigit digit);

/// Builds the loop. Exported outputs (logged): "r_d", "r_r", "r" [m], "f_s" [N], "volts" [V],
/// "s" [m/s], "F_1" [N], "torque" (n) [N*m], "G_f" [m/(N*s^2)], and "U" [1] when posture control
/// is on. Subsystem names (for parameter paths): "finger", "controller", "posture",
/// "reference_model", "object", "sensor", "tuner", "demand".
std::unique_ptr<Diagram> BuildFingerLoop(const FingerLoopOptions& options, const std::string& name);

/// The initial fingertip radius r(0) [m] the loop starts from (object placed or not).
double InitialRadius(const FingerLoopOptions& options);

}  // namespace handsim
