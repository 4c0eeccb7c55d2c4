// Paper 004's motion generation (DsMotionGenerator, eq 13-14) against closed forms: with a
// linear stable system f(x) = A x the set point relative to a fixed target follows
// (I + dt A)^k x_0; a target moving at constant velocity u is trailed by the lag
// A^-1 (I + dt A) u; the orientation is the slerp of eq 14a, whose angle is linear in
// w = exp(-kappa d^2) (eq 14b), and turns the shorter way.
#include "blocks/learning/ds_motion_generator.h"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"

using namespace handsim;
using Catch::Contains;

namespace {

// One linear component: f(x) = A x everywhere (the gating weight is 1).
std::shared_ptr<const learning::StableDynamicalSystem> LinearSystem(
    const Eigen::Matrix3d& A, const Eigen::Vector3d& target = Eigen::Vector3d::Zero()) {
  learning::GaussianMixture gating({1.0}, {Eigen::VectorXd::Zero(3)},
                                   {Eigen::MatrixXd::Identity(3, 3)});
  return std::make_shared<const learning::StableDynamicalSystem>(
      gating, std::vector<Eigen::MatrixXd>{A}, Eigen::VectorXd(target));
}

Eigen::Matrix3d ContractingA() {
  Eigen::Matrix3d A;  // symmetric part -diag(2, 3, 4), plus a rotation about z
  A << -2, 0.5, 0, -0.5, -3, 0, 0, 0, -4;
  return A;
}

// x*(t) = x*_0 + u t.
class MovingTarget final : public LeafSystem {
 public:
  MovingTarget(const Eigen::Vector3d& start, const Eigen::Vector3d& velocity)
      : start_(start), velocity_(velocity) {
    DeclareVectorOutputPort("y", 3, &MovingTarget::Calc, DependsOn::NoInputs());
  }

 private:
  void Calc(const Context& c, VectorView y) const { y = start_ + velocity_ * c.get_time(); }
  Eigen::Vector3d start_, velocity_;
};

struct Rig {
  std::unique_ptr<Diagram> diagram;
  const DsMotionGenerator* generator = nullptr;
};

Rig Build(const DsMotionOptions& options, const Eigen::Vector3d& start,
          const Eigen::Vector3d& target, const Eigen::Vector3d& target_velocity) {
  DiagramBuilder b;
  Rig rig;
  rig.generator =
      b.AddNamedSystem<DsMotionGenerator>("motion", LinearSystem(ContractingA()), options);
  auto* glass = b.AddNamedSystem<MovingTarget>("glass", target, target_velocity);
  auto* hand = b.AddNamedSystem<Constant>("hand", Vector(start), "m");
  b.Connect(*glass, "y", *rig.generator, "target");
  b.Connect(*hand, "y", *rig.generator, "position");
  b.ExportOutput(rig.generator->get_output_port("pose_d"), "pose_d");
  rig.diagram = b.Build("motion_rig");
  return rig;
}

}  // namespace

TEST_CASE("eq 13: the set point relative to a fixed target follows (I + dt A)^k x_0") {
  const Eigen::Vector3d start(0.6, 0.2, 0.4), target(0.3, -0.1, 0.5);
  DsMotionOptions o;
  Rig rig = Build(o, start, target, Eigen::Vector3d::Zero());
  SimulatorConfig config;
  config.integrator = "rk4";
  Simulator sim(*rig.diagram, nullptr, config);
  sim.AdvanceTo(0.2 - 1e-9);  // the updates at 0, 2, ..., 198 ms: 100 of them
  const Eigen::Matrix3d step = Eigen::Matrix3d::Identity() + o.period * ContractingA();
  Eigen::Vector3d relative = start - target;
  for (int k = 0; k < 100; ++k) relative = step * relative;
  const Vector pose = rig.diagram->get_output_port("pose_d").Eval(sim.get_context());
  CHECK((pose.head<3>() - (target + relative)).norm() < 1e-14);
  // It converges: 0.2 s at rates 2-4 /s shrink the offset to about exp(-0.4) of its start.
  CHECK(relative.norm() < 0.7 * (start - target).norm());
}

TEST_CASE("eq 13: a target moving at u is trailed by the lag A^-1 u") {
  // With s_k the set point the update at t_k gives and e_k = s_k - x*(t_k):
  // e_k = (I + dt A)(e_k-1 - u dt), which settles at e = A^-1 (I + dt A) u = A^-1 u + dt u.
  const Eigen::Vector3d u(0.1, -0.05, 0.02);
  DsMotionOptions o;
  Rig rig = Build(o, Eigen::Vector3d(0.5, 0, 0.3), Eigen::Vector3d(0.2, 0.1, 0.3), u);
  SimulatorConfig config;
  config.integrator = "rk4";
  Simulator sim(*rig.diagram, nullptr, config);
  sim.AdvanceTo(10.0 - 1e-9);  // the last update, at 9.998 s, saw the target there
  const Vector pose = rig.diagram->get_output_port("pose_d").Eval(sim.get_context());
  const Eigen::Vector3d target_then = Eigen::Vector3d(0.2, 0.1, 0.3) + u * 9.998;
  const Eigen::Vector3d lag = ContractingA().inverse() * u + o.period * u;
  CHECK((pose.head<3>() - target_then - lag).norm() < 1e-9);
  CHECK(lag.norm() > 0.01);  // centimetres: a visible lag, not a rounding error
}

TEST_CASE("eq 14: the orientation is the slerp by w = exp(-kappa d^2), the shorter way") {
  // r^a = identity, r^b = 90 degrees about x: the set point is a turn of 90 w degrees about x.
  DsMotionOptions o;
  o.pour = Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d target(0.3, -0.1, 0.5);
  for (const double d : {0.0, 0.02, 0.034, 0.05, 0.2}) {
    for (const double sign : {1.0, -1.0}) {  // -r^b is the same orientation
      INFO("distance " << d << " m, r^b sign " << sign);
      DsMotionOptions oo = o;
      oo.pour.coeffs() *= sign;
      Rig rig = Build(oo, target + Eigen::Vector3d(0, d, 0), target, Eigen::Vector3d::Zero());
      auto context = rig.diagram->CreateDefaultContext();
      const Vector pose = rig.diagram->get_output_port("pose_d").Eval(*context);
      const double w = std::exp(-600 * d * d);
      const Eigen::Matrix3d expected =
          Eigen::AngleAxisd(w * std::numbers::pi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
      CHECK((Eigen::Map<const Eigen::Matrix3d>(pose.data() + 3) - expected).norm() < 1e-12);
    }
  }
}

TEST_CASE("kappa read per cm^2 turns the bottle near the glass only") {
  // The paper's kappa = 0.06 in m^-2 would give w > 0.98 anywhere within 0.5 m: the bottle would
  // pour from the start. Per cm^2 (600 m^-2, the default), it pours within about 1.3 cm
  // (w > 0.9) and is upright (w < 0.01) beyond 8.8 cm.
  DsMotionOptions o;
  const Eigen::Vector3d target(0.3, -0.1, 0.5);
  auto weight = [&](double d) {
    Rig rig = Build(o, target + Eigen::Vector3d(d, 0, 0), target, Eigen::Vector3d::Zero());
    auto context = rig.diagram->CreateDefaultContext();
    const auto& generator = *rig.generator;
    return generator.get_output_port("w").Eval(context->GetSubsystemContext(generator))[0];
  };
  CHECK(weight(0.013) > 0.9);
  CHECK(weight(0.088) < 0.01);
  CHECK(weight(0.0) == Approx(1.0));
}

TEST_CASE("the motion generator refuses what eq 13-14 cannot use") {
  CHECK_THROWS_WITH(DsMotionGenerator(LinearSystem(ContractingA(), Eigen::Vector3d(0, 0, 0.1))),
                    Contains("target must be the origin"));
  DsMotionOptions o;
  o.pour.coeffs() *= 2;
  CHECK_THROWS_WITH(DsMotionGenerator(LinearSystem(ContractingA()), o),
                    Contains("pour must be a unit quaternion"));
  o = DsMotionOptions{};
  o.period = 0;
  CHECK_THROWS_WITH(DsMotionGenerator(LinearSystem(ContractingA()), o), Contains("period"));
}
