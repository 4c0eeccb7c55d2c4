#include "diagrams/paper001/door_opening.h"

#include <cmath>
#include <string>
#include <vector>

#include "blocks/math/gain.h"
#include "blocks/math/mux.h"
#include "blocks/sources/constant.h"
#include "blocks/stiffness/finger_stiffness_capability.h"
#include "blocks/stiffness/task_oriented_setting.h"
#include "framework/diagram_builder.h"
#include "plants/door/door_try_monitor.h"
#include "plants/door/handle_grasp.h"
#include "plants/door/handle_in_palm_frame.h"
#include "plants/door/hinged_magnetic_door.h"
#include "plants/robots/fingertip_contact.h"
#include "plants/robots/rigid_body_tree_plant.h"
#include "plants/robots/variable_stiffness_joints.h"

namespace handsim {

// The joint-stiffness range of the CLASH-like hand (ClashLikeStiffnessRange). The CLASH paper
// (Friedl et al., "CLASH - A Compliant Sensorized Hand for Handling Delicate Objects", Front.
// Robot. AI 6:138, 2020) was found, but what could be read of it gives no joint stiffness in
// N*m/rad, and paper 001 gives none: the range is CHOSEN, for physical reasons:
//  - k_max = 3 N*m/rad: at the stiffest setting the joint's effort limit (1.5 N*m,
//    clash_like_hand.urdf) is reached at 0.5 rad of passive deflection, the deflection a
//    variable-stiffness finger keeps to survive impacts (CLASH's design goal);
//  - k_min = k_max / 10 = 0.3 N*m/rad: a 10:1 range, what antagonistic nonlinear-spring
//    actuators of this size reach;
//  - the same actuator at both joints of every finger; K(s) linear in the setting s (paper 001
//    does not give CLASH's map), tabulated at s = 0, 0.01, .., 1 (101 points: the baseline's
//    finest step is 0.01).
Matrix ClashLikeStiffnessTable(const ClashLikeStiffnessRange& r) {
  const int n = static_cast<int>(DoorHandleGrasp().q.size());
  Matrix table(n, r.settings);
  for (int e = 0; e < r.settings; ++e) {
    const double s = static_cast<double>(e) / (r.settings - 1);
    table.col(e).setConstant(r.k_min + s * (r.k_max - r.k_min));
  }
  return table;
}

// The grasp of Fig 6. The bar's axis runs along the palm's y (through both index fingers); the
// fingers move in the x-z plane. Each finger's distal phalanx is flexed to 0.5 rad from the
// palm's z axis and the proximal joint set so that the index tips and the thumb's tip (the
// mirror image) touch a 20 mm bar from its two sides: the index pads from the door's side (-x,
// "inside the handle"), the thumb from the other (+x); the pads meet the bar 29 deg (0.5 rad)
// above its horizontal diameter, curled over it. The pull x_ref is +x, away from the door.
const DoorGrasp& DoorHandleGrasp() {
  static const DoorGrasp grasp = [] {
    DoorGrasp g;
    g.hand = std::make_shared<const RobotModel>(
        RobotModel::FromUrdfFile(RobotModelPath("clash_like_hand.urdf")));
    const RobotModel& hand = *g.hand;
    g.fingers = {"index_a", "index_b", "thumb"};
    const double reach = g.bar_radius + g.tip_radius;
    const double distal_angle = 0.5;  // [rad], chosen (above)
    // clash_like_hand.urdf: proximal 0.055 m, distal 0.045 m; the thumb stands at x = 0.06 m
    // and mirrors the index fingers, so the bar's axis is at x = 0.03 m.
    const double tip_x = 0.03 - reach * std::cos(distal_angle);
    const double q0 = std::asin((tip_x - 0.045 * std::sin(distal_angle)) / 0.055);
    g.q = Vector::Zero(hand.num_joints());
    g.group.assign(static_cast<std::size_t>(hand.num_joints()), 0);
    for (const std::string& f : g.fingers) {
      const int j0 = hand.JointIndex(f + "_joint_0"), j1 = hand.JointIndex(f + "_joint_1");
      g.q[j0] = q0;
      g.q[j1] = distal_angle - q0;
      g.joints.push_back({j0, j1});
      if (f == "thumb")
        g.group[static_cast<std::size_t>(j0)] = g.group[static_cast<std::size_t>(j1)] = 1;
    }
    for (std::size_t i = 0; i < g.fingers.size(); ++i) {
      const std::string tip = g.fingers[i] + "_tip";
      g.tips.push_back(hand.FramePose(g.q, tip).topRightCorner<3, 1>());
      const Matrix j = hand.FrameJacobian(g.q, tip);
      Eigen::MatrixXd jt(3, 2);
      jt.col(0) = j.block(0, g.joints[i][0], 3, 1);
      jt.col(1) = j.block(0, g.joints[i][1], 3, 1);
      g.jacobians.push_back(jt);
    }
    const Eigen::Vector3d& index = g.tips[0];
    const double cx = 0.5 * (index.x() + g.tips[2].x());
    g.bar_centre = {cx, index.z() - std::sqrt(reach * reach - (cx - index.x()) * (cx - index.x()))};
    return g;
  }();
  return grasp;
}

AdaptationSchedule DoorSchedule(DoorStiffnessMethod method) {
  return method == DoorStiffnessMethod::kTaskOriented ? AdaptationSchedule::TaskOriented()
                                                      : AdaptationSchedule::StepWise();
}

TaskOrientedSettingOptions DoorTaskSettingOptions(const Eigen::Vector3d& task_vector,
                                                  const ClashLikeStiffnessRange& range) {
  const DoorGrasp& g = DoorHandleGrasp();
  TaskOrientedSettingOptions so;
  for (std::size_t i = 0; i < g.fingers.size(); ++i)
    so.fingers.push_back({g.jacobians[i], g.joints[i],
                          g.group[static_cast<std::size_t>(g.joints[i][0])], g.tips[i]});
  so.task_vector = task_vector;
  so.coupled = std::pair<int, int>{0, 1};  // the two index fingers share one actuator
  so.stiffness_table = ClashLikeStiffnessTable(range);
  so.grasp_behaviour = 0;  // section IV: K_grasp% = 0
  return so;
}

std::string DoorOpeningName(DoorStiffnessMethod method, bool full_dynamics) {
  return std::string(method == DoorStiffnessMethod::kTaskOriented ? "door_opening"
                                                                  : "door_opening_stepwise") +
         (full_dynamics ? "_full_dynamics" : "");
}

std::unique_ptr<Diagram> BuildDoorOpening(const DoorOpeningOptions& o) {
  const DoorGrasp& g = DoorHandleGrasp();
  const int n = static_cast<int>(g.q.size());
  const Matrix table = ClashLikeStiffnessTable(o.range);
  const bool task = o.method == DoorStiffnessMethod::kTaskOriented;
  DiagramBuilder b;

  auto* supervisor = b.AddNamedSystem<StiffnessAdaptationSupervisor>(
      "supervisor", DoorSchedule(o.method), o.try_duration, task ? "%" : "1");

  VariableStiffnessOptions vo;
  vo.stiffness_table = table;
  vo.group = g.group;
  vo.fixed_table = true;  // eq 10 (TaskOrientedStiffnessSetting) is built on the same table
  // The tip model (HandleGrasp) takes the joints' realised stiffness and does their mechanics.
  vo.stiffness_only = !o.full_dynamics;
  if (o.full_dynamics)
    vo.damping = Vector::Constant(n, 0.03);  // [N*m*s/rad], chosen: see the hand below
  auto* joints = b.AddNamedSystem<VariableStiffnessJoints>("joints", vo);

  if (task) {
    auto* setting = b.AddNamedSystem<TaskOrientedStiffnessSetting>(
        "task_oriented_setting", DoorTaskSettingOptions(o.task_vector, o.range));
    b.Connect(*supervisor, "setting", *setting, "task_behaviour");
    b.Connect(*setting, "setting", *joints, "s");
    b.ExportOutput(setting->get_output_port("desired_sigma"), "desired_sigma");
  } else {
    auto* common = b.AddNamedSystem<Mux>("common_setting", std::vector<int>{1, 1});
    b.Connect(supervisor->get_output_port("setting"), common->get_input_port(0));
    b.Connect(supervisor->get_output_port("setting"), common->get_input_port(1));
    b.Connect(*common, "y", *joints, "s");
  }

  HingedMagneticDoorOptions dopt;
  dopt.holding_force = o.holding_force;
  dopt.try_duration = o.try_duration;
  auto* door = b.AddNamedSystem<HingedMagneticDoor>("door", dopt);

  const OutputPort* handle_force = nullptr;
  const OutputPort* palm = nullptr;
  const System* tip_source = nullptr;  // the system with the outputs "<fingertip>_position"
  std::string tip_suffix;
  if (!o.full_dynamics) {
    // The fingers are modelled at their tips (HandleGrasp), on the joints' realised stiffness.
    HandleGraspOptions ho;
    ho.num_joints = n;
    ho.bar_centre = g.bar_centre;
    ho.bar_radius = g.bar_radius;
    ho.tip_radius = g.tip_radius;
    ho.try_duration = o.try_duration;
    ho.stroke = o.stroke;
    ho.pull_speed = o.pull_speed;
    for (std::size_t i = 0; i < g.fingers.size(); ++i) {
      HandleGraspFinger f;
      f.name = g.fingers[i];
      f.jacobian << g.jacobians[i](0, 0), g.jacobians[i](0, 1), g.jacobians[i](2, 0),
          g.jacobians[i](2, 1);
      f.joints = {g.joints[i][0], g.joints[i][1]};
      f.tip = {g.tips[i].x(), g.tips[i].z()};
      f.hooked = g.fingers[i] != "thumb";
      ho.fingers.push_back(f);
    }
    auto* grasp = b.AddNamedSystem<HandleGrasp>("grasp", ho);
    b.Connect(*joints, "stiffness", *grasp, "joint_stiffness");
    b.Connect(*door, "handle", *grasp, "handle");
    b.Connect(*grasp, "handle_force", *door, "handle_force");
    tip_source = grasp;
    handle_force = &grasp->get_output_port("handle_force");
    palm = &grasp->get_output_port("palm");
  } else {
    // The hand with its full dynamics, fixed at the palm (the arm's pull is the bar's motion in
    // the palm's frame, HandleInPalmFrame). Gravity is left out: the closing phase's motor
    // positions hold the fingers' 0.065 kg each wherever the hand is turned, and the tip model
    // has none either. The joints' damping, 0.03 N*m*s/rad (chosen), is about the tip model's
    // damping ratio of 0.7 at the middle setting (2 * 0.7 * sqrt(0.03 kg * 150 N/m) * (0.1 m)^2).
    RigidBodyTreeOptions ro;
    std::vector<std::string> tips;
    for (const std::string& f : g.fingers) tips.push_back(f + "_tip");
    ro.frames = tips;
    ro.wrench_frames = tips;
    ro.q0 = g.q;
    ro.gravity.setZero();
    ro.damping = Vector::Zero(n);  // all in the joints' elastic elements
    ro.reset_period = o.try_duration;
    auto* hand = b.AddNamedSystem<RigidBodyTreePlant>("hand", g.hand, ro);
    // The closing phase commands each finger's motors 3 mm past the contact, into the bar (the
    // tip model's preload): theta = q + J^-1 (3 mm towards the bar's axis), in the finger's plane.
    Vector theta = g.q;
    for (std::size_t i = 0; i < g.fingers.size(); ++i) {
      Eigen::Matrix2d j;
      j << g.jacobians[i](0, 0), g.jacobians[i](0, 1), g.jacobians[i](2, 0), g.jacobians[i](2, 1);
      const Eigen::Vector2d inward =
          (g.bar_centre - Eigen::Vector2d(g.tips[i].x(), g.tips[i].z())).normalized();
      const Eigen::Vector2d dq = j.inverse() * (0.003 * inward);
      theta[g.joints[i][0]] += dq[0];
      theta[g.joints[i][1]] += dq[1];
    }
    auto* motors = b.AddNamedSystem<Constant>("motor_positions", theta, "rad");
    b.Connect(*hand, "q", *joints, "q");
    b.Connect(*hand, "qd", *joints, "qd");
    b.Connect(*motors, "y", *joints, "theta");
    b.Connect(*joints, "torque", *hand, "torque");
    HandleInPalmFrameOptions bo;
    bo.bar_centre = {g.bar_centre.x(), 0, g.bar_centre.y()};
    bo.stroke = {o.try_duration, 0.1, o.pull_speed, o.stroke};
    auto* bar = b.AddNamedSystem<HandleInPalmFrame>("bar", bo);
    FingertipContactOptions co;
    co.fingertips = tips;
    co.tip_radius = g.tip_radius;
    co.object = Shape::Cylinder(g.bar_radius, 0.06);  // a 120 mm bar
    co.law.stiffness = 3e4;                           // the tip model's pad
    co.law.damping = 30;                              // its damping ratio 0.5 with 0.03 kg
    co.law.friction = 0;                              // frictionless, as the tip model
    auto* contact = b.AddNamedSystem<FingertipContact>("contact", co);
    for (const std::string& t : tips) {
      b.Connect(*hand, t + "_position", *contact, t + "_position");
      b.Connect(*hand, t + "_velocity", *contact, t + "_velocity");
      b.Connect(*contact, "wrench_" + t, *hand, "wrench_" + t);
    }
    b.Connect(*bar, "pose", *contact, "object_pose");
    b.Connect(*bar, "velocity", *contact, "object_velocity");
    b.Connect(*door, "handle", *bar, "handle");
    Matrix pull = Matrix::Zero(1, 6);
    pull(0, 0) = 1;  // the force on the bar along the pull
    auto* along = b.AddNamedSystem<Gain>("pull_on_bar", pull);
    b.Connect(contact->get_output_port("object_wrench"), along->get_input_port(0));
    b.Connect(along->get_output_port(0), door->get_input_port("handle_force"));
    tip_source = hand;
    tip_suffix = "_tip";
    b.ExportOutput(hand->get_output_port("q"), "q");
    handle_force = &along->get_output_port(0);
    palm = &bar->get_output_port("palm");
  }

  // Each try's outcome, from the hooked (index) fingertips in the palm's frame.
  DoorTryMonitorOptions mo;
  mo.hooked = {"index_a" + tip_suffix, "index_b" + tip_suffix};
  mo.bar_x = g.bar_centre.x();
  mo.try_duration = o.try_duration;
  auto* monitor = b.AddNamedSystem<DoorTryMonitor>("monitor", mo);
  b.Connect(*door, "handle", *monitor, "handle");
  b.Connect(*palm, monitor->get_input_port("palm"));
  for (const std::string& t : mo.hooked)
    b.Connect(*tip_source, t + "_position", *monitor, t + "_position");
  b.Connect(*monitor, "succeeded", *supervisor, "succeeded");

  std::vector<CapabilityFinger> cf;
  for (std::size_t i = 0; i < g.fingers.size(); ++i)
    cf.push_back({g.fingers[i], g.jacobians[i], g.joints[i]});
  auto* capability =
      b.AddNamedSystem<FingerStiffnessCapability>("capability", cf, n, o.task_vector);
  b.Connect(*joints, "stiffness", *capability, "joint_stiffness");

  b.ExportOutput(supervisor->get_output_port("setting"), task ? "task_behaviour" : "setting");
  b.ExportOutput(supervisor->get_output_port("tries"), "tries");
  b.ExportOutput(supervisor->get_output_port("done"), "done");
  b.ExportOutput(supervisor->get_output_port("succeeded"), "succeeded");
  b.ExportOutput(joints->get_output_port("stiffness"), "joint_stiffness");
  b.ExportOutput(capability->get_output_port("sigma_thumb"), "sigma_thumb");
  b.ExportOutput(capability->get_output_port("sigma_index_a"), "sigma_index");
  b.ExportOutput(capability->get_output_port("collective_sigma"), "sigma_collective");
  b.ExportOutput(*handle_force, "handle_force");
  b.ExportOutput(*palm, "palm");
  b.ExportOutput(monitor->get_output_port("hook_margin"), "hook_margin");
  b.ExportOutput(monitor->get_output_port("outcome"), "outcome");
  b.ExportOutput(door->get_output_port("handle"), "handle");
  return b.Build(DoorOpeningName(o.method, o.full_dynamics));
}

DiagramEntry DoorOpeningEntry(DoorStiffnessMethod method, bool full_dynamics) {
  const bool task = method == DoorStiffnessMethod::kTaskOriented;
  DiagramEntry e;
  e.name = DoorOpeningName(method, full_dynamics);
  e.paper = "001";
  e.description = std::string(
                      "paper 001's door (Fig 4, section IV): the CLASH-like hand hooked on a door "
                      "handle pulls; after each failed 2.5 s try the stiffness rises, ") +
                  (task ? "task-oriented (K_task% 0, +6, +1 near 100 -> eq 6-10 per actuator group)"
                        : "step-wise baseline (one common setting 0.5, +0.05, +0.01 near 1)") +
                  "; door force F_door = door.holding_force" +
                  (full_dynamics ? "; the hand's full dynamics (RigidBodyTreePlant, Bullet)"
                                 : "; the fingers modelled at their tips (eq 5)");
  DoorOpeningOptions o;
  o.method = method;
  o.full_dynamics = full_dynamics;
  const double tries = static_cast<double>(AdaptationSequence(DoorSchedule(method)).size());
  e.duration = tries * o.try_duration + 0.5;
  e.log_period = 0.01;
  e.simulator.rtol = 1e-5;
  e.simulator.atol = 1e-8;
  e.build = [o] { return BuildDoorOpening(o); };
  e.units = {{"task_behaviour", "%"}, {"setting", "1"},       {"tries", "1"},
             {"done", "1"},           {"succeeded", "1"},     {"joint_stiffness", "N*m/rad"},
             {"sigma_thumb", "N/m"},  {"sigma_index", "N/m"}, {"sigma_collective", "N/m"},
             {"handle_force", "N"},   {"palm", "m"},          {"hook_margin", "m"},
             {"outcome", "1"},        {"q", "rad"},           {"handle", "m"},
             {"desired_sigma", "N/m"}};
  e.stop = {"done", 0.5, "the door opened or the top setting failed"};
  e.figures = {
      {"fig8_sigma",
       "Fig 8: sigma along x_ref of thumb, index and collective",
       {"sigma_thumb", "sigma_index", "sigma_collective"},
       "N/m"},
      {"fig9_adaptation",
       "Fig 9: the adaptation across tries",
       {task ? "task_behaviour" : "setting"},
       task ? "%" : "1"},
      {"handle_force", "the fingers' pull on the handle", {"handle_force"}, "N"},
      {"hook_margin", "the hooked tips' distance before slipping off", {"hook_margin"}, "m"}};
  return e;
}

void RegisterDoorOpening(DiagramRegistry* registry) {
  registry->Add(DoorOpeningEntry(DoorStiffnessMethod::kTaskOriented));
  registry->Add(DoorOpeningEntry(DoorStiffnessMethod::kStepWise));
  registry->Add(DoorOpeningEntry(DoorStiffnessMethod::kTaskOriented, true));
}

}  // namespace handsim

HANDSIM_REGISTER_DIAGRAMS(RegisterDoorOpening);
