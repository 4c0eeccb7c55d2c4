// Paper 004's controllers with stiffness-derived damping, against hand computations:
// CartesianImpedanceController (kEigenbasis, eq 2-4) at a chosen pose whose K_P has known
// eigenvectors (a 30 degree turn about z) so that D_P = Q (nu Lambda^1/2) Q^T is written out by
// hand, with K_R about the end-effector's axes; JointPdController (kFromStiffness, eq 5-6) with
// D = nu K^1/2 per joint; both refuse stiffness inputs outside what eq 3-6 allow. In a loop with a
// 1 kg point mass, eq 4 damping gives critical damping along each eigenvector of K_P, against
// the closed form a (1 + w t) exp(-w t).
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "blocks/control/cartesian_impedance_controller.h"
#include "blocks/control/joint_pd_controller.h"
#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"

using namespace handsim;
using Catch::Contains;

namespace {

// K_P = Q diag(100, 400, 900) Q^T with Q's columns (c, s, 0), (-s, c, 0), (0, 0, 1), c = cos 30
// deg, s = sin 30 deg, multiplied out by hand: K_P = [[100 c^2 + 400 s^2, (100 - 400) c s, 0],
// [(100 - 400) c s, 100 s^2 + 400 c^2, 0], [0, 0, 900]]. With nu = 2, D_P has eigenvalues
// 2 sqrt(100, 400, 900) = (20, 40, 60) along the same Q.
constexpr double kC = 0.86602540378443865;  // cos 30 deg
constexpr double kS = 0.5;                  // sin 30 deg

Eigen::Matrix3d HandK() {
  Eigen::Matrix3d k;
  k << 100 * kC * kC + 400 * kS * kS, -300 * kC * kS, 0,  //
      -300 * kC * kS, 100 * kS * kS + 400 * kC * kC, 0,   //
      0, 0, 900;
  return k;
}

Eigen::Matrix3d HandD(double scale) {  // scale = nu / 2
  Eigen::Matrix3d d;
  d << 20 * kC * kC + 40 * kS * kS, -20 * kC * kS, 0,  //
      -20 * kC * kS, 20 * kS * kS + 40 * kC * kC, 0,   //
      0, 0, 60;
  return scale * d;
}

// A 1 kg point mass moved by three prismatic joints along base x, y, z (J = [I; 0], R = I), as
// a frame output laid out like RigidBodyTreePlant's: m q'' = tau.
class CartesianPointMass final : public LeafSystem {
 public:
  explicit CartesianPointMass(const Eigen::Vector3d& q0) {
    Vector x0 = Vector::Zero(6);
    x0.head<3>() = q0;
    DeclareContinuousState(x0);
    DeclareVectorInputPort("torque", 3);
    DeclareVectorOutputPort("frame", 18 + 18, &CartesianPointMass::CalcFrame,
                            DependsOn::NoInputs());
  }

 private:
  void DoCalcTimeDerivatives(const Context& context, VectorView xdot) const override {
    const ConstVectorView x = context.get_continuous_state();
    xdot.head<3>() = x.tail<3>();
    xdot.tail<3>() = EvalVectorInput(context, InputPortIndex{0});  // m = 1 kg
  }
  void CalcFrame(const Context& context, VectorView frame) const {
    const ConstVectorView x = context.get_continuous_state();
    frame.setZero();
    frame.head<3>() = x.head<3>();
    frame[3] = frame[7] = frame[11] = 1;  // R = I
    frame.segment<3>(12) = x.tail<3>();
    for (int j = 0; j < 3; ++j) frame[18 + 6 * j + j] = 1;
  }
};

// Six joints whose Jacobian is the identity: the torques are the wrench plus the feedforward.
struct CartesianRig {
  CartesianImpedanceController controller{6, 0.0, CartesianGains::kEigenbasis};
  std::unique_ptr<Context> context = controller.CreateDefaultContext();
  Eigen::Vector3d p{0.5, 0.1, 0.3}, dp{0.01, -0.02, 0.005}, v{0.1, 0.2, -0.05}, w{0, 0, 0.3};
  Eigen::Matrix3d R, R_d;
  Eigen::Matrix3d K_P = HandK();
  Eigen::Vector3d k_R{4, 9, 16};
  Vector feedforward = Vector::LinSpaced(6, 0.1, 0.6);
  double angle = 0.01;  // R_d = R Rx(angle): a turn about the end-effector's own x axis

  CartesianRig() {
    R << 0, -1, 0, 1, 0, 0, 0, 0, 1;  // end-effector x along base y, y along -x
    Eigen::Matrix3d rx;
    rx << 1, 0, 0, 0, std::cos(angle), -std::sin(angle), 0, std::sin(angle), std::cos(angle);
    R_d = R * rx;
  }
  Vector Torque() {
    Vector frame = Vector::Zero(18 + 36);
    frame.head<3>() = p;
    frame.segment<9>(3) = Eigen::Map<const Vector>(R.data(), 9);
    frame.segment<3>(12) = v;
    frame.segment<3>(15) = w;
    for (int j = 0; j < 6; ++j) frame[18 + 6 * j + j] = 1;
    Vector pose_d(12);
    pose_d.head<3>() = p + dp;
    pose_d.tail<9>() = Eigen::Map<const Vector>(R_d.data(), 9);
    Vector k(12);
    k.head<9>() = Eigen::Map<const Vector>(K_P.data(), 9);
    k.tail<3>() = k_R;
    context->FixInputPort(0, frame);
    context->FixInputPort(1, pose_d);
    context->FixInputPort(2, k);
    context->FixInputPort(3, feedforward);
    return controller.get_output_port("torque").Eval(*context);
  }
};

}  // namespace

TEST_CASE("eq 2-4 impedance: F = K_P dx - Q (nu Lambda^1/2) Q^T v and K_R about the tool axes") {
  CartesianRig rig;
  SECTION("nu = 2 (paper 004)") {
    const Vector tau = rig.Torque();
    const Eigen::Vector3d force = HandK() * rig.dp - HandD(1.0) * rig.v;
    // e_R = R (2 sin(a / 2), 0, 0): the moment about the tool's x axis (base y) is k_R,x times
    // that; D_R = 2 sqrt(k_R) = (4, 6, 8): w = 0.3 about base z = tool z gives -8 * 0.3.
    const Eigen::Vector3d moment(0, 4 * 2 * std::sin(rig.angle / 2), -8 * 0.3);
    for (int i = 0; i < 3; ++i) {
      CHECK(tau[i] == Approx(force[i] + rig.feedforward[i]).margin(1e-12));
      CHECK(tau[3 + i] == Approx(moment[i] + rig.feedforward[3 + i]).margin(1e-12));
    }
    // Element-wise damping nu sqrt(K_P,ii) would differ: 2 sqrt(175) = 26.46 vs D_P,xx = 25.
    CHECK(HandD(1.0)(0, 0) == Approx(25.0));
  }
  SECTION("the parameter nu scales the damping only") {
    rig.context->SetNumericParameter(rig.controller.GetParameterIndex("nu"), 3.0);
    const Vector tau = rig.Torque();
    const Eigen::Vector3d force = HandK() * rig.dp - HandD(1.5) * rig.v;
    for (int i = 0; i < 3; ++i)
      CHECK(tau[i] == Approx(force[i] + rig.feedforward[i]).margin(1e-12));
    CHECK(tau[5] == Approx(-12 * 0.3 + rig.feedforward[5]).margin(1e-12));  // 3 sqrt(16) = 12
  }
  SECTION("a non-symmetric or indefinite K_P and a negative k_R are refused, naming the input") {
    rig.K_P(0, 1) += 1.0;
    CHECK_THROWS_WITH(rig.Torque(), Contains("'stiffness'") && Contains("symmetric"));
    rig.K_P = HandK();
    rig.K_P(2, 2) = -5;
    CHECK_THROWS_WITH(rig.Torque(), Contains("negative eigenvalue"));
    rig.K_P = HandK();
    rig.k_R[1] = -1;
    CHECK_THROWS_WITH(rig.Torque(), Contains("k_R[1]"));
  }
}

TEST_CASE("the orientation error is the quaternion's: 2 sin(theta / 2) the shorter way round") {
  // kDiagonal with K_R = (2, 3, 5) N*m/rad, no damping, J = I: the moment is K_R e_R. The set
  // point is the frame turned by theta about a unit axis a (base axes): e_R = 2 sin(theta / 2) a
  // for |theta| <= 180 degrees; past 180 degrees the shorter turn is the other way round.
  CartesianImpedanceController controller(6, 0.0);
  auto context = controller.CreateDefaultContext();
  const Eigen::Vector3d a = Eigen::Vector3d(1, 2, 2) / 3;
  const Eigen::Vector3d k_R(2, 3, 5);
  Eigen::Matrix3d R;  // the frame's orientation: 40 degrees about base z
  R = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ());
  auto moment = [&](double theta) {
    const Eigen::Matrix3d R_d = Eigen::AngleAxisd(theta, a).toRotationMatrix() * R;
    Vector frame = Vector::Zero(18 + 36);
    frame.segment<9>(3) = Eigen::Map<const Vector>(R.data(), 9);
    for (int j = 0; j < 6; ++j) frame[18 + 6 * j + j] = 1;
    Vector pose_d = Vector::Zero(12), k(6), d = Vector::Zero(6);
    pose_d.tail<9>() = Eigen::Map<const Vector>(R_d.data(), 9);
    k << 0, 0, 0, k_R;
    context->FixInputPort(0, frame);
    context->FixInputPort(1, pose_d);
    context->FixInputPort(2, k);
    context->FixInputPort(3, d);
    context->FixInputPort(4, Vector::Zero(6));
    return Eigen::Vector3d(controller.get_output_port("torque").Eval(*context).tail<3>());
  };
  for (const double degrees : {0.5, 30.0, 90.0, 170.0, 179.0}) {
    INFO("theta = " << degrees << " degrees");
    const double theta = degrees * std::numbers::pi / 180;
    const Eigen::Vector3d expected = k_R.cwiseProduct(2 * std::sin(theta / 2) * a);
    CHECK((moment(theta) - expected).norm() < 1e-12);
    CHECK((moment(-theta) + expected).norm() < 1e-12);
  }
  // 190 degrees one way is 170 degrees the other.
  const double t190 = 190 * std::numbers::pi / 180, t170 = 170 * std::numbers::pi / 180;
  CHECK((moment(t190) - moment(-t170)).norm() < 1e-12);
  // Small errors: theta * axis to third order (theta - 2 sin(theta / 2) <= theta^3 / 24).
  const double small = 1e-3;
  CHECK((moment(small) - small * k_R.cwiseProduct(a)).norm() <=
        1.001 * std::pow(small, 3) / 24 * k_R.cwiseProduct(a).norm());
}

TEST_CASE("the eigenbasis controller has no damping input and the diagonal one keeps its ports") {
  const CartesianImpedanceController eigen(7, 1e-3, CartesianGains::kEigenbasis);
  CHECK_FALSE(eigen.has_input_port("damping"));
  CHECK(eigen.get_input_port("stiffness").size() == 12);
  const CartesianImpedanceController diagonal(7, 1e-3);
  CHECK(diagonal.has_input_port("damping"));
  CHECK(diagonal.get_input_port("stiffness").size() == 6);
  CHECK(diagonal.num_parameters() == 0);
}

TEST_CASE("eq 5-6 joint PD: tau = K dq + nu K^1/2 dqd + tau_F per joint") {
  JointPdController pd(2, JointDamping::kFromStiffness);
  CHECK_FALSE(pd.has_input_port("kd"));
  auto context = pd.CreateDefaultContext();
  Vector q(2), qd(2), q_d(2), qd_d(2), kp(2), ff(2);
  q << 0.2, -0.1;
  q_d << 0.3, -0.15;  // dq = (0.1, -0.05)
  qd << 0.5, -1.0;
  qd_d << 1.0, 0.0;  // dqd = (0.5, 1.0)
  kp << 400, 900;    // nu = 2: kd = (40, 60)
  ff << 0.7, -0.3;
  for (int i : {0, 1, 2, 3, 4, 5}) {
    const Vector* values[] = {&q, &qd, &q_d, &qd_d, &kp, &ff};
    context->FixInputPort(i, *values[i]);
  }
  Vector tau = pd.get_output_port("torque").Eval(*context);
  CHECK(tau[0] == Approx(400 * 0.1 + 40 * 0.5 + 0.7));
  CHECK(tau[1] == Approx(900 * -0.05 + 60 * 1.0 - 0.3));
  context->SetNumericParameter(pd.GetParameterIndex("nu"), Vector::Constant(2, 1.0));  // (20, 30)
  tau = pd.get_output_port("torque").Eval(*context);
  CHECK(tau[0] == Approx(400 * 0.1 + 20 * 0.5 + 0.7));
  CHECK(tau[1] == Approx(900 * -0.05 + 30 * 1.0 - 0.3));
  Vector nu(2);
  nu << 0.5, 3.0;  // per joint: kd = (10, 90)
  context->SetNumericParameter(pd.GetParameterIndex("nu"), nu);
  tau = pd.get_output_port("torque").Eval(*context);
  CHECK(tau[0] == Approx(400 * 0.1 + 10 * 0.5 + 0.7));
  CHECK(tau[1] == Approx(900 * -0.05 + 90 * 1.0 - 0.3));
  kp[1] = -1;
  context->FixInputPort(4, kp);
  CHECK_THROWS_WITH(pd.get_output_port("torque").Eval(*context), Contains("'kp'"));
}

TEST_CASE("eq 4 damping makes a 1 kg mass critically damped along each eigenvector of K_P") {
  // With nu = 2 and m = 1 kg, D_P = Q (2 Lambda^1/2) Q^T decouples the motion along K_P's
  // eigenvectors q_i, each critically damped: its coordinate a_i (1 + w_i t) exp(-w_i t),
  // w_i = sqrt(lambda_i) (eigenvalues 100, 400, 900 N/m: w = 10, 20, 30 rad/s).
  const Eigen::Vector3d a(0.02, -0.01, 0.015);  // start offset in eigen coordinates [m]
  Eigen::Matrix3d Q;
  Q << kC, -kS, 0, kS, kC, 0, 0, 0, 1;
  DiagramBuilder b;
  auto* mass = b.AddNamedSystem<CartesianPointMass>("mass", Q * a);
  auto* controller = b.AddNamedSystem<CartesianImpedanceController>("impedance", 3, 0.0,
                                                                    CartesianGains::kEigenbasis);
  Vector pose_d = Vector::Zero(12);
  pose_d.segment<9>(3) << 1, 0, 0, 0, 1, 0, 0, 0, 1;
  Vector k(12);
  const Eigen::Matrix3d K = HandK();
  k.head<9>() = Eigen::Map<const Vector>(K.data(), 9);
  k.tail<3>() << 1, 1, 1;
  auto* target = b.AddNamedSystem<Constant>("pose_d", pose_d, "m");
  auto* stiffness = b.AddNamedSystem<Constant>("stiffness", k, "N/m");
  auto* zero = b.AddNamedSystem<Constant>("no_feedforward", Vector::Zero(3), "N*m");
  b.Connect(*mass, "frame", *controller, "frame");
  b.Connect(*target, "y", *controller, "pose_d");
  b.Connect(*stiffness, "y", *controller, "stiffness");
  b.Connect(*zero, "y", *controller, "feedforward");
  b.Connect(*controller, "torque", *mass, "torque");
  b.ExportOutput(mass->get_output_port("frame"), "frame");
  auto diagram = b.Build("critically_damped");
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator sim(*diagram, nullptr, config);
  const Eigen::Vector3d w(10, 20, 30);
  for (const double t : {0.05, 0.1, 0.2, 0.4}) {
    sim.AdvanceTo(t);
    const Vector frame = diagram->get_output_port("frame").Eval(sim.get_context());
    const Eigen::Vector3d along = Q.transpose() * Eigen::Vector3d(frame.head<3>());
    for (int i = 0; i < 3; ++i) {
      const double expected = a[i] * (1 + w[i] * t) * std::exp(-w[i] * t);
      INFO("t = " << t << " s, eigenvector " << i);
      CHECK(along[i] == Approx(expected).margin(1e-8));
    }
  }
}
