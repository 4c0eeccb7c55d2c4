// Paper 002's simulated workspace demonstration (diagrams/paper002/allegro_workspace.h): the held
// object's fingertips move rigidly (their distances kept), the inverse kinematics puts them where
// KDL's forward kinematics (RobotModel::FramePose) finds them, eq 7-8's virtual frame moves with
// the object (it returns the pose that was reached), a pose beyond the fingers' length cannot be
// held, and every recorded row of a demonstration is a configuration within the joint limits
// whose virtual frame is that row.
#include "diagrams/paper002/allegro_workspace.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "diagrams/paper002/allegro_grasp.h"

using namespace handsim;

namespace {

HeldObjectKinematics Grasp() {
  return HeldObjectKinematics(AllegroThreeFingerHand(), AllegroGraspTips(),
                              AllegroPreGraspPose(*AllegroThreeFingerHand()));
}

Eigen::Vector3d Tip(const Vector& q, int i) {
  return AllegroThreeFingerHand()
      ->FramePose(q, AllegroGraspTips()[static_cast<std::size_t>(i)])
      .topRightCorner<3, 1>();
}

}  // namespace

TEST_CASE("the held object's fingertips move rigidly and are reached where KDL finds them") {
  const HeldObjectKinematics grasp = Grasp();
  const ObjectPose start = grasp.VirtualFramePose(grasp.q0());
  // At q0 the virtual frame is the start: its origin is the fingertips' centroid, no rotation.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) centroid += Tip(grasp.q0(), i) / 3;
  CHECK((start.head<3>() - centroid).norm() < 1e-12);
  CHECK(start.tail<3>().norm() < 1e-12);

  // 8 mm and 0.15 rad away.
  ObjectPose pose = start;
  pose.head<3>() += Eigen::Vector3d(0.004, -0.005, 0.004);
  pose.tail<3>() = Eigen::Vector3d(0.05, -0.1, 0.1);
  const std::array<Eigen::Vector3d, 3> targets = grasp.TipTargets(pose);
  const std::array<Eigen::Vector3d, 3> at_start = grasp.TipTargets(start);
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j)
      CHECK((targets[i] - targets[j]).norm() == Approx((at_start[i] - at_start[j]).norm()));
  Vector q = grasp.q0();
  REQUIRE(grasp.Reach(pose, &q, 1e-6));
  for (int i = 0; i < 3; ++i)
    CHECK((Tip(q, i) - targets[static_cast<std::size_t>(i)]).norm() < 1e-6);
  CHECK((q.array() >= grasp.hand().lower_limits().array()).all());
  CHECK((q.array() <= grasp.hand().upper_limits().array()).all());
  // The virtual frame moves with the object: it gives back the pose reached.
  const ObjectPose seen = grasp.VirtualFramePose(q);
  CHECK((seen.head<3>() - pose.head<3>()).norm() < 1e-6);
  CHECK((seen.tail<3>() - pose.tail<3>()).norm() < 1e-4);
}

TEST_CASE("a pose beyond the fingers' reach cannot be held") {
  const HeldObjectKinematics grasp = Grasp();
  ObjectPose far = grasp.VirtualFramePose(grasp.q0());
  far[2] += 0.3;  // the Allegro's fingers are about 0.15 m long
  Vector q = grasp.q0();
  CHECK_FALSE(grasp.Reach(far, &q));
}

TEST_CASE("a demonstration records configurations within the limits whose frame is the row") {
  const HeldObjectKinematics grasp = Grasp();
  WorkspaceDemonstrationOptions options;
  options.samples = 300;
  const WorkspaceDemonstration d = DemonstrateWorkspace(grasp, options);
  REQUIRE(d.poses.rows() == 300);
  REQUIRE(d.q.size() == 300);
  double travelled = 0;
  for (int r = 0; r < 300; r += 30) {
    const Vector& q = d.q[static_cast<std::size_t>(r)];
    CHECK((q.array() >= grasp.hand().lower_limits().array()).all());
    CHECK((q.array() <= grasp.hand().upper_limits().array()).all());
    // The fingertips stay on the object: their distances are the grasp's.
    for (int i = 0; i < 3; ++i)
      for (int j = i + 1; j < 3; ++j)
        CHECK((Tip(q, i) - Tip(q, j)).norm() ==
              Approx((Tip(grasp.q0(), i) - Tip(grasp.q0(), j)).norm()).margin(3e-4));
    const ObjectPose seen = grasp.VirtualFramePose(q);
    CHECK((seen - d.poses.row(r).transpose()).norm() < 1e-12);
    travelled = std::max(travelled, (seen.head<3>() - d.poses.row(0).transpose().head<3>()).norm());
  }
  // 3 s at a few cm/s: the object has moved by millimetres at least.
  CHECK(travelled > 1e-3);
}

TEST_CASE("the contact cone: the start is held in any cone, a turned object only in a wide one") {
  const auto hand = AllegroThreeFingerHand();
  const Vector q0 = AllegroPreGraspPose(*hand);
  const HeldObjectKinematics narrow(hand, AllegroGraspTips(), q0, 0.05);
  const HeldObjectKinematics wide(hand, AllegroGraspTips(), q0, 3.141592653589793);
  const ObjectPose start = wide.VirtualFramePose(q0);
  Vector q = q0;
  CHECK(narrow.Reach(start, &q));  // at q0 each pad faces the object's normal exactly
  // Turned by 0.2 rad about the centroid (reached in ten steps, as a demonstrator turns it):
  // every normal turns by 0.2 rad with the object, and a fingertip can follow a 3-D turn only
  // with the one joint its position leaves free.
  ObjectPose turned = start;
  q = q0;
  for (int step = 1; step <= 10; ++step) {
    turned.tail<3>() = Eigen::Vector3d(0.0, 0.0, 0.02 * step);
    REQUIRE(wide.Reach(turned, &q));
  }
  CHECK_FALSE(narrow.Reach(turned, &q));
  CHECK_THROWS_WITH(HeldObjectKinematics(hand, AllegroGraspTips(), q0, 0.0),
                    Catch::Contains("contact_cone must lie in (0, pi]"));
}
