// ThreeFingerHandKinematics and the ThreeFingerHand block against independent truths: the
// stiffness model at the grasp angles against assembly::ThreeFingerBoltGrasp() (the hand's fixed
// configuration as built by the stiffness code); the documented root positions and grasp angles
// worked out by hand; fingertip positions of simple configurations by hand; forward kinematics,
// link and fingertip frames against a product of exponentials (Eigen::AngleAxis rotations of the
// straight finger); the Jacobian against central finite differences of the position and of the
// distal link's rotation; the workspace bound |tip - root| <= l1 + l2 + l3; the block's outputs
// and layout; the validation messages.
#include "plants/assembly/three_finger_hand.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

using namespace handsim;
using namespace handsim::assembly;
using Catch::Contains;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

Eigen::Vector3d RadialAxis(double psi) { return {std::cos(psi), std::sin(psi), 0}; }
Eigen::Vector3d TangentialAxis(double psi) { return {-std::sin(psi), std::cos(psi), 0}; }

// A hand unlike the default one: unequal links, other azimuths, roots off the symmetric circle.
ThreeFingerHandGeometry OddGeometry() {
  ThreeFingerHandGeometry g;
  g.link_lengths = {0.05, 0.035, 0.02};
  g.finger_azimuths = {0.3, 2.0, -1.9};
  g.finger_roots = {Eigen::Vector3d(0.01, 0.02, -0.08), Eigen::Vector3d(-0.03, 0.005, -0.07),
                    Eigen::Vector3d(0.015, -0.025, -0.09)};
  return g;
}

// The straight finger moved by finite rotations (product of exponentials): each joint turns
// everything distal to it about its axis through its position, both taken in the straight
// configuration (joint 1 about -e_r through the root, joints 2 and 3 about e_t).
struct ExponentialFinger {
  Eigen::Vector3d points[4];    // joints 1-3 and the tip
  Eigen::Matrix3d rotation[3];  // the rotation of link k from the straight finger
};

ExponentialFinger ProductOfExponentials(const ThreeFingerHandGeometry& g, int i,
                                        const Eigen::Vector3d& q) {
  const Eigen::Vector3d e_r = RadialAxis(g.finger_azimuths[i]);
  const Eigen::Vector3d e_t = TangentialAxis(g.finger_azimuths[i]);
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d root = g.finger_roots[i];
  const Eigen::Vector3d straight[4] = {
      root, root + g.link_lengths[0] * z, root + (g.link_lengths[0] + g.link_lengths[1]) * z,
      root + (g.link_lengths[0] + g.link_lengths[1] + g.link_lengths[2]) * z};
  const Eigen::Vector3d axes[3] = {-e_r, e_t, e_t};
  // Link k moves with the rigid motion M_1 ... M_k, M_j the rotation about joint j's axis.
  ExponentialFinger f;
  for (int p = 0; p < 4; ++p) {
    Eigen::Vector3d x = straight[p];
    const int moved_by = std::min(p, 3);  // joints proximal to point p
    for (int j = moved_by - 1; j >= 0; --j)
      x = straight[j] + Eigen::AngleAxisd(q[j], axes[j]) * (x - straight[j]);
    f.points[p] = x;
  }
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (int k = 0; k < 3; ++k) {
    r = r * Eigen::AngleAxisd(q[k], axes[k]).toRotationMatrix();
    f.rotation[k] = r;
  }
  return f;
}

Eigen::Vector3d RandomAngles(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-kPi, kPi);
  return {u(rng), u(rng), u(rng)};
}

Eigen::Vector3d FingerAngles(const HandJointVector& q, int i) { return q.segment<3>(3 * i); }

double MaxAbs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

}  // namespace

TEST_CASE("the default hand has ThreeFingerBoltGrasp's documented roots and grasp angles",
          "[three_finger_hand]") {
  const ThreeFingerHandGeometry g;
  CHECK(g.link_lengths[0] == 0.045);
  CHECK(g.link_lengths[1] == 0.030);
  CHECK(g.link_lengths[2] == 0.025);
  for (int i = 0; i < 3; ++i) {
    const double psi = (90 + 120 * i) * kDeg;
    CHECK(g.finger_azimuths[i] == Approx(psi).epsilon(1e-15));
    // From the contact 10 mm from the axis: back 25 mm along e_r (l3), then 30 mm at 30 deg
    // from +z outwards (l2), then 45 mm down (l1): 20 mm from the axis, 71 mm below.
    const Eigen::Vector3d root = (0.010 + 0.025 - 0.030 * 0.5) * RadialAxis(psi) -
                                 (0.045 + 0.030 * std::sqrt(3.0) / 2) * Eigen::Vector3d::UnitZ();
    CHECK((g.finger_roots[i] - root).norm() < 1e-15);
  }
  const HandJointVector q = ThreeFingerHandKinematics::GraspJointAngles();
  for (int i = 0; i < 3; ++i) {
    CHECK(q[3 * i] == 0.0);
    CHECK(q[3 * i + 1] == Approx(30 * kDeg).epsilon(1e-15));
    CHECK(q[3 * i + 2] == Approx(-120 * kDeg).epsilon(1e-15));
  }
}

TEST_CASE("at the grasp angles the hand's stiffness model is ThreeFingerBoltGrasp",
          "[three_finger_hand]") {
  const ThreeFingerHandKinematics hand;
  const stiffness::HandStiffnessModel expected = assembly::ThreeFingerBoltGrasp();
  const stiffness::HandStiffnessModel model =
      hand.StiffnessModel(ThreeFingerHandKinematics::GraspJointAngles());
  REQUIRE(model.fingers.size() == expected.fingers.size());
  for (std::size_t i = 0; i < model.fingers.size(); ++i) {
    INFO("finger " << i);
    const stiffness::FingerStiffnessModel& f = model.fingers[i];
    const stiffness::FingerStiffnessModel& e = expected.fingers[i];
    REQUIRE(f.jacobian.rows() == 6);
    REQUIRE(f.jacobian.cols() == 3);
    CHECK(MaxAbs(f.jacobian - e.jacobian) < 1e-12);
    CHECK(MaxAbs(f.fingertip_in_object.rotation - e.fingertip_in_object.rotation) < 1e-12);
    CHECK(MaxAbs(f.fingertip_in_object.position - e.fingertip_in_object.position) < 1e-12);
    CHECK(f.contact == e.contact);
    REQUIRE(f.links.size() == e.links.size());
    for (std::size_t k = 0; k < f.links.size(); ++k) {
      INFO("link " << k);
      CHECK(MaxAbs(f.links[k].pose_in_fingertip.rotation - e.links[k].pose_in_fingertip.rotation) <
            1e-12);
      CHECK(MaxAbs(f.links[k].pose_in_fingertip.position - e.links[k].pose_in_fingertip.position) <
            1e-12);
      CHECK(f.links[k].section.length == e.links[k].section.length);
      CHECK(f.links[k].section.A == e.links[k].section.A);
      CHECK(f.links[k].section.I_y == e.links[k].section.I_y);
      CHECK(f.links[k].section.I_p == e.links[k].section.I_p);
      CHECK(f.links[k].section.E == e.links[k].section.E);
      CHECK(f.links[k].section.G == e.links[k].section.G);
    }
  }
  // And so the grasp stiffness of eq 11 (relative: its entries span many decades).
  const Eigen::VectorXd k = Eigen::VectorXd::LinSpaced(9, 0.5, 4.5);
  const stiffness::Matrix6d K = stiffness::GraspStiffness(model, k);
  const stiffness::Matrix6d K_expected = stiffness::GraspStiffness(expected, k);
  CHECK((K - K_expected).norm() < 1e-10 * K_expected.norm());
}

TEST_CASE("fingertip positions of simple configurations are those worked out by hand",
          "[three_finger_hand]") {
  const ThreeFingerHandGeometry g = OddGeometry();
  const ThreeFingerHandKinematics hand(g);
  const double l1 = g.link_lengths[0], l2 = g.link_lengths[1], l3 = g.link_lengths[2];
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  for (int i = 0; i < 3; ++i) {
    INFO("finger " << i);
    const Eigen::Vector3d root = g.finger_roots[i];
    const Eigen::Vector3d e_r = RadialAxis(g.finger_azimuths[i]);
    const Eigen::Vector3d e_t = TangentialAxis(g.finger_azimuths[i]);
    // Straight up.
    CHECK(
        (hand.FingertipPosition(i, Eigen::Vector3d::Zero()) - (root + (l1 + l2 + l3) * z)).norm() <
        1e-15);
    // l3 bent 90 deg towards the axis (flexion towards -e_r is negative).
    CHECK((hand.FingertipPosition(i, Eigen::Vector3d(0, 0, -kPi / 2)) -
           (root + (l1 + l2) * z - l3 * e_r))
              .norm() < 1e-15);
    // l2 and l3 bent 90 deg outwards together.
    CHECK((hand.FingertipPosition(i, Eigen::Vector3d(0, kPi / 2, 0)) -
           (root + l1 * z + (l2 + l3) * e_r))
              .norm() < 1e-15);
    // The straight finger abducted 90 deg about -e_r lies along +e_t.
    CHECK(
        (hand.FingertipPosition(i, Eigen::Vector3d(kPi / 2, 0, 0)) - (root + (l1 + l2 + l3) * e_t))
            .norm() < 1e-15);
    // Abducted 90 deg, then l2 and l3 flexed 90 deg: the flexion axis is now -z.
    CHECK((hand.FingertipPosition(i, Eigen::Vector3d(kPi / 2, kPi / 2, 0)) -
           (root + l1 * e_t + (l2 + l3) * e_r))
              .norm() < 1e-15);
  }
  // The default hand at the grasp angles touches the bolt (radius 10 mm) at 10 mm e_r.
  const ThreeFingerHandKinematics bolt_hand;
  const HandJointVector q = ThreeFingerHandKinematics::GraspJointAngles();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d contact = 0.010 * RadialAxis((90 + 120 * i) * kDeg);
    CHECK((bolt_hand.FingertipPosition(i, FingerAngles(q, i)) - contact).norm() < 1e-15);
  }
}

TEST_CASE("forward kinematics and frames equal a product of exponentials at random angles",
          "[three_finger_hand]") {
  const ThreeFingerHandGeometry g = OddGeometry();
  const ThreeFingerHandKinematics hand(g);
  const double reach = g.link_lengths[0] + g.link_lengths[1] + g.link_lengths[2];
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    for (int i = 0; i < 3; ++i) {
      INFO("trial " << trial << " finger " << i);
      const Eigen::Vector3d q = RandomAngles(rng);
      const ExponentialFinger truth = ProductOfExponentials(g, i, q);
      const FingerPose pose = hand.Pose(i, q);
      for (int k = 0; k < 3; ++k) CHECK((pose.joint_positions[k] - truth.points[k]).norm() < 1e-15);
      CHECK((pose.fingertip - truth.points[3]).norm() < 1e-15);
      CHECK((hand.FingertipPosition(i, q) - truth.points[3]).norm() < 1e-15);
      // The workspace: the tip is never farther from joint 1 than the stretched finger.
      CHECK((pose.fingertip - g.finger_roots[i]).norm() <= reach + 1e-15);

      // Link frames O_k: fixed to their links, so the straight finger's frame (x = z,
      // z = e_t, y = e_t x z = e_r) turned with the link, at the link's distal end.
      const Eigen::Vector3d e_r = RadialAxis(g.finger_azimuths[i]);
      const Eigen::Vector3d e_t = TangentialAxis(g.finger_azimuths[i]);
      Eigen::Matrix3d straight_link;
      straight_link << Eigen::Vector3d::UnitZ(), e_r, e_t;
      const auto frames = hand.LinkFrames(i, q);
      for (int k = 0; k < 3; ++k) {
        CHECK(MaxAbs(frames[k].rotation - truth.rotation[k] * straight_link) < 1e-14);
        CHECK((frames[k].position - truth.points[k + 1]).norm() < 1e-15);
      }
      // Fingertip frame D: fixed to l3; on the straight finger c = z, a = -e_t, b = c x a = e_r.
      Eigen::Matrix3d straight_tip;
      straight_tip << -e_t, e_r, Eigen::Vector3d::UnitZ();
      const stiffness::FramePose d = hand.FingertipFrame(i, q);
      CHECK(MaxAbs(d.rotation - truth.rotation[2] * straight_tip) < 1e-14);
      CHECK((d.position - truth.points[3]).norm() < 1e-15);
    }
  }
}

TEST_CASE("the fingertip Jacobian is the derivative of the fingertip position and rotation",
          "[three_finger_hand]") {
  const ThreeFingerHandGeometry g = OddGeometry();
  const ThreeFingerHandKinematics hand(g);
  std::mt19937 rng(5);
  const double h = 1e-6;
  for (int trial = 0; trial < 10; ++trial) {
    for (int i = 0; i < 3; ++i) {
      INFO("trial " << trial << " finger " << i);
      const Eigen::Vector3d q = RandomAngles(rng);
      const FingerJacobian J = hand.FingertipJacobian(i, q);
      const Eigen::Matrix3d R = ProductOfExponentials(g, i, q).rotation[2];
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d dq = h * Eigen::Vector3d::Unit(k);
        const Eigen::Vector3d velocity =
            (hand.FingertipPosition(i, q + dq) - hand.FingertipPosition(i, q - dq)) / (2 * h);
        CHECK((J.col(k).head<3>() - velocity).norm() < 1e-7);
        // [omega]x = dR/dq R^T for the rotation of l3, from the product of exponentials.
        const Eigen::Matrix3d omega_cross = (ProductOfExponentials(g, i, q + dq).rotation[2] -
                                             ProductOfExponentials(g, i, q - dq).rotation[2]) /
                                            (2 * h) * R.transpose();
        const Eigen::Vector3d omega(omega_cross(2, 1), omega_cross(0, 2), omega_cross(1, 0));
        CHECK((J.col(k).tail<3>() - omega).norm() < 1e-7);
      }
      // The angular part is the joint axes: -e_r, and e_t turned by q1 about -e_r.
      const Eigen::Vector3d e_r = RadialAxis(g.finger_azimuths[i]);
      const Eigen::Vector3d flexion =
          Eigen::AngleAxisd(q[0], -e_r) * TangentialAxis(g.finger_azimuths[i]);
      CHECK((J.col(0).tail<3>() + e_r).norm() < 1e-15);
      CHECK((J.col(1).tail<3>() - flexion).norm() < 1e-15);
      CHECK((J.col(2).tail<3>() - flexion).norm() < 1e-15);
    }
  }
}

TEST_CASE(
    "the stiffness model at any angles carries the Jacobian and frames into the fingertip "
    "frame",
    "[three_finger_hand]") {
  ThreeFingerHandGeometry g = OddGeometry();
  g.contact = stiffness::ContactType::kRigid;
  g.link_diameter = 0.006;
  const ThreeFingerHandKinematics hand(g);
  std::mt19937 rng(23);
  HandJointVector q;
  for (int i = 0; i < 3; ++i) q.segment<3>(3 * i) = RandomAngles(rng);
  const stiffness::HandStiffnessModel model = hand.StiffnessModel(q);
  REQUIRE(model.fingers.size() == 3);
  CHECK(model.num_joints() == 9);
  for (int i = 0; i < 3; ++i) {
    INFO("finger " << i);
    const Eigen::Vector3d qi = FingerAngles(q, i);
    const ExponentialFinger truth = ProductOfExponentials(g, i, qi);
    const Eigen::Vector3d e_r = RadialAxis(g.finger_azimuths[i]);
    const Eigen::Vector3d e_t = TangentialAxis(g.finger_azimuths[i]);
    Eigen::Matrix3d straight_tip, straight_link;
    straight_tip << -e_t, e_r, Eigen::Vector3d::UnitZ();
    straight_link << Eigen::Vector3d::UnitZ(), e_r, e_t;
    const Eigen::Matrix3d r_cd = truth.rotation[2] * straight_tip;  // D's axes in C
    const stiffness::FingerStiffnessModel& f = model.fingers[i];
    CHECK(f.contact == stiffness::ContactType::kRigid);
    CHECK(MaxAbs(f.fingertip_in_object.rotation - r_cd) < 1e-14);
    CHECK((f.fingertip_in_object.position - truth.points[3]).norm() < 1e-15);
    // The Jacobian in D: a finite-difference velocity of the tip, in D coordinates.
    const double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d dq = h * Eigen::Vector3d::Unit(k);
      const Eigen::Vector3d velocity = (ProductOfExponentials(g, i, qi + dq).points[3] -
                                        ProductOfExponentials(g, i, qi - dq).points[3]) /
                                       (2 * h);
      CHECK((f.jacobian.col(k).head<3>() - r_cd.transpose() * velocity).norm() < 1e-7);
    }
    REQUIRE(f.links.size() == 3);
    for (int k = 0; k < 3; ++k) {
      INFO("link " << k);
      CHECK(MaxAbs(f.links[k].pose_in_fingertip.rotation -
                   r_cd.transpose() * truth.rotation[k] * straight_link) < 1e-14);
      CHECK((f.links[k].pose_in_fingertip.position -
             r_cd.transpose() * (truth.points[k + 1] - truth.points[3]))
                .norm() < 1e-15);
      CHECK(f.links[k].section.length == g.link_lengths[k]);
      CHECK(f.links[k].section.A == Approx(kPi * 0.006 * 0.006 / 4).epsilon(1e-14));
    }
    // The distal link's frame sits at the fingertip, so D and O_3 differ by a rotation only.
    CHECK(f.links[2].pose_in_fingertip.position.norm() < 1e-15);
  }
}

TEST_CASE("the ThreeFingerHand block outputs the fingertip positions and Jacobians",
          "[three_finger_hand]") {
  const ThreeFingerHandGeometry g = OddGeometry();
  const ThreeFingerHand block(g);
  REQUIRE(block.num_input_ports() == 1);
  CHECK(block.get_input_port("joint_angles").size() == 9);
  CHECK(block.get_output_port("fingertip_positions").size() == 9);
  CHECK(block.get_output_port("fingertip_jacobians").size() == 54);
  for (const char* name : {"l1", "l2", "l3"}) {
    const ParameterSpec& spec = block.get_parameter_spec(block.GetParameterIndex(name));
    CHECK(spec.unit == "m");
    CHECK_FALSE(spec.Contains(0.0));
    CHECK(spec.Contains(1.0));
    CHECK_FALSE(spec.Contains(1.5));
  }

  auto context = block.CreateDefaultContext();
  std::mt19937 rng(3);
  HandJointVector q;
  for (int i = 0; i < 3; ++i) q.segment<3>(3 * i) = RandomAngles(rng);
  context->FixInputPort(0, q);
  const ThreeFingerHandKinematics hand(g);
  const Vector positions = block.get_output_port("fingertip_positions").Eval(*context);
  const Vector jacobians = block.get_output_port("fingertip_jacobians").Eval(*context);
  for (int i = 0; i < 3; ++i) {
    INFO("finger " << i);
    CHECK((positions.segment<3>(3 * i) - hand.FingertipPosition(i, FingerAngles(q, i))).norm() <
          1e-15);
    const FingerJacobian J = hand.FingertipJacobian(i, FingerAngles(q, i));
    for (int r = 0; r < 6; ++r)
      for (int k = 0; k < 3; ++k) CHECK(jacobians[18 * i + 3 * r + k] == J(r, k));
  }

  // The link lengths are parameters: a longer l2 on the straight fingers reaches higher.
  context->SetNumericParameter(block.GetParameterIndex("l2"), 0.06);
  context->FixInputPort(0, HandJointVector::Zero());
  const Vector straight = block.get_output_port("fingertip_positions").Eval(*context);
  const double reach = g.link_lengths[0] + 0.06 + g.link_lengths[2];
  for (int i = 0; i < 3; ++i)
    CHECK((straight.segment<3>(3 * i) - (g.finger_roots[i] + reach * Eigen::Vector3d::UnitZ()))
              .norm() < 1e-15);
  CHECK(block.GetKinematics(*context).geometry().link_lengths[1] == 0.06);
  CHECK_THROWS_WITH(context->SetNumericParameter(block.GetParameterIndex("l3"), 0.0),
                    Contains("l3"));
}

TEST_CASE("an invalid hand geometry is rejected with the field named", "[three_finger_hand]") {
  const auto message_for = [](const ThreeFingerHandGeometry& g) -> std::string {
    try {
      g.Validate();
    } catch (const DiagramError& e) {
      return e.what();
    }
    return "";
  };
  ThreeFingerHandGeometry g;
  CHECK(message_for(g).empty());
  g.link_lengths[1] = 0.0;
  CHECK_THAT(message_for(g), Contains("link_lengths[1]") && Contains("(0, 1] m"));
  g = {};
  g.link_lengths[2] = 1.5;
  CHECK_THAT(message_for(g), Contains("link_lengths[2]"));
  g = {};
  g.finger_azimuths[2] = std::nan("");
  CHECK_THAT(message_for(g), Contains("finger_azimuths[2]"));
  g = {};
  g.finger_roots[0].y() = kInfinity;
  CHECK_THAT(message_for(g), Contains("finger_roots[0]"));
  g = {};
  g.link_diameter = -0.008;
  CHECK_THAT(message_for(g), Contains("link_diameter"));
  g = {};
  g.youngs_modulus = 0;
  CHECK_THAT(message_for(g), Contains("youngs_modulus"));
  g = {};
  g.shear_modulus = std::nan("");
  CHECK_THAT(message_for(g), Contains("shear_modulus"));

  g = {};
  g.link_lengths[0] = -0.01;
  CHECK_THROWS_WITH(ThreeFingerHand(g),
                    Contains("ThreeFingerHand:") && Contains("link_lengths[0]"));
  CHECK_THROWS_WITH(ThreeFingerHandKinematics(g),
                    Contains("ThreeFingerHandKinematics") && Contains("link_lengths[0]"));
  const ThreeFingerHandKinematics hand;
  CHECK_THROWS_AS(hand.FingertipPosition(3, Eigen::Vector3d::Zero()), std::out_of_range);
  CHECK_THROWS_AS(hand.FingertipJacobian(-1, Eigen::Vector3d::Zero()), std::out_of_range);
}
