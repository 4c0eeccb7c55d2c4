#include "diagrams/paper003/berul_finger_loop.h"

#include <cmath>
#include <numbers>

#include "blocks/compliance/task_space_model_evaluator.h"
#include "blocks/math/demux.h"
#include "blocks/math/gain.h"
#include "blocks/math/sum.h"
#include "blocks/sources/constant.h"
#include "blocks/sources/signal_generator.h"
#include "blocks/sources/smooth_ramp.h"
#include "framework/check.h"
#include "framework/diagram_builder.h"
#include "plants/berul/pressure_sensor.h"
#include "plants/berul/task_space_models.h"

namespace handsim {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kControlPeriod = 1e-3;  // [s]: the paper's 1 kHz dSPACE loops

// Reflected actuator inertia [kg*m^2], chosen: a 1e-7 kg*m^2 rotor behind a ~70:1 lead-screw and
// push-rod transmission. It makes the task-space mass ~0.3 kg instead of 10-40 g, the posture
// gains come close to the paper's, and the stiffest mode (the stiction slope Fs / eps over the
// inertia, ~800 1/s) slow enough for a fixed 1 ms explicit step. (delta stays at the
// task_space_models value: at 0.005 m/s the ring finger hunted in stick-slip on the rubber ball.)
constexpr double kActuatorInertia = 5e-4;
// Posture gains, chosen (the paper's K_dp = 2, K_SL = 16 / 160: section 5.2). K_dp: the sampled
// null-space damping needs K_dp T / M < 2 at 1 kHz, M ~ 5.4e-4 kg*m^2 here, so K_dp < ~1.1 (the
// paper's 2 diverges in 20 ms: study berul_case2_paper_gains). K_SL: above |B M^-1 G| (eq 29);
// berul_case2_posture uses the paper's 16 / 160, which also hold but bring the index finger's
// posture in ~10x slower.
constexpr double kPostureDamping = 0.05;     // K_dp [N*m*s/rad], chosen
constexpr double kPostureSlidingGain = 200;  // K_SL [1/s^2], chosen

// The hand is "kept upright" in the paper's cases 2 and 3: the fingers point up, so gravity acts
// along -x of each finger's base frame (x runs along the extended finger).
constexpr double kUprightGravityAngle = kPi;

BerulFingerParameters FingerParameters(const FingerLoopOptions& o) {
  BerulFingerParameters p =
      o.digit == BerulDigit::kRing ? RingFingerParameters() : IndexFingerParameters();
  p.gravity_angle = kUprightGravityAngle;
  p.viscous *= o.friction_scale;
  p.coulomb *= o.friction_scale;
  p.stiction *= o.friction_scale;
  p.smoothing_velocity = o.smoothing_velocity;
  p.actuator_inertia = Vector::Constant(p.coupling.cols(), o.actuator_inertia);
  p.contact_force_input = true;
  if (o.theta0.size() > 0) p.theta0 = o.theta0;
  {
    // Place the object centre beyond the fingertip along its closing direction (all actuated
    // coordinates increasing), R + pad + gap away, so that r(0) = R + pad + gap.
    const BerulFinger probe(p);
    const auto context = probe.CreateDefaultContext();
    const berul::PlanarChain chain = probe.GetChain(*context);
    const berul::JointVector q = probe.GetLinkAngles(*context);
    const Eigen::Vector2d closing =
        berul::FingertipJacobian(chain, q) *
        (probe.GetCoupling(*context) * berul::JointVector::Ones(probe.num_dofs()));
    const double distance =
        o.object ? o.object->radius + o.object->pad_radius + o.object_gap : o.free_center_distance;
    p.object_center = berul::FingertipPosition(chain, q) + distance * closing.normalized();
  }
  return p;
}

BerulThumbParameters ThumbLoopParameters(const FingerLoopOptions& o) {
  BerulThumbParameters p = ThumbParameters();
  p.gravity = Eigen::Vector3d(-9.81, 0, 0);  // upright, as the fingers
  p.viscous *= o.friction_scale;
  p.coulomb *= o.friction_scale;
  p.stiction *= o.friction_scale;
  p.smoothing_velocity = o.smoothing_velocity;
  p.actuator_inertia = Eigen::Vector2d::Constant(o.actuator_inertia);
  p.contact_force_input = true;
  if (o.theta0.size() > 0) p.theta0 = o.theta0.head<2>();
  {
    const BerulThumb probe(p);
    const auto context = probe.CreateDefaultContext();
    const berul::ThumbModel model = probe.GetModel(*context);
    // Closing: the push-rod flexes the chain (theta_0 increasing); abduction stays.
    const Eigen::Vector3d closing =
        berul::ThumbTipJacobian(model, p.theta0) * Eigen::Vector2d(1, 0);
    const double distance =
        o.object ? o.object->radius + o.object->pad_radius + o.object_gap : o.free_center_distance;
    p.object_center = berul::ThumbTipPosition(model, p.theta0) + distance * closing.normalized();
  }
  return p;
}

}  // namespace

const char* DigitName(BerulDigit digit) {
  switch (digit) {
    case BerulDigit::kIndex:
      return "index";
    case BerulDigit::kRing:
      return "ring";
    case BerulDigit::kThumb:
      return "thumb";
  }
  return "?";
}

FingerLoopOptions DefaultFingerLoopOptions(BerulDigit digit) {
  // The controller settings chosen for the plants/berul fingers (Gamma_0 above the eq 26 bound,
  // delta from the 1 kHz sampling; posture gains scaled to the light fingers): see
  // plants/berul/task_space_models.cc.
  FingerLoopOptions o;
  o.digit = digit;
  switch (digit) {
    case BerulDigit::kIndex:
      o.ismc = IndexFingerIsmcSettings();
      o.posture_settings = IndexFingerPostureSettings();
      o.theta0 = Eigen::Vector2d(0.15, 0.25);
      break;
    case BerulDigit::kRing:
      o.ismc = RingFingerIsmcSettings();
      o.posture = false;  // one actuator: no null space (N = 0)
      o.theta0 = Vector::Constant(1, 0.2);
      break;
    case BerulDigit::kThumb:
      o.ismc = ThumbIsmcSettings();
      o.posture_settings = ThumbPostureSettings();
      o.theta0 = Eigen::Vector2d(0.2, 0.3);
      break;
  }
  o.gains = o.ismc.gains;
  o.actuator_inertia = kActuatorInertia;
  if (o.posture) {
    o.posture_settings.K_dp = kPostureDamping;
    o.posture_settings.K_SL = kPostureSlidingGain;
    o.posture_settings.delta_SL = kPostureSlidingGain * kControlPeriod;
  }
  return o;
}

double InitialRadius(const FingerLoopOptions& options) {
  if (options.digit == BerulDigit::kThumb) {
    const BerulThumb thumb(ThumbLoopParameters(options));
    return thumb.get_output_port("r").Eval(*thumb.CreateDefaultContext())[0];
  }
  const BerulFinger finger(FingerParameters(options));
  return finger.get_output_port("r").Eval(*finger.CreateDefaultContext())[0];
}

namespace {

// The steps of BuildFingerLoop, in the order they add their systems (the order is part of the
// logs: it fixes the entry order, and so the evaluation order of outputs with no dependency).

// The finger or thumb plant, and the task-space model its controllers use.
struct PlantAndModel {
  const System* plant = nullptr;
  std::shared_ptr<const TaskSpaceModel> model;
};

PlantAndModel AddPlant(DiagramBuilder& b, const FingerLoopOptions& o) {
  PlantAndModel out;
  if (o.digit == BerulDigit::kThumb) {
    const BerulThumbParameters p = ThumbLoopParameters(o);
    out.plant = b.AddNamedSystem<BerulThumb>("finger", p);
    out.model = std::make_shared<ThumbTaskSpaceModel>(p);
  } else {
    const BerulFingerParameters p = FingerParameters(o);
    out.plant = b.AddNamedSystem<BerulFinger>("finger", p);
    out.model = std::make_shared<FingerTaskSpaceModel>(p);
  }
  return out;
}

// The demand r_d and, when it moves, its first two derivatives (eq 19 and the sliding surface
// read them).
struct DemandPorts {
  bool moving = false;
  const OutputPort* r_d = nullptr;
  const OutputPort* r_d_dot = nullptr;
  const OutputPort* r_d_ddot = nullptr;
};

DemandPorts AddDemand(DiagramBuilder& b, const DemandProfile& demand, double r0) {
  DemandPorts out;
  out.moving = demand.close_amplitude != 0 || demand.approach_time > 0;
  if (demand.close_amplitude == 0 && out.moving && demand.reopen_time > 0) {
    // Close, open and close again: three half-cosine ramps of the same stroke, summed with
    // their derivatives.
    if (!(demand.reclose_time > demand.reopen_time + demand.approach_time))
      throw DiagramError("DemandProfile: reclose_time must come after the reopening ends (" +
                         FormatNumber(demand.reopen_time + demand.approach_time) + " s)");
    SmoothRampOptions ramp;
    ramp.start = r0;
    ramp.end = r0 - demand.depth;
    ramp.duration = demand.approach_time;
    auto* close = b.AddNamedSystem<SmoothRamp>("demand", ramp, "m");
    ramp.start = 0;
    ramp.end = demand.depth;
    ramp.start_time = demand.reopen_time;
    auto* open = b.AddNamedSystem<SmoothRamp>("demand_open", ramp, "m");
    ramp.end = -demand.depth;
    ramp.start_time = demand.reclose_time;
    auto* reclose = b.AddNamedSystem<SmoothRamp>("demand_reclose", ramp, "m");
    auto* sum = b.AddNamedSystem<Sum>("demand_sum", "+++", 3);
    b.Connect(close->get_output_port("trajectory"), sum->get_input_port(0));
    b.Connect(open->get_output_port("trajectory"), sum->get_input_port(1));
    b.Connect(reclose->get_output_port("trajectory"), sum->get_input_port(2));
    auto* split = b.AddNamedSystem<Demux>("demand_split", std::vector<int>{1, 1, 1});
    b.Connect(sum->get_output_port(0), split->get_input_port(0));
    out.r_d = &split->get_output_port(0);
    out.r_d_dot = &split->get_output_port(1);
    out.r_d_ddot = &split->get_output_port(2);
  } else if (demand.close_amplitude == 0 && out.moving) {
    SmoothRampOptions ramp;
    ramp.start = r0;
    ramp.end = r0 - demand.depth;
    ramp.duration = demand.approach_time;
    auto* source = b.AddNamedSystem<SmoothRamp>("demand", ramp, "m");
    out.r_d = &source->get_output_port("y");
    out.r_d_dot = &source->get_output_port("y_dot");
    out.r_d_ddot = &source->get_output_port("y_ddot");
  } else if (out.moving) {
    // r_d = r0 - depth - A/2 + (A/2) cos(w t), written as sines: each derivative adds pi/2.
    const double half = demand.close_amplitude / 2, w = 2 * kPi * demand.close_frequency;
    SignalGeneratorOptions wave;
    wave.frequency = demand.close_frequency;
    wave.amplitude = half;
    wave.offset = r0 - demand.depth - half;
    wave.phase = kPi / 2;
    out.r_d = &b.AddNamedSystem<SignalGenerator>("demand", Waveform::kSine, wave, "m")
                   ->get_output_port(0);
    wave.amplitude = half * w;
    wave.offset = 0;
    wave.phase = kPi;
    out.r_d_dot = &b.AddNamedSystem<SignalGenerator>("demand_rate", Waveform::kSine, wave, "m/s")
                       ->get_output_port(0);
    wave.amplitude = half * w * w;
    wave.phase = 3 * kPi / 2;
    out.r_d_ddot =
        &b.AddNamedSystem<SignalGenerator>("demand_acceleration", Waveform::kSine, wave, "m/s^2")
             ->get_output_port(0);
  } else {
    out.r_d = &b.AddNamedSystem<Constant>("demand", r0 - demand.depth, "m")->get_output_port(0);
  }
  return out;
}

// The force on the fingertip, connected to the plant: the object's and the bursts, summed (a
// zero source when there is neither).
const OutputPort& AddFingertipForce(DiagramBuilder& b, const FingerLoopOptions& o,
                                    const System& plant) {
  const OutputPort* contact = nullptr;
  if (o.object) {
    auto* object = b.AddNamedSystem<GraspedObject>("object", *o.object);
    b.Connect(plant, "r", *object, "r");
    b.Connect(plant, "r_dot", *object, "r_dot");
    contact = &object->get_output_port("force");
  }
  if (o.bursts.force > 0) {
    SignalGeneratorOptions pulse;
    pulse.amplitude = o.bursts.force;
    pulse.frequency = 1.0 / o.bursts.period;
    pulse.duty_cycle = o.bursts.width / o.bursts.period;
    pulse.delay = o.bursts.delay;
    const OutputPort& burst =
        b.AddNamedSystem<SignalGenerator>("bursts", Waveform::kPulse, pulse, "N")
            ->get_output_port(0);
    if (contact) {
      auto* total = b.AddNamedSystem<Sum>("fingertip_force", "++");
      b.Connect(*contact, total->get_input_port(0));
      b.Connect(burst, total->get_input_port(1));
      contact = &total->get_output_port(0);
    } else {
      contact = &burst;
    }
  }
  if (!contact) contact = &b.AddNamedSystem<Constant>("no_contact", 0.0, "N")->get_output_port(0);
  b.Connect(*contact, plant.get_input_port("contact_force"));
  return *contact;
}

// The pressure sensor on the fingertip force: its volts, and f_s in N for the controllers.
struct SensedForce {
  const OutputPort* volts = nullptr;
  const OutputPort* f_s = nullptr;
};

SensedForce AddSensor(DiagramBuilder& b, const FingerLoopOptions& o, const OutputPort& force) {
  PressureSensorParameters sensing;
  sensing.sample_period = kControlPeriod;
  sensing.noise_std = o.sensor_noise;
  sensing.seed = o.seed;
  auto* sensor = b.AddNamedSystem<PressureSensor>("sensor", sensing);
  b.Connect(force, sensor->get_input_port(0));
  // The controller works in N: volts times the sensor's 4.33 N/V.
  auto* to_newtons = b.AddNamedSystem<Gain>("volts_to_newtons", sensing.gain);
  b.Connect(*sensor, *to_newtons);
  return {&sensor->get_output_port(0), &to_newtons->get_output_port(0)};
}

// G_f: the tuner's (Fig 5), or a constant; one source feeds the controller and the model.
const OutputPort& AddGfSource(DiagramBuilder& b, const FingerLoopOptions& o,
                              const OutputPort& f_s) {
  if (o.tuner) {
    GfTunerSettings tuning = *o.tuner;
    tuning.period = kControlPeriod;
    auto* tuner = b.AddNamedSystem<GfTuner>("tuner", tuning);
    b.Connect(f_s, tuner->get_input_port(0));
    return tuner->get_output_port("G_f");
  }
  return b.AddNamedSystem<Constant>("G_f", o.gains.G_f, "m/(N*s^2)")->get_output_port(0);
}

// The reference model of eq 19, driven by the demand, f_s and G_f.
const VirtualReferenceModel& AddReferenceModel(DiagramBuilder& b, const FingerLoopOptions& o,
                                               double r0, const DemandPorts& demand,
                                               const OutputPort& f_s, const OutputPort& g_f) {
  auto* reference = b.AddNamedSystem<VirtualReferenceModel>("reference_model", o.gains, r0, 0.0,
                                                            demand.moving, true);
  b.Connect(*demand.r_d, reference->get_input_port("r_d"));
  b.Connect(f_s, reference->get_input_port("f_s"));
  b.Connect(g_f, reference->get_input_port("G_f"));
  return *reference;
}

// The task controller (eqs 8-9, 16-17), its inputs connected; returns it.
const IsmcTaskController& AddTaskController(DiagramBuilder& b, const FingerLoopOptions& o,
                                            const PlantAndModel& pm, const System& model_terms,
                                            const DemandPorts& demand,
                                            const VirtualReferenceModel& reference,
                                            const OutputPort& f_s, const OutputPort& g_f) {
  IsmcSettings ismc = o.ismc;
  ismc.gains = o.gains;
  ismc.period = kControlPeriod;
  ismc.demand_derivative_inputs = demand.moving;
  ismc.G_f_input = true;
  // The sliding surface (eq 8) uses the reference model's K_s and K_i (eq 19): one parameter
  // each (reference_model.K_s, reference_model.K_i), as G_f has one source.
  ismc.gains_input = true;
  ismc.model_terms_input = true;
  auto* controller = b.AddNamedSystem<IsmcTaskController>("controller", pm.model, ismc);
  b.Connect(*pm.plant, "q", *controller, "q");
  b.Connect(*pm.plant, "qd", *controller, "qd");
  b.Connect(model_terms, "terms", *controller, "model_terms");
  b.Connect(*demand.r_d, controller->get_input_port("r_d"));
  if (demand.moving) {
    b.Connect(*demand.r_d_dot, controller->get_input_port("r_d_dot"));
    b.Connect(*demand.r_d_ddot, controller->get_input_port("r_d_ddot"));
    b.Connect(*demand.r_d_dot, reference.get_input_port("r_d_dot"));
    b.Connect(*demand.r_d_ddot, reference.get_input_port("r_d_ddot"));
  }
  b.Connect(f_s, controller->get_input_port("f_s"));
  b.Connect(g_f, controller->get_input_port("G_f"));
  b.Connect(reference, "K_s", *controller, "K_s");
  b.Connect(reference, "K_i", *controller, "K_i");
  return *controller;
}

// Eq 11: the task torque plus the null-space posture torque of the posture controller (eq
// 12-15), for a finger with more than one joint; exports the posture cost "U". Returns the
// total torque.
const OutputPort& AddPostureTorque(DiagramBuilder& b, const FingerLoopOptions& o,
                                   const PlantAndModel& pm, const System& model_terms,
                                   const OutputPort& task_torque) {
  PostureSettings ps = o.posture_settings;
  ps.period = kControlPeriod;
  ps.mass_estimate_scale = o.ismc.mass_estimate_scale;
  ps.model_terms_input = true;
  auto* posture_controller = b.AddNamedSystem<PostureController>("posture", pm.model, ps);
  b.Connect(*pm.plant, "q", *posture_controller, "q");
  b.Connect(*pm.plant, "qd", *posture_controller, "qd");
  b.Connect(model_terms, "terms", *posture_controller, "model_terms");
  auto* total = b.AddNamedSystem<Sum>("torque", "++", pm.model->num_dofs());
  b.Connect(task_torque, total->get_input_port(0));
  b.Connect(posture_controller->get_output_port("torque"), total->get_input_port(1));
  b.ExportOutput(posture_controller->get_output_port("U"), "U");
  return total->get_output_port(0);
}

}  // namespace

std::unique_ptr<Diagram> BuildFingerLoop(const FingerLoopOptions& o, const std::string& name) {
  DiagramBuilder b;
  const PlantAndModel pm = AddPlant(b, o);
  const double r0 = InitialRadius(o);
  const DemandPorts demand = AddDemand(b, o.demand, r0);
  const OutputPort& fingertip_force = AddFingertipForce(b, o, *pm.plant);
  const SensedForce sensed = AddSensor(b, o, fingertip_force);
  const OutputPort& f_s = *sensed.f_s;
  const OutputPort& g_f = AddGfSource(b, o, f_s);
  const VirtualReferenceModel& reference = AddReferenceModel(b, o, r0, demand, f_s, g_f);

  // The controllers' model, evaluated once per sample for both of them.
  auto* model_terms = b.AddNamedSystem<TaskSpaceModelEvaluator>("model", pm.model);
  b.Connect(*pm.plant, "q", *model_terms, "q");
  b.Connect(*pm.plant, "qd", *model_terms, "qd");
  const IsmcTaskController& controller =
      AddTaskController(b, o, pm, *model_terms, demand, reference, f_s, g_f);

  const OutputPort* torque = &controller.get_output_port("torque");
  if (o.posture && pm.model->num_dofs() > 1)
    torque = &AddPostureTorque(b, o, pm, *model_terms, *torque);
  b.Connect(*torque, pm.plant->get_input_port("torque"));

  b.ExportOutput(*demand.r_d, "r_d");
  b.ExportOutput(reference.get_output_port("r_r"), "r_r");
  b.ExportOutput(pm.plant->get_output_port("r"), "r");
  b.ExportOutput(f_s, "f_s");
  b.ExportOutput(*sensed.volts, "volts");
  b.ExportOutput(controller.get_output_port("s"), "s");
  b.ExportOutput(controller.get_output_port("F_1"), "F_1");
  b.ExportOutput(*torque, "torque");
  b.ExportOutput(g_f, "G_f");
  return b.Build(name);
}

}  // namespace handsim
