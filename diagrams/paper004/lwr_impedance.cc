#include "diagrams/paper004/lwr_impedance.h"

#include "blocks/control/cartesian_impedance_controller.h"
#include "blocks/math/gain.h"
#include "blocks/sources/constant.h"
#include "blocks/sources/smooth_ramp.h"
#include "diagrams/registry.h"
#include "framework/diagram_builder.h"
#include "plants/robots/gravity_compensation.h"
#include "plants/robots/rigid_body_tree_plant.h"

namespace handsim {

std::shared_ptr<const RobotModel> LwrModel() {
  static const auto lwr = std::make_shared<const RobotModel>(
      RobotModel::FromUrdfFile(RobotModelPath("kuka_lwr4.urdf")));
  return lwr;
}

Vector LwrStartPose() {
  Vector q(7);
  q << 0.0, 0.6, 0.0, -1.4, 0.0, 0.7, 0.0;
  return q;
}

LwrArm AddLwrArm(DiagramBuilder* builder) {
  const auto lwr = LwrModel();
  RigidBodyTreeOptions o;
  o.frames = {"lwr_flange"};
  o.wrench_frames = {"lwr_flange"};
  o.q0 = LwrStartPose();
  auto* plant = builder->AddNamedSystem<RigidBodyTreePlant>("lwr", lwr, o);
  auto* gravity = builder->AddNamedSystem<GravityCompensation>("gravity_compensation", lwr);
  builder->Connect(*plant, "q", *gravity, "q");
  // The pose to hold: the flange's at the start.
  const Eigen::Matrix4d T0 = lwr->FramePose(o.q0, "lwr_flange");
  Vector pose_d(12);
  pose_d.head(3) = T0.topRightCorner<3, 1>();
  for (int c = 0; c < 3; ++c) pose_d.segment(3 + 3 * c, 3) = T0.block<3, 1>(0, c);
  return {plant, gravity, builder->AddNamedSystem<Constant>("pose_d", pose_d, "m")};
}

void ConnectImpedanceController(DiagramBuilder* builder, const LwrArm& arm,
                                const CartesianImpedanceController& controller,
                                const OutputPort* pose_source) {
  builder->Connect(*arm.plant, "lwr_flange", controller, "frame");
  builder->Connect(pose_source != nullptr ? *pose_source : arm.pose_d->get_output_port("y"),
                   controller.get_input_port("pose_d"));
  builder->Connect(*arm.gravity, "torque", controller, "feedforward");
  builder->Connect(controller, "torque", *arm.plant, "torque");
}

std::unique_ptr<Diagram> BuildLwrImpedance(const LwrImpedanceOptions& options) {
  DiagramBuilder b;
  const LwrArm arm = AddLwrArm(&b);
  auto* controller = b.AddNamedSystem<CartesianImpedanceController>("impedance", 7, options.period);
  Vector k(6), d(6);
  k << Vector::Constant(3, options.stiffness), Vector::Constant(3, options.rotational_stiffness);
  d << Vector::Constant(3, options.damping), Vector::Constant(3, options.rotational_damping);
  auto* stiffness = b.AddNamedSystem<Constant>("stiffness", k, "N/m");
  auto* damping = b.AddNamedSystem<Constant>("damping", d, "N*s/m");
  SmoothRampOptions ramp;
  ramp.start = 0;
  ramp.end = options.push;
  ramp.start_time = options.push_start;
  ramp.duration = options.push_rise;
  auto* push = b.AddNamedSystem<SmoothRamp>("push_magnitude", ramp, "N");
  Matrix direction = Matrix::Zero(6, 1);
  direction(1, 0) = 1;  // along base y
  auto* wrench = b.AddNamedSystem<Gain>("push", direction);
  ConnectImpedanceController(&b, arm, *controller);
  b.Connect(*stiffness, "y", *controller, "stiffness");
  b.Connect(*damping, "y", *controller, "damping");
  b.Connect(push->get_output_port("y"), wrench->get_input_port(0));
  b.Connect(wrench->get_output_port(0), arm.plant->get_input_port("wrench_lwr_flange"));
  b.ExportOutput(arm.plant->get_output_port("q"), "q");
  b.ExportOutput(arm.plant->get_output_port("lwr_flange_position"), "flange_position");
  b.ExportOutput(arm.plant->get_output_port("lwr_flange_velocity"), "flange_velocity");
  b.ExportOutput(controller->get_output_port("torque"), "torque");
  b.ExportOutput(wrench->get_output_port(0), "push");
  b.ExportOutput(arm.pose_d->get_output_port("y"), "pose_d");
  return b.Build("lwr_impedance");
}

void RegisterRobotDiagrams(DiagramRegistry* registry) {
  DiagramEntry e;
  e.name = "lwr_impedance";
  e.description =
      "KUKA LWR 4 (URDF) holding its flange pose under 1 kHz Cartesian impedance while a 20 N "
      "push along y yields it by F/K";
  e.duration = 4.0;
  e.simulator.integrator = "rk4";
  e.simulator.fixed_step = 1e-3;
  e.log_period = 1e-3;
  e.build = [] { return BuildLwrImpedance(); };
  e.units = {{"q", "rad"},  {"flange_position", "m"}, {"flange_velocity", "m/s"}, {"torque", "N*m"},
             {"push", "N"}, {"pose_d", "m"}};
  e.key_figures = [](const SignalLog& log) {
    const LwrImpedanceOptions o;
    const std::vector<double> y = log.Column("flange_position[1]");
    const double yield = y.back() - y.front();
    return std::vector<KeyFigure>{{"flange yield along y at the end", yield, "m", "",
                                   "F/K = " + std::to_string(o.push / o.stiffness) + " m"}};
  };
  registry->Add(e);
}

}  // namespace handsim

HANDSIM_REGISTER_DIAGRAMS(RegisterRobotDiagrams);
