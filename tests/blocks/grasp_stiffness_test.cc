// Paper 000's compliant grasping model (eq 1-16) against independent truths: Euler-Bernoulli
// beam theory for a link (eq 6), the same physical load giving the same physical displacement in
// two frames (eq 7), a two-finger pinch computed by hand (eq 5, 8-11), statics and symmetry for
// the contact loads (eq 13), virtual work through finite-difference kinematics for the joint
// torques (eq 14), and the inverse model recovering the joint stiffness that made a grasp
// stiffness.
#include "blocks/stiffness/grasp_stiffness.h"
#include "plants/assembly/three_finger_bolt_grasp.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

using namespace handsim::stiffness;
using handsim::assembly::BoltGraspDimensions;
using handsim::assembly::ThreeFingerBoltGrasp;
using Catch::Contains;

namespace {

constexpr double kPi = std::numbers::pi;

bool IsSymmetric(const Eigen::MatrixXd& M, double tolerance = 1e-12) {
  return (M - M.transpose()).norm() <= tolerance * M.norm();
}

double MinEigenvalue(const Eigen::MatrixXd& M) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().minCoeff();
}

double MaxEigenvalue(const Eigen::MatrixXd& M) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().maxCoeff();
}

bool IsPositiveDefinite(const Eigen::MatrixXd& M) {
  return IsSymmetric(M) && MinEigenvalue(M) > 1e-12 * MaxEigenvalue(M);
}

Vector6d Wrench(double fx, double fy, double fz, double mx, double my, double mz) {
  Vector6d w;
  w << fx, fy, fz, mx, my, mz;
  return w;
}

Eigen::VectorXd SomeJointStiffness() {
  Eigen::VectorXd k(9);
  k << 0.3, 2.0, 7.0, 1.1, 0.6, 4.0, 9.0, 0.2, 1.5;  // N m/rad
  return k;
}

// A solid aluminium rod: the section used by the beam tests (d = 5 mm, l = 50 mm).
LinkSection Rod() { return SolidCircularSection(0.05, 0.005, 70e9, 26e9); }

// ThreeFingerBoltGrasp's finger `i`, rebuilt from its documented geometry: the positions (in C)
// of the joints' roots and of the contact point, the joint axes, and the fingertip frame.
struct DocumentedFinger {
  Eigen::Vector3d root[3], axis[3], tip;
  Eigen::Matrix3d fingertip_rotation;  // D's axes in C
};

DocumentedFinger DocumentedBoltFinger(int i) {
  const double psi = (90 + 120 * i) * kPi / 180;
  const Eigen::Vector3d e_r(std::cos(psi), std::sin(psi), 0), e_t(-std::sin(psi), std::cos(psi), 0);
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  DocumentedFinger f;
  f.tip = 0.010 * e_r;
  // l3 horizontal inwards, l2 inclined 30 deg outwards from +z, l1 along +z.
  f.root[2] = f.tip + 0.025 * e_r;
  f.root[1] = f.root[2] - 0.030 * (std::cos(kPi / 6) * z + std::sin(kPi / 6) * e_r);
  f.root[0] = f.root[1] - 0.045 * z;
  f.axis[0] = -e_r;
  f.axis[1] = f.axis[2] = e_t;
  f.fingertip_rotation.col(1) = z;
  f.fingertip_rotation.col(2) = -e_r;
  f.fingertip_rotation.col(0) = z.cross(-e_r);
  return f;
}

// Forward kinematics by finite rotations (product of exponentials): the contact point in C after
// joint displacements dtheta from the grasp configuration.
Eigen::Vector3d TipPosition(const DocumentedFinger& f, const Eigen::Vector3d& dtheta) {
  Eigen::Vector3d p = f.tip;
  for (int k = 2; k >= 0; --k)
    p = f.root[k] + Eigen::AngleAxisd(dtheta[k], f.axis[k]) * (p - f.root[k]);
  return p;
}

}  // namespace

TEST_CASE("joint stiffness and compliance matrices are the diagonal ones of eq 2-4") {
  const Eigen::VectorXd k = SomeJointStiffness();
  const Eigen::MatrixXd K = JointStiffnessMatrix(k);
  const Eigen::MatrixXd C = JointComplianceMatrix(k);
  CHECK(K.rows() == 9);
  CHECK(K(4, 4) == 0.6);
  CHECK(K(4, 5) == 0.0);
  CHECK((K * C - Eigen::MatrixXd::Identity(9, 9)).norm() < 1e-14);
  // Eq 3: one diagonal block per finger.
  const Eigen::MatrixXd hand = HandJointStiffnessMatrix({k.head(3), k.segment(3, 3), k.tail(3)});
  CHECK((hand - K).norm() == 0.0);
  // Eq 1 read backwards: a torque of 2 N m on the fifth joint (0.6 N m/rad) deflects it by
  // 2 / 0.6 rad: dtheta = C_theta Gamma.
  Eigen::VectorXd torque = Eigen::VectorXd::Zero(9);
  torque[4] = 2.0;
  CHECK((C * torque)[4] == Approx(2.0 / 0.6));
}

TEST_CASE("a solid circular section has the textbook area and moments") {
  const LinkSection s = SolidCircularSection(0.03, 0.008, 70e9, 26e9);
  // d = 8 mm: A = pi 0.008^2 / 4, I = pi 0.008^4 / 64, I_p = 2 I.
  CHECK(s.A == Approx(5.026548e-5).epsilon(1e-6));
  CHECK(s.I_y == Approx(2.010619e-10).epsilon(1e-6));
  CHECK(s.I_z == s.I_y);
  CHECK(s.I_p == Approx(4.021239e-10).epsilon(1e-6));
  CHECK(s.length == 0.03);
}

TEST_CASE("a cantilever link's compliance gives the Euler-Bernoulli tip deflections and slopes") {
  const LinkSection s = Rod();
  const double l = s.length, EI = s.E * s.I_z;
  const Matrix6d C = CantileverCompliance(s);
  CHECK(IsPositiveDefinite(C));
  // Closed-form deflection curves of a cantilever (root at x = 0) under loads at x = l:
  //   tip force P along y:  y(x) = P x^2 (3 l - x) / (6 EI)  -> y(l) = P l^3/(3EI),
  //                         y'(l) = P l^2/(2EI), the tip turning about +z by y'(l);
  //   tip moment M about z: y(x) = M x^2 / (2 EI)            -> y(l) = M l^2/(2EI), y'(l) = M l/EI.
  const double P = 3.0, M = 0.2;
  const auto y = [&](double x) { return P * x * x * (3 * l - x) / (6 * EI); };
  const auto y_slope = [&](double x) { return P * x * (2 * l - x) / (2 * EI); };
  Vector6d t = C * Wrench(0, P, 0, 0, 0, 0);
  CHECK(t[1] == Approx(y(l)).epsilon(1e-12));
  CHECK(t[5] == Approx(y_slope(l)).epsilon(1e-12));
  CHECK(t[0] == 0.0);
  CHECK(t[2] == 0.0);
  CHECK(t[4] == 0.0);
  t = C * Wrench(0, 0, 0, 0, 0, M);
  CHECK(t[1] == Approx(M * l * l / (2 * EI)).epsilon(1e-12));
  CHECK(t[5] == Approx(M * l / EI).epsilon(1e-12));
  // The x-z plane: z(x) has the same shape, but a slope z' > 0 turns the tip's x axis towards +z,
  // which is a rotation about -y: R_y(a) x = (cos a, 0, -sin a).
  t = C * Wrench(0, 0, P, 0, 0, 0);
  CHECK(t[2] == Approx(y(l)).epsilon(1e-12));
  CHECK(t[4] == Approx(-y_slope(l)).epsilon(1e-12));
  // A moment about +y turns the tip about +y by M l/EI and so moves it towards -z by M l^2/(2EI).
  t = C * Wrench(0, 0, 0, 0, M, 0);
  CHECK(t[4] == Approx(M * l / EI).epsilon(1e-12));
  CHECK(t[2] == Approx(-M * l * l / (2 * EI)).epsilon(1e-12));
  // Axial: P l/(EA); torsion: T l/(G I_p).
  t = C * Wrench(P, 0, 0, M, 0, 0);
  CHECK(t[0] == Approx(P * l / (s.E * s.A)).epsilon(1e-12));
  CHECK(t[3] == Approx(M * l / (s.G * s.I_p)).epsilon(1e-12));

  // Castigliano on the bending energy U = int_0^l (P (l - x) + M)^2 / (2 EI) dx, by Simpson's
  // rule: dU/dP is the tip deflection, dU/dM the tip rotation, for a combined load.
  const int n = 200;
  double dU_dP = 0, dU_dM = 0;
  for (int i = 0; i <= n; ++i) {
    const double x = l * i / n, w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    const double moment = P * (l - x) + M;
    dU_dP += w * moment * (l - x) / EI;
    dU_dM += w * moment / EI;
  }
  dU_dP *= l / (3 * n);
  dU_dM *= l / (3 * n);
  t = C * Wrench(0, P, 0, 0, 0, M);
  CHECK(t[1] == Approx(dU_dP).epsilon(1e-9));
  CHECK(t[5] == Approx(dU_dM).epsilon(1e-9));
}

TEST_CASE("a compliance moved to another frame gives the same physical displacement") {
  const LinkSection s = Rod();
  const double l = s.length, EI = s.E * s.I_z, P = 2.0;
  const Matrix6d C_tip = CantileverCompliance(s);

  SECTION("a frame at the root, parallel to the link frame") {
    FramePose tip_in_root;
    tip_in_root.position = Eigen::Vector3d(l, 0, 0);
    const Matrix6d C_root = TransformCompliance(C_tip, tip_in_root);
    CHECK(IsPositiveDefinite(C_root));
    // The force P along y at the tip, about the root: force (0, P, 0), moment r x f = (0, 0, l P).
    const Vector6d t = C_root * Wrench(0, P, 0, 0, 0, l * P);
    // The twist is that of the root point of the rigidly moved tip: the tip point moves by
    // t_trans + t_rot x (l, 0, 0).
    const Eigen::Vector3d tip_motion = t.head<3>() + t.tail<3>().cross(Eigen::Vector3d(l, 0, 0));
    CHECK(tip_motion.x() == Approx(0).margin(1e-15));
    CHECK(tip_motion.y() == Approx(P * l * l * l / (3 * EI)).epsilon(1e-12));
    CHECK(tip_motion.z() == Approx(0).margin(1e-15));
    CHECK(t[5] == Approx(P * l * l / (2 * EI)).epsilon(1e-12));
    // By hand: the root point's share is P l^3/(3EI) - l * P l^2/(2EI) = -P l^3/(6EI).
    CHECK(t[1] == Approx(-P * l * l * l / (6 * EI)).epsilon(1e-12));
  }

  SECTION("a frame at the tip, turned by 90 degrees about z") {
    // D's x is the link's y, D's y is the link's -x: the link's axes in D are (0,-1,0), (1,0,0),
    // (0,0,1).
    FramePose link_in_d;
    link_in_d.rotation << 0, 1, 0, -1, 0, 0, 0, 0, 1;
    const Matrix6d C_d = TransformCompliance(C_tip, link_in_d);
    // A force along D's x pushes across the link (its y): deflection P l^3/(3EI) along D's x and
    // a turn about z.
    Vector6d t = C_d * Wrench(P, 0, 0, 0, 0, 0);
    CHECK(t[0] == Approx(P * l * l * l / (3 * EI)).epsilon(1e-12));
    CHECK(t[5] == Approx(P * l * l / (2 * EI)).epsilon(1e-12));
    // A force along D's y pulls the link backwards (its -x): it shortens by P l/(EA).
    t = C_d * Wrench(0, P, 0, 0, 0, 0);
    CHECK(t[1] == Approx(P * l / (s.E * s.A)).epsilon(1e-12));
    CHECK(t.tail<3>().norm() == Approx(0).margin(1e-15));
  }

  SECTION("stiffness and compliance change frame consistently") {
    FramePose pose;
    pose.rotation =
        Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    pose.position = Eigen::Vector3d(0.01, -0.02, 0.03);
    const Matrix6d K_d = TransformStiffness(Matrix6d(C_tip.inverse()), pose);
    const Matrix6d C_d = TransformCompliance(C_tip, pose);
    CHECK((K_d * C_d - Matrix6d::Identity()).norm() < 1e-9);
    // Back and forth is the identity.
    const Matrix6d back = TransformCompliance(C_d, InversePose(pose));
    CHECK((back - C_tip).norm() < 1e-12 * C_tip.norm());
  }
}

TEST_CASE("two single-joint fingers pinching an object: the grasp stiffness computed by hand") {
  // Object frame C at the middle. Finger A: joint (axis z) at (-w - L, 0, 0), one link of length
  // L along +x to its fingertip at (-w, 0, 0); finger B mirrored: joint at (w + L, 0, 0), link
  // along -x to (w, 0, 0). Fingertip frames parallel to C; point contacts with friction.
  const double L = 0.05, w = 0.01, kA = 2.0, kB = 4.0;
  const LinkSection rod = Rod();  // d = 5 mm aluminium, l = L
  HandStiffnessModel hand;
  for (int side : {-1, +1}) {
    FingerStiffnessModel f;
    f.jacobian = Matrix6Xd::Zero(6, 1);
    // v = z x (tip - joint) = z x (-side L, 0, 0) = (0, -side L, 0); omega = z.
    f.jacobian(1, 0) = -side * L;
    f.jacobian(5, 0) = 1;
    FingerLink link;
    link.section = rod;
    if (side > 0) link.pose_in_fingertip.rotation = Eigen::Vector3d(-1, -1, 1).asDiagonal();
    f.links = {link};
    f.fingertip_in_object.position = Eigen::Vector3d(side * w, 0, 0);
    hand.fingers.push_back(f);
  }
  const Eigen::Vector2d k(kA, kB);

  // By hand. Each contact's translational compliance is diagonal: along the link L/(EA), across
  // it in the plane L^2/k (servo, eq 5) + L^3/(3EI) (bending, eq 6), out of the plane L^3/(3EI).
  const double EI = rod.E * rod.I_z;
  const double axial = rod.E * rod.A / L;                 // 2.749e7 N/m
  const double out_of_plane = 3 * EI / (L * L * L);       // 5.154e4 N/m
  const double tA = 1 / (L * L / kA + 1 / out_of_plane);  // 787.8 N/m
  const double tB = 1 / (L * L / kB + 1 / out_of_plane);  // 1551.8 N/m
  CHECK(axial == Approx(2.7489e7).epsilon(1e-4));
  CHECK(out_of_plane == Approx(51542).epsilon(1e-4));
  CHECK(tA == Approx(787.8).epsilon(1e-4));
  CHECK(tB == Approx(1551.8).epsilon(1e-4));

  const Eigen::MatrixXd K_P = ContactStiffness(hand, k);
  REQUIRE(K_P.rows() == 6);
  CHECK(K_P(0, 0) == Approx(axial).epsilon(1e-9));
  CHECK(K_P(1, 1) == Approx(tA).epsilon(1e-9));
  CHECK(K_P(2, 2) == Approx(out_of_plane).epsilon(1e-9));
  CHECK(K_P(4, 4) == Approx(tB).epsilon(1e-9));
  CHECK(std::abs(K_P(0, 1)) < 1e-9 * axial);

  // The object's rotation theta moves the contact at (x_i, 0, 0) by theta x (x_i, 0, 0) =
  // (0, x_i theta_z, -x_i theta_y). So, with x_A = -w, x_B = +w:
  Matrix6d expected = Matrix6d::Zero();
  expected(0, 0) = 2 * axial;
  expected(1, 1) = tA + tB;
  expected(2, 2) = 2 * out_of_plane;
  expected(4, 4) = 2 * w * w * out_of_plane;
  expected(5, 5) = w * w * (tA + tB);
  expected(1, 5) = expected(5, 1) = w * (tB - tA);
  // K_zy: -x_A n + (-x_B) n = 0; K_(rx, rx) = 0: nothing resists turning about the line AB.
  const Matrix6d K_C = GraspStiffness(hand, k);
  CHECK((K_C - expected).norm() < 1e-9 * expected.norm());
  CHECK(K_C(3, 3) == Approx(0).margin(1e-9));

  // Eq 5 by hand: one joint gives C_a = j j^T / k.
  const Matrix6d C_a = ServoCompliance(hand.fingers[0].jacobian, Eigen::VectorXd::Constant(1, kA));
  CHECK(C_a(1, 1) == Approx(L * L / kA));
  CHECK(C_a(1, 5) == Approx(L / kA));
  CHECK(C_a(5, 5) == Approx(1 / kA));
  CHECK(MinEigenvalue(C_a) == Approx(0).margin(1e-12));  // rank 1: singular on its own

  // Eq 14 by hand: a load f_y on finger A's tip loads its joint by L f_y (lever L about z).
  Eigen::VectorXd load = Eigen::VectorXd::Zero(6);
  load[1] = 3.0;
  const Eigen::VectorXd torque = JointTorqueVariation(hand, load);
  CHECK(torque[0] == Approx(L * 3.0));
  CHECK(torque[1] == Approx(0).margin(1e-15));

  // Two point contacts cannot hold the object (rank 5): eq 12-13 and the inverse model refuse.
  CHECK_THROWS_WITH(ObjectDisplacement(K_C, Wrench(0, 1, 0, 0, 0, 0)), Contains("singular"));
  CHECK_THROWS_WITH(SolveJointStiffness(hand, Matrix6d::Identity()),
                    Contains("singular configuration") && Contains("rank 5"));
}

TEST_CASE("every compliance and stiffness of the bolt grasp is symmetric and positive definite") {
  const HandStiffnessModel hand = ThreeFingerBoltGrasp();
  REQUIRE(hand.fingers.size() == 3);
  REQUIRE(hand.num_joints() == 9);
  const std::vector<Eigen::VectorXd> cases{SomeJointStiffness(), Eigen::VectorXd::Constant(9, 0.05),
                                           Eigen::VectorXd::Constant(9, 50)};
  for (const Eigen::VectorXd& k : cases) {
    for (const FingerStiffnessModel& f : hand.fingers) {
      for (const FingerLink& link : f.links)
        CHECK(IsPositiveDefinite(CantileverCompliance(link.section)));
      CHECK(IsPositiveDefinite(FingerStructuralCompliance(f.links)));
    }
    const GraspStiffnessBreakdown b = EvaluateGraspStiffness(hand, k);
    const Eigen::MatrixXd servo = HandServoCompliance(hand, k);
    CHECK(IsSymmetric(servo));
    CHECK(MinEigenvalue(servo) > -1e-14);  // positive semi-definite, rank 9 of 18
    CHECK(IsPositiveDefinite(b.fingertip_compliance));
    const Eigen::MatrixXd K = HandFingertipStiffness(hand, k);
    CHECK(IsPositiveDefinite(K));
    CHECK((K * b.fingertip_compliance - Eigen::MatrixXd::Identity(18, 18)).norm() < 1e-6);
    CHECK(IsPositiveDefinite(b.contact_stiffness));
    CHECK(IsPositiveDefinite(b.grasp_stiffness));
  }
}

TEST_CASE("a rigid contact passes the whole fingertip stiffness to the object") {
  // One finger of the bolt grasp welded to the object: H = I, so the grasp stiffness is the
  // fingertip stiffness K = C^-1 (eq 10) moved from D to C.
  HandStiffnessModel hand = ThreeFingerBoltGrasp();
  hand.fingers.resize(1);
  hand.fingers[0].contact = ContactType::kRigid;
  const Eigen::VectorXd k = SomeJointStiffness().head(3);
  CHECK(ContactSelectionMatrix(hand).isIdentity());
  const Eigen::MatrixXd K_tip = HandFingertipStiffness(hand, k);
  const Matrix6d expected =
      TransformStiffness(Matrix6d(K_tip), hand.fingers[0].fingertip_in_object);
  const Matrix6d K_C = GraspStiffness(hand, k);
  CHECK((K_C - expected).norm() < 1e-8 * expected.norm());
  CHECK(IsPositiveDefinite(K_C));
}

TEST_CASE("the bolt grasp's Jacobians match finite differences of its documented kinematics") {
  const HandStiffnessModel hand = ThreeFingerBoltGrasp();
  const double h = 1e-6;
  for (int i = 0; i < 3; ++i) {
    const DocumentedFinger f = DocumentedBoltFinger(i);
    const FingerStiffnessModel& model = hand.fingers[i];
    CHECK((model.fingertip_in_object.position - f.tip).norm() < 1e-15);
    CHECK((model.fingertip_in_object.rotation - f.fingertip_rotation).norm() < 1e-15);
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d step = Eigen::Vector3d::Zero();
      step[j] = h;
      const Eigen::Vector3d velocity_in_c =
          (TipPosition(f, step) - TipPosition(f, -step)) / (2 * h);
      const Eigen::Vector3d expected = f.fingertip_rotation.transpose() * velocity_in_c;
      CHECK((model.jacobian.col(j).head<3>() - expected).norm() < 1e-9);
      CHECK(
          (model.jacobian.col(j).tail<3>() - f.fingertip_rotation.transpose() * f.axis[j]).norm() <
          1e-15);
    }
    // The link frames end where the documented links end: l3's distal end is the contact point.
    CHECK(model.links[2].pose_in_fingertip.position.norm() < 1e-15);
    CHECK((model.links[0].pose_in_fingertip.position -
           f.fingertip_rotation.transpose() * (f.root[1] - f.tip))
              .norm() < 1e-15);
  }
}

TEST_CASE("equal joint stiffnesses give a grasp stiffness with the grasp's three-fold symmetry") {
  // Three identical fingers at 120 degrees: a symmetric 2-tensor in the x-y plane that is
  // invariant under a 120-degree turn is isotropic, so K_xx = K_yy, K_xy = 0, K_rx = K_ry.
  const Matrix6d K = GraspStiffness(ThreeFingerBoltGrasp(), Eigen::VectorXd::Constant(9, 1.0));
  CHECK(K(0, 0) == Approx(K(1, 1)).epsilon(1e-10));
  CHECK(std::abs(K(0, 1)) < 1e-10 * K(0, 0));
  CHECK(K(3, 3) == Approx(K(4, 4)).epsilon(1e-10));
  CHECK(std::abs(K(2, 0)) < 1e-10 * K(0, 0));
  CHECK(std::abs(K(2, 1)) < 1e-10 * K(0, 0));
}

TEST_CASE("the contact-load variations of eq 13 carry the external wrench (statics)") {
  const HandStiffnessModel hand = ThreeFingerBoltGrasp();
  const Eigen::VectorXd k = SomeJointStiffness();
  const GraspStiffnessBreakdown b = EvaluateGraspStiffness(hand, k);
  const Vector6d F_ext = Wrench(1.5, -2.0, 4.0, 0.03, -0.02, 0.01);
  const Eigen::VectorXd dF =
      ContactForceVariation(b.contact_stiffness, b.grasp_matrix, b.grasp_stiffness, F_ext);
  REQUIRE(dF.size() == 9);
  // The wrench the three contact forces make about C, summed by hand: sum f_i and r_i x f_i,
  // with f_i turned from D_i to C.
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    const FramePose& d = hand.fingers[i].fingertip_in_object;
    const Eigen::Vector3d f = d.rotation * dF.segment<3>(3 * i);
    force += f;
    moment += d.position.cross(f);
  }
  CHECK((force - F_ext.head<3>()).norm() < 1e-9 * F_ext.norm());
  CHECK((moment - F_ext.tail<3>()).norm() < 1e-9 * F_ext.norm());
  // Eq 12: the displacement is the one the grasp stiffness gives back the wrench for.
  const Vector6d dX = ObjectDisplacement(b.grasp_stiffness, F_ext);
  CHECK((b.grasp_stiffness * dX - F_ext).norm() < 1e-9 * F_ext.norm());

  // With equal joint stiffnesses the grasp is three-fold symmetric, so an axial force F is shared
  // equally (F/3 along each fingertip's b = z axis), and a torque M about the axis is held by
  // equal tangential forces M / (3 r) (along each a axis, a = z x c).
  const Eigen::VectorXd equal = Eigen::VectorXd::Constant(9, 1.0);
  const GraspStiffnessBreakdown s = EvaluateGraspStiffness(hand, equal);
  const Eigen::VectorXd axial = ContactForceVariation(s.contact_stiffness, s.grasp_matrix,
                                                      s.grasp_stiffness, Wrench(0, 0, 6, 0, 0, 0));
  const double r = BoltGraspDimensions::kBoltRadius;
  const Eigen::VectorXd twist = ContactForceVariation(
      s.contact_stiffness, s.grasp_matrix, s.grasp_stiffness, Wrench(0, 0, 0, 0, 0, 0.3));
  for (int i = 0; i < 3; ++i) {
    CHECK(axial[3 * i + 1] == Approx(2.0).epsilon(1e-9));
    CHECK(std::abs(axial[3 * i]) < 1e-9);
    // a = z x c = z x (-e_r) = -e_t: the torque about +z pushes the object along +e_t, so the
    // object loads each fingertip along +e_t = -a.
    CHECK(twist[3 * i] == Approx(-0.3 / (3 * r)).epsilon(1e-9));
  }
  // Eq 15: F = F_0 + dF.
  const Eigen::VectorXd F0 = Eigen::VectorXd::Constant(9, 0.5);
  CHECK((TotalContactForces(F0, dF) - (F0 + dF)).norm() == 0.0);
}

TEST_CASE("the joint torques of eq 14 do the same virtual work as the contact loads") {
  // dGamma . dtheta = sum_i dF_i . dx_i for any small joint motion dtheta, with dx_i the motion of
  // contact point i from the finite-rotation kinematics of the documented fingers (in D_i).
  const HandStiffnessModel hand = ThreeFingerBoltGrasp();
  const GraspStiffnessBreakdown b = EvaluateGraspStiffness(hand, SomeJointStiffness());
  const Eigen::VectorXd dF =
      ContactForceVariation(b.contact_stiffness, b.grasp_matrix, b.grasp_stiffness,
                            Wrench(-1.0, 2.5, 3.0, 0.02, 0.04, -0.01));
  const Eigen::VectorXd dGamma = JointTorqueVariation(hand, dF);
  REQUIRE(dGamma.size() == 9);
  Eigen::VectorXd dtheta(9);
  dtheta << 0.3, -0.7, 0.2, 0.9, 0.1, -0.4, -0.5, 0.8, 0.6;
  const double epsilon = 1e-6;
  double contact_work = 0;
  for (int i = 0; i < 3; ++i) {
    const DocumentedFinger f = DocumentedBoltFinger(i);
    const Eigen::Vector3d move = epsilon * dtheta.segment<3>(3 * i);
    const Eigen::Vector3d dx =
        f.fingertip_rotation.transpose() * (TipPosition(f, move) - TipPosition(f, -move)) / 2;
    contact_work += dF.segment<3>(3 * i).dot(dx);
  }
  CHECK(dGamma.dot(epsilon * dtheta) == Approx(contact_work).epsilon(1e-8));
  // Eq 16: Gamma_C = Gamma_0 + dGamma, Gamma_0 the torques of the grasp loads F_0.
  const Eigen::VectorXd F0 = Eigen::VectorXd::Constant(9, 0.5);
  const Eigen::VectorXd Gamma0 = GraspJointTorques(hand, F0);
  CHECK((TotalJointTorques(Gamma0, dGamma) - JointTorqueVariation(hand, F0 + dF)).norm() < 1e-14);
}

TEST_CASE("the inverse model recovers the joint stiffness that produced a grasp stiffness") {
  const HandStiffnessModel hand = ThreeFingerBoltGrasp();
  InverseStiffnessOptions options;
  options.k_min = 0.05;
  options.k_max = 50;
  for (const Eigen::VectorXd& truth :
       {SomeJointStiffness(), Eigen::VectorXd(Eigen::VectorXd::LinSpaced(9, 0.1, 20.0))}) {
    const InverseStiffnessResult r =
        SolveJointStiffness(hand, GraspStiffness(hand, truth), options);
    CHECK(r.converged);
    CHECK(r.residual < 1e-8);
    for (int j = 0; j < 9; ++j) CHECK(r.joint_stiffness[j] == Approx(truth[j]).epsilon(1e-6));
  }
  // A truth outside the bounds: the answer stays within them, on the violated bound.
  Eigen::VectorXd beyond = SomeJointStiffness();
  beyond[2] = 80;  // above k_max = 50
  const InverseStiffnessResult r = SolveJointStiffness(hand, GraspStiffness(hand, beyond), options);
  CHECK(r.joint_stiffness.maxCoeff() <= 50);
  CHECK(r.joint_stiffness[2] == Approx(50));
  CHECK(r.residual > 0);
}

TEST_CASE("the grasp stiffness distance is the log of the stiffness ratios") {
  Matrix6d K = Matrix6d::Zero();
  K.diagonal() << 1000, 2000, 3000, 0.1, 0.2, 0.3;
  CHECK(GraspStiffnessDistance(K, K) == Approx(0).margin(1e-12));
  // K_C = a K_d: every one of the six directions is off by log a.
  CHECK(GraspStiffnessDistance(2 * K, K) == Approx(std::sqrt(6.0) * std::log(2.0)));
  // Too soft by a factor counts as much as too stiff by it.
  CHECK(GraspStiffnessDistance(0.5 * K, K) == Approx(GraspStiffnessDistance(2 * K, K)));
}

TEST_CASE("bad arguments to the stiffness model are refused with messages") {
  LinkSection s = Rod();
  s.E = -1;
  CHECK_THROWS_WITH(CantileverCompliance(s), Contains("Young's modulus E") && Contains("> 0"));
  s = Rod();
  s.length = 0;
  CHECK_THROWS_AS(CantileverCompliance(s), std::invalid_argument);
  CHECK_THROWS_WITH(JointStiffnessMatrix(Eigen::Vector2d(1, -2)),
                    Contains("joint stiffness 1") && Contains("-2"));
  const HandStiffnessModel hand = ThreeFingerBoltGrasp();
  Eigen::VectorXd k = SomeJointStiffness();
  k[4] = -1;
  CHECK_THROWS_WITH(GraspStiffness(hand, k), Contains("joint stiffness 4"));
  CHECK_THROWS_WITH(GraspStiffness(hand, Eigen::VectorXd::Ones(8)), Contains("9 joints"));

  InverseStiffnessOptions options;
  options.k_min = 10;
  options.k_max = 1;
  const Matrix6d desired = GraspStiffness(hand, SomeJointStiffness());
  CHECK_THROWS_WITH(SolveJointStiffness(hand, desired, options),
                    Contains("k_min") && Contains("must not exceed k_max"));
  options = {};
  options.k_min = -1;
  CHECK_THROWS_WITH(SolveJointStiffness(hand, desired, options), Contains("k_min"));
  options = {};
  Matrix6d indefinite = desired;
  indefinite(0, 0) = -1;
  CHECK_THROWS_WITH(SolveJointStiffness(hand, indefinite, options), Contains("positive definite"));
  // A finger at a kinematic singularity: joints 2 and 3 with the same motion at the contact.
  HandStiffnessModel singular = hand;
  singular.fingers[1].jacobian.col(2) = singular.fingers[1].jacobian.col(1);
  CHECK_THROWS_WITH(SolveJointStiffness(singular, desired),
                    Contains("singular configuration") && Contains("finger 1"));
}
