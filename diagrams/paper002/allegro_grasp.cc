#include "diagrams/paper002/allegro_grasp.h"

#include <string>
#include <vector>

#include "blocks/control/cartesian_impedance_controller.h"
#include "blocks/math/sum.h"
#include "blocks/sources/constant.h"
#include "diagrams/registry.h"
#include "framework/diagram_builder.h"
#include "plants/robots/fingertip_contact.h"
#include "plants/robots/free_body.h"
#include "plants/robots/gravity_compensation.h"
#include "plants/robots/rigid_body_tree_plant.h"

namespace handsim {

namespace {

const std::vector<std::string>& Tips() { return AllegroGraspTips(); }

// The six contact spheres: each finger's tip and its distal phalanx (a sphere of the same
// radius at joint 3, which touches when the finger wraps the object).
const std::vector<std::string>& ContactFrames() {
  static const std::vector<std::string> frames = {"thumb_tip",    "index_tip",    "middle_tip",
                                                  "thumb_link_3", "index_link_3", "middle_link_3"};
  return frames;
}

}  // namespace

const std::vector<std::string>& AllegroGraspTips() {
  static const std::vector<std::string> tips = {"thumb_tip", "index_tip", "middle_tip"};
  return tips;
}

std::shared_ptr<const RobotModel> AllegroThreeFingerHand() {
  // The paper grasps with three fingers: the ring finger is locked straight, which spares the
  // stiff solver its 8 states (its finite-difference Jacobian and dense LU grow with them).
  static const auto hand = std::make_shared<const RobotModel>(
      RobotModel::FromUrdfFile(RobotModelPath("allegro_hand_right.urdf"))
          .WithJointsLocked({"ring_joint_0", "ring_joint_1", "ring_joint_2", "ring_joint_3"},
                            Vector::Zero(4)));
  return hand;
}

// The ring finger is locked straight.
Vector AllegroPreGraspPose(const RobotModel& hand) {
  Vector q = Vector::Zero(hand.num_joints());
  auto set = [&](const std::string& joint, double value) { q[hand.JointIndex(joint)] = value; };
  for (const std::string f : {"index", "middle"}) {
    set(f + "_joint_1", 0.7);
    set(f + "_joint_2", 0.6);
    set(f + "_joint_3", 0.5);
  }
  set("thumb_joint_0", 1.2);
  set("thumb_joint_1", 0.3);
  set("thumb_joint_2", 0.4);
  set("thumb_joint_3", 0.4);
  return q;
}

std::unique_ptr<Diagram> BuildAllegroGrasp(const AllegroGraspOptions& options) {
  const std::shared_ptr<const RobotModel> hand = AllegroThreeFingerHand();
  const double tip_radius = 0.012;
  const Vector q0 = AllegroPreGraspPose(*hand);
  // The sphere sits at the tips' centroid, as large as lets the nearest contact sphere just
  // touch it.
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  for (const std::string& t : Tips()) center += hand->FramePose(q0, t).topRightCorner<3, 1>();
  center /= 3;
  double radius = 1;
  for (const std::string& t : ContactFrames())
    radius = std::min(radius,
                      (hand->FramePose(q0, t).topRightCorner<3, 1>() - center).norm() - tip_radius);

  DiagramBuilder b;
  RigidBodyTreeOptions o;
  o.frames = ContactFrames();
  o.wrench_frames = ContactFrames();
  o.q0 = q0;
  o.damping = Vector::Constant(hand->num_joints(), 2e-3);  // the joints' own friction (chosen)
  auto* plant = b.AddNamedSystem<RigidBodyTreePlant>("allegro", hand, o);
  auto* gravity = b.AddNamedSystem<GravityCompensation>("gravity_compensation", hand);
  FreeBodyOptions fo;
  fo.mass = options.object_mass;
  fo.inertia = Eigen::Vector3d::Constant(0.4 * fo.mass * radius * radius);  // a solid sphere
  fo.position = center;
  auto* object = b.AddNamedSystem<FreeBody>("object", fo);
  FingertipContactOptions co;
  co.fingertips = ContactFrames();
  co.tip_radius = tip_radius;
  co.object = Shape::Sphere(radius);
  co.law.stiffness = 2e4;  // [N/m] a soft fingertip pad (chosen)
  co.law.damping = 20;
  co.law.friction = options.friction;
  co.law.slip_speed = 1e-3;
  auto* contact = b.AddNamedSystem<FingertipContact>("contact", co);
  auto* push = b.AddNamedSystem<Constant>("human_push", Vector::Zero(6), "N");
  auto* sum = b.AddNamedSystem<Sum>("torque_sum", "++++", hand->num_joints());
  b.Connect(*plant, "q", *gravity, "q");
  b.Connect(gravity->get_output_port("torque"), sum->get_input_port(0));
  Vector k(6), d(6);
  k << Vector::Constant(3, options.stiffness), Vector::Zero(3);
  d << Vector::Constant(3, options.damping), Vector::Zero(3);
  auto* stiffness = b.AddNamedSystem<Constant>("stiffness", k, "N/m");
  auto* damping = b.AddNamedSystem<Constant>("damping", d, "N*s/m");
  auto* zero =
      b.AddNamedSystem<Constant>("no_feedforward", Vector::Zero(hand->num_joints()), "N*m");
  for (const std::string& frame : ContactFrames()) {
    b.Connect(*plant, frame + "_position", *contact, frame + "_position");
    b.Connect(*plant, frame + "_velocity", *contact, frame + "_velocity");
    b.Connect(*contact, "wrench_" + frame, *plant, "wrench_" + frame);
  }
  for (int i = 0; i < 3; ++i) {
    const std::string& tip = Tips()[i];
    // Each fingertip is pulled towards the sphere's centre where it started: the sphere stops
    // it, so it presses with about K times the distance.
    auto* c = b.AddNamedSystem<CartesianImpedanceController>(tip + "_impedance", hand->num_joints(),
                                                             options.period);
    Vector pose_d = Vector::Zero(12);
    pose_d.head(3) = center;
    pose_d.segment(3, 9) << 1, 0, 0, 0, 1, 0, 0, 0, 1;
    auto* target = b.AddNamedSystem<Constant>(tip + "_target", pose_d, "m");
    b.Connect(*plant, tip, *c, "frame");
    b.Connect(*target, "y", *c, "pose_d");
    b.Connect(*stiffness, "y", *c, "stiffness");
    b.Connect(*damping, "y", *c, "damping");
    b.Connect(*zero, "y", *c, "feedforward");
    b.Connect(c->get_output_port("torque"), sum->get_input_port(1 + i));
  }
  for (const std::string& frame : ContactFrames()) {
    b.ExportOutput(contact->get_output_port("normal_force_" + frame), "normal_force_" + frame);
    b.ExportOutput(contact->get_output_port("point_" + frame), "point_" + frame);
  }
  b.Connect(sum->get_output_port(0), plant->get_input_port("torque"));
  b.Connect(*object, "pose", *contact, "object_pose");
  b.Connect(*object, "velocity", *contact, "object_velocity");
  b.Connect(*contact, "object_wrench", *object, "contact_wrench");
  b.Connect(*push, "y", *object, "external_wrench");
  b.ExportOutput(contact->get_output_port("object_wrench"), "object_contact_wrench");
  b.ExportOutput(object->get_output_port("pose"), "object_pose");
  b.ExportOutput(object->get_output_port("velocity"), "object_velocity");
  b.ExportOutput(plant->get_output_port("q"), "q");
  return b.Build("allegro_grasp");
}

void RegisterAllegroGraspDiagrams(DiagramRegistry* registry) {
  DiagramEntry e;
  e.name = "allegro_grasp";
  e.description =
      "paper 002's hand: thumb, index and middle fingers of the Allegro hand (URDF) holding a "
      "free sphere by fingertip impedance, six contact spheres (tips and distal phalanges) "
      "through plants/bullet";
  e.duration = 2.0;
  e.log_period = 1e-3;
  e.simulator.rtol = 1e-4;  // the stiff contacts; the regularised stick creeps below 1e-3 m/s
  e.simulator.atol = 1e-6;
  e.build = [] { return BuildAllegroGrasp(); };
  e.units = {{"object_pose", "m"},
             {"object_velocity", "m/s"},
             {"q", "rad"},
             {"object_contact_wrench", "N"}};
  for (const std::string& t : ContactFrames()) {
    e.units["normal_force_" + t] = "N";
    e.units["point_" + t] = "m";
  }
  registry->Add(e);
}

}  // namespace handsim

HANDSIM_REGISTER_DIAGRAMS(RegisterAllegroGraspDiagrams);
