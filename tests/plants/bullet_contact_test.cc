// The Bullet geometry world and the compliant contact law against closed forms: a sphere's
// penetration into a box, a sphere resting on a plane at m g / k, a box sliding to rest at the
// Coulomb distance v0^2 / (2 mu g), the law itself at a hand-computed contact, and the query as a
// deterministic function of the poses.
#include <catch2/catch.hpp>
#include <cmath>

#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"
#include "plants/bullet/bullet_contact_force.h"

using namespace handsim;

namespace {

constexpr double kG = 9.81;

// A body that translates without turning: m x'' = F + m g, the force from a wrench input. It keeps
// the tests' truths one-dimensional; orientation stays the identity.
class TranslatingBody final : public LeafSystem {
 public:
  TranslatingBody(double mass, const Eigen::Vector3d& p0, const Eigen::Vector3d& v0) : mass_(mass) {
    DeclareVectorInputPort("wrench", 6);
    Vector x0(6);
    x0 << p0, v0;
    DeclareContinuousState(x0);
    DeclareVectorOutputPort("pose", 7, &TranslatingBody::CalcPose, DependsOn::NoInputs());
    DeclareVectorOutputPort("twist", 6, &TranslatingBody::CalcTwist, DependsOn::NoInputs());
  }
  void DoCalcTimeDerivatives(const Context& context, VectorView xdot) const override {
    const ConstVectorView x = context.get_continuous_state();
    const ConstVectorView wrench = EvalVectorInput(context, InputPortIndex{0});
    xdot.head<3>() = x.tail<3>();
    xdot.tail<3>() = wrench.head<3>() / mass_ + Eigen::Vector3d(0, 0, -kG);
  }

 private:
  void CalcPose(const Context& context, VectorView y) const {
    y.head<3>() = context.get_continuous_state().head<3>();
    y.tail<4>() << 1, 0, 0, 0;
  }
  void CalcTwist(const Context& context, VectorView y) const {
    y.head<3>() = context.get_continuous_state().tail<3>();
    y.tail<3>().setZero();
  }
  double mass_;
};

// A static ground whose top face is the plane z = 0.
ContactBody Ground() {
  ContactBody ground;
  ground.name = "ground";
  ground.shape = Shape::Box(Eigen::Vector3d(1, 1, 0.5));
  ground.fixed = true;
  ground.pose.position = Eigen::Vector3d(0, 0, -0.5);
  return ground;
}

struct Rig {
  std::unique_ptr<Diagram> diagram;
  const TranslatingBody* body;
  const BulletContactForce* contact;
};

Rig MakeRig(const Shape& shape, double mass, const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
            const CompliantContactParameters& law) {
  DiagramBuilder b;
  auto* body = b.AddNamedSystem<TranslatingBody>("body", mass, p0, v0);
  ContactBody moving;
  moving.name = "body";
  moving.shape = shape;
  auto* contact = b.AddNamedSystem<BulletContactForce>(
      "contact", std::vector<ContactBody>{moving, Ground()}, law);
  b.Connect(*body, "pose", *contact, "body_pose");
  b.Connect(*body, "twist", *contact, "body_twist");
  b.Connect(*contact, "body_wrench", *body, "wrench");
  return {b.Build("rig"), body, contact};
}

}  // namespace

TEST_CASE("GJK/EPA finds a sphere's penetration into a box with its normal and point") {
  ContactGeometry geometry;
  const int sphere = geometry.AddBody("sphere", Shape::Sphere(0.05));
  const int box = geometry.AddBody("box", Shape::Box(Eigen::Vector3d(1, 1, 0.5)));
  Pose box_pose;
  box_pose.position = Eigen::Vector3d(0, 0, -0.5);  // top face at z = 0
  for (const double depth : {1e-6, 1e-4, 0.02}) {
    Pose sphere_pose;
    sphere_pose.position = Eigen::Vector3d(0.1, -0.2, 0.05 - depth);
    const auto contacts = geometry.FindContacts(sphere, sphere_pose, box, box_pose);
    REQUIRE(contacts.size() == 1);
    CHECK(contacts[0].depth == Approx(depth).epsilon(1e-9));
    CHECK((contacts[0].normal - Eigen::Vector3d::UnitZ()).norm() < 1e-9);
    // Midway between the sphere's lowest point (z = -depth) and the box's top (z = 0).
    CHECK((contacts[0].point - Eigen::Vector3d(0.1, -0.2, -0.5 * depth)).norm() < 1e-9);
  }
  Pose above;
  above.position = Eigen::Vector3d(0, 0, 0.0501);
  CHECK(geometry.FindContacts(sphere, above, box, box_pose).empty());
}

TEST_CASE("the compliant law pushes with k depth + c rate and never pulls and caps friction") {
  CompliantContactParameters p;
  p.stiffness = 1e4;
  p.damping = 100;
  p.friction = 0.5;
  p.slip_speed = 1e-3;
  ContactPoint c;
  c.normal = Eigen::Vector3d::UnitZ();
  c.depth = 2e-3;  // k depth = 20 N
  // Closing at 0.05 m/s while slipping at 0.3 m/s along x: f_n = 20 + 100 * 0.05 = 25 N,
  // friction 0.5 * 25 * 0.3 / sqrt(0.09 + 1e-6) against x.
  ContactForce f = CompliantContactForce(c, Eigen::Vector3d(0.3, 0, -0.05), p);
  CHECK(f.normal_force == Approx(25));
  CHECK(f.force.z() == Approx(25));
  CHECK(f.force.x() == Approx(-0.5 * 25 * 0.3 / std::sqrt(0.09 + 1e-6)));
  CHECK(f.force.y() == 0);
  // Separating faster than the spring can hold: 20 - 100 * 0.3 < 0, no adhesion.
  f = CompliantContactForce(c, Eigen::Vector3d(0.3, 0, 0.3), p);
  CHECK(f.normal_force == 0);
  CHECK(f.force.norm() == 0);
  // Far below the slip speed friction is viscous: mu f_n v / v_s.
  f = CompliantContactForce(c, Eigen::Vector3d(1e-7, 0, 0), p);
  CHECK(f.force.x() == Approx(-0.5 * 20 * 1e-7 / 1e-3).epsilon(1e-6));
}

TEST_CASE("a sphere dropped on a plane settles at the penetration m g / k") {
  const double mass = 0.5, radius = 0.05;
  CompliantContactParameters law;
  law.stiffness = 2e4;
  law.damping = 60;  // damping ratio 0.3
  Rig rig = MakeRig(Shape::Sphere(radius), mass, Eigen::Vector3d(0, 0, radius + 0.002),
                    Eigen::Vector3d::Zero(), law);
  SimulatorConfig config;
  config.rtol = 1e-9;
  config.atol = 1e-12;
  Simulator sim(*rig.diagram, nullptr, config);
  sim.AdvanceTo(0.4);
  const Context& body = sim.get_context().GetSubsystemContext(*rig.body);
  const double z = body.get_continuous_state()[2];
  const double penetration = mass * kG / law.stiffness;  // 2.4525e-4 m
  CHECK(radius - z == Approx(penetration).epsilon(1e-6));
  CHECK(std::abs(body.get_continuous_state()[5]) < 1e-7);
}

TEST_CASE("a box sliding on a plane with friction stops at v0^2 / (2 mu g)") {
  const double mass = 1.0, half = 0.05, v0 = 1.0;
  CompliantContactParameters law;
  law.stiffness = 1e5;
  law.damping = 316;  // damping ratio 0.5
  law.friction = 0.4;
  law.slip_speed = 1e-4;
  // Start at the resting penetration so that the normal force is m g from the first instant.
  const double z0 = half - mass * kG / law.stiffness;
  Rig rig = MakeRig(Shape::Box(Eigen::Vector3d(half, half, half)), mass, Eigen::Vector3d(0, 0, z0),
                    Eigen::Vector3d(v0, 0, 0), law);
  SimulatorConfig config;
  config.rtol = 1e-8;
  config.atol = 1e-10;
  Simulator sim(*rig.diagram, nullptr, config);
  const double stop_time = v0 / (law.friction * kG);  // 0.255 s
  sim.AdvanceTo(stop_time + 0.1);
  const Context& body = sim.get_context().GetSubsystemContext(*rig.body);
  const double distance = v0 * v0 / (2 * law.friction * kG);  // 0.12742 m
  // The regularisation lets the box creep on for about v_s * (v_s / (mu g)): nanometres.
  CHECK(body.get_continuous_state()[0] == Approx(distance).epsilon(1e-4));
  CHECK(std::abs(body.get_continuous_state()[3]) < 1e-6);
}

TEST_CASE("the contact wrench is a function of the poses alone: no state between evaluations") {
  CompliantContactParameters law;
  Rig rig = MakeRig(Shape::Box(Eigen::Vector3d(0.05, 0.03, 0.02)), 1.0, Eigen::Vector3d::Zero(),
                    Eigen::Vector3d::Zero(), law);
  auto context = rig.diagram->CreateDefaultContext();
  Context& body = context->GetMutableSubsystemContext(*rig.body);
  const OutputPort& wrench = rig.contact->get_output_port("body_wrench");
  const auto evaluate = [&](double x, double z, double vx) {
    Vector state(6);
    state << x, 0.01, z, vx, 0, -0.1;
    body.SetContinuousState(state);
    return Vector(wrench.Eval(context->GetSubsystemContext(*rig.contact)));
  };
  const Vector first = evaluate(0.1, 0.0199, 0.2);
  const Vector other = evaluate(-0.3, 0.0195, -0.5);
  const Vector again = evaluate(0.1, 0.0199, 0.2);
  CHECK(first.norm() > 0);
  CHECK(other != first);
  CHECK(again == first);  // bit for bit
  // And in a cloned context.
  evaluate(0.1, 0.0199, 0.2);
  auto clone = context->Clone();
  CHECK(Vector(wrench.Eval(clone->GetSubsystemContext(*rig.contact))) == first);
}

TEST_CASE("BulletContactForce refuses bodies it cannot name or shape") {
  ContactBody body;
  body.name = "bad name";
  body.shape = Shape::Sphere(0.1);
  CHECK_THROWS_WITH(BulletContactForce({body}), Catch::Contains("bad name"));
  body.name = "ok";
  body.shape = Shape::Sphere(-1);
  CHECK_THROWS_WITH(BulletContactForce({body}), Catch::Contains("radius"));
  body.shape = Shape::Sphere(0.1);
  body.fixed = true;
  CHECK_THROWS_WITH(BulletContactForce({body}), Catch::Contains("moving"));
  CompliantContactParameters law;
  law.stiffness = 0;
  body.fixed = false;
  CHECK_THROWS_WITH(BulletContactForce({body}, law), Catch::Contains("stiffness"));
}
