// RobotModel (plants/robots) against independent truths: the two-link planar arm's closed-form
// M, C qd and g; finite differences of the forward kinematics for every robot's Jacobians; the
// LWR's forward kinematics computed by hand from its published offsets; KDL's own solvers
// (ChainDynParam, TreeIdSolver_RNE: different algorithms over KDL's own joint model) for the
// LWR and the hand-on-arm tree; and malformed descriptions, refused with what to fix.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>
#include <random>
#include <tuple>

#include "plants/robots/robot_model.h"
#include "plants/robots/robot_model_impl.h"
#include "robots_test_models.h"

using namespace handsim;
using handsim_test::TwoLinkArm;

namespace {

const RobotModel& Lwr() {
  static const RobotModel m = RobotModel::FromUrdfFile(RobotModelPath("kuka_lwr4.urdf"));
  return m;
}
const RobotModel& Allegro() {
  static const RobotModel m = RobotModel::FromUrdfFile(RobotModelPath("allegro_hand_right.urdf"));
  return m;
}
const RobotModel& Wam() {
  static const RobotModel m = RobotModel::FromUrdfFile(RobotModelPath("barrett_wam7.urdf"));
  return m;
}
const RobotModel& Clash() {
  static const RobotModel m = RobotModel::FromUrdfFile(RobotModelPath("clash_like_hand.urdf"));
  return m;
}
// The CLASH-like hand on the LWR (paper 001's set-up).
const RobotModel& LwrWithClash() {
  static const RobotModel m = Lwr().WithMounted(Clash(), "lwr_flange");
  return m;
}
// The Allegro hand on the LWR's flange, its palm 2 cm out along the flange's z.
const RobotModel& LwrWithAllegro() {
  static const RobotModel m = [] {
    Eigen::Matrix4d offset = Eigen::Matrix4d::Identity();
    offset(2, 3) = 0.02;
    return Lwr().WithMounted(Allegro(), "lwr_flange", offset);
  }();
  return m;
}

Vector RandomWithinLimits(const RobotModel& m, std::mt19937& rng) {
  Vector q(m.num_joints());
  for (int i = 0; i < q.size(); ++i) {
    const double lo = std::max(m.lower_limits()[i], -3.0), hi = std::min(m.upper_limits()[i], 3.0);
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

Eigen::Matrix3d Rot(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// The exception `f` throws, or "" if none.
template <class F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("the two-link planar arm's M, C qd and g equal the closed form") {
  const TwoLinkArm arm;
  const RobotModel model = RobotModel::FromUrdfString(arm.Urdf(), "two_link");
  REQUIRE(model.num_joints() == 2);
  const double g0 = 9.81;
  for (const auto& [q1, q2, qd1, qd2] : std::vector<std::array<double, 4>>{
           {0.0, 0.0, 0.0, 0.0}, {0.3, -1.1, 2.0, -0.7}, {-2.2, 2.5, -1.3, 3.1}}) {
    INFO("q = " << q1 << ", " << q2 << ", qd = " << qd1 << ", " << qd2);
    const Vector q = Eigen::Vector2d(q1, q2), qd = Eigen::Vector2d(qd1, qd2);
    CHECK((model.MassMatrix(q) - arm.M(q2)).norm() < 1e-12);
    CHECK((model.CoriolisTimesQd(q, qd) - arm.CoriolisTimesQd(q2, qd1, qd2)).norm() < 1e-12);
    CHECK((model.GravityTorque(q, Eigen::Vector3d(0, -g0, 0)) - arm.Gravity(q1, q2, g0)).norm() <
          1e-12);
    // Inverse dynamics: M qdd + C qd + g.
    RobotEvaluation e = model.MakeEvaluation();
    const Eigen::Vector2d qdd(0.7, -1.9);
    Eigen::Vector2d tau;
    model.InverseDynamics(q.data(), qd.data(), qdd.data(), Eigen::Vector3d(0, -g0, 0), &e,
                          tau.data());
    const Vector expected =
        arm.M(q2) * qdd + arm.CoriolisTimesQd(q2, qd1, qd2) + arm.Gravity(q1, q2, g0);
    CHECK((tau - expected).norm() < 1e-12);
    // The tip, by trigonometry.
    const Eigen::Matrix4d T = model.FramePose(q, "tip");
    CHECK(T(0, 3) == Approx(arm.l1 * std::cos(q1) + arm.l2 * std::cos(q1 + q2)).margin(1e-14));
    CHECK(T(1, 3) == Approx(arm.l1 * std::sin(q1) + arm.l2 * std::sin(q1 + q2)).margin(1e-14));
  }
}

TEST_CASE("the LWR's forward kinematics equal a hand computation from its offsets") {
  const RobotModel& lwr = Lwr();
  REQUIRE(lwr.num_joints() == 7);
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ(), y = Eigen::Vector3d::UnitY();
  // Published layout: shoulder 0.3105 m above the base, upper arm 0.400 m, forearm 0.390 m,
  // flange 0.078 m beyond the wrist; axes z, -y, z, y, z, -y, z, all on the arm's line at q = 0.
  auto hand = [&](const Vector& q) {
    const double d[4] = {0.3105, 0.400, 0.390, 0.078};
    const Eigen::Vector3d axes[7] = {z, -y, z, y, z, -y, z};
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    R = R * Rot(axes[0], q[0]);
    p += R * (d[0] * z);
    R = R * Rot(axes[1], q[1]) * Rot(axes[2], q[2]);
    p += R * (d[1] * z);
    R = R * Rot(axes[3], q[3]) * Rot(axes[4], q[4]);
    p += R * (d[2] * z);
    R = R * Rot(axes[5], q[5]) * Rot(axes[6], q[6]);
    p += R * (d[3] * z);
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topLeftCorner<3, 3>() = R;
    T.topRightCorner<3, 1>() = p;
    return T;
  };
  Vector q = Vector::Zero(7);
  CHECK((lwr.FramePose(q, "lwr_flange").topRightCorner<3, 1>() -
         Eigen::Vector3d(0, 0, 0.3105 + 0.4 + 0.39 + 0.078))
            .norm() < 1e-12);
  // Joint 2 at +90 deg about -y lays the arm along -x at the shoulder's height.
  q[1] = M_PI / 2;
  CHECK((lwr.FramePose(q, "lwr_flange").topRightCorner<3, 1>() -
         Eigen::Vector3d(-(0.4 + 0.39 + 0.078), 0, 0.3105))
            .norm() < 1e-12);
  std::mt19937 rng(7);
  for (int k = 0; k < 5; ++k) {
    q = RandomWithinLimits(lwr, rng);
    INFO("q = " << q.transpose());
    CHECK((lwr.FramePose(q, "lwr_flange") - hand(q)).norm() < 1e-12);
  }
}

TEST_CASE("every robot's frame Jacobians equal finite differences of its forward kinematics") {
  const TwoLinkArm arm;
  const RobotModel two_link = RobotModel::FromUrdfString(arm.Urdf(), "two_link");
  struct Case {
    const RobotModel* model;
    std::vector<std::string> frames;
  };
  const std::vector<Case> cases = {
      {&two_link, {"tip", "link2"}},
      {&Lwr(), {"lwr_flange", "lwr_link_4"}},
      {&Allegro(), {"index_tip", "middle_tip", "ring_tip", "thumb_tip"}},
      {&LwrWithAllegro(), {"index_tip", "thumb_tip", "palm"}},
      {&Wam(), {"wam_flange", "wam_link_4"}},
      {&Clash(), {"index_a_tip", "index_b_tip", "thumb_tip"}},
      {&LwrWithClash(), {"thumb_tip", "index_b_tip"}}};
  std::mt19937 rng(3);
  for (const Case& c : cases) {
    for (int trial = 0; trial < 3; ++trial) {
      const Vector q = RandomWithinLimits(*c.model, rng);
      for (const std::string& frame : c.frames) {
        INFO(c.model->name() << " frame " << frame << " q = " << q.transpose());
        const Matrix J = c.model->FrameJacobian(q, frame);
        const double h = 1e-6;
        Matrix fd(6, q.size());
        for (int j = 0; j < q.size(); ++j) {
          Vector qp = q, qm = q;
          qp[j] += h;
          qm[j] -= h;
          const Eigen::Matrix4d Tp = c.model->FramePose(qp, frame);
          const Eigen::Matrix4d Tm = c.model->FramePose(qm, frame);
          fd.block<3, 1>(0, j) = (Tp.topRightCorner<3, 1>() - Tm.topRightCorner<3, 1>()) / (2 * h);
          // Angular: the rotation from Tm to Tp, in base axes, per unit of q.
          const Eigen::AngleAxisd w(
              Eigen::Matrix3d(Tp.topLeftCorner<3, 3>() * Tm.topLeftCorner<3, 3>().transpose()));
          fd.block<3, 1>(3, j) = w.axis() * w.angle() / (2 * h);
        }
        CHECK((J - fd).cwiseAbs().maxCoeff() < 1e-7);
      }
    }
  }
}

TEST_CASE("the WAM's forward kinematics equal the product of its Denavit-Hartenberg transforms") {
  const RobotModel& wam = Wam();
  REQUIRE(wam.num_joints() == 7);
  // Barrett's standard DH table (a, alpha, d); theta_i = q_i.
  const double a[7] = {0, 0, 0.045, -0.045, 0, 0, 0};
  const double alpha[7] = {-M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, 0};
  const double d[7] = {0, 0, 0.55, 0, 0.3, 0, 0.06};
  auto dh = [&](const Vector& q) {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    for (int i = 0; i < 7; ++i) {
      const double ct = std::cos(q[i]), st = std::sin(q[i]);
      const double ca = std::cos(alpha[i]), sa = std::sin(alpha[i]);
      Eigen::Matrix4d A;
      A << ct, -st * ca, st * sa, a[i] * ct, st, ct * ca, -ct * sa, a[i] * st, 0, sa, ca, d[i], 0,
          0, 0, 1;
      T = T * A;
    }
    return T;
  };
  std::mt19937 rng(17);
  for (int k = 0; k < 5; ++k) {
    const Vector q = k == 0 ? Vector::Zero(7) : RandomWithinLimits(wam, rng);
    INFO("q = " << q.transpose());
    CHECK((wam.FramePose(q, "wam_flange") - dh(q)).norm() < 1e-12);
  }
}

TEST_CASE("the LWR's and the WAM's M, C qd and g equal KDL's ChainDynParam") {
  for (const auto& [robot, base, tip] :
       std::vector<std::tuple<const RobotModel*, std::string, std::string>>{
           {&Lwr(), "lwr_base", "lwr_flange"}, {&Wam(), "wam_base", "wam_flange"}}) {
    INFO(robot->name());
    const RobotModel& lwr = *robot;
    KDL::Chain chain;
    REQUIRE(lwr.impl().tree.getChain(base, tip, chain));
    REQUIRE(chain.getNrOfJoints() == 7);
    const KDL::Vector g(0.3, -1.2, -9.7);
    KDL::ChainDynParam dyn(chain, g);
    std::mt19937 rng(11);
    for (int trial = 0; trial < 4; ++trial) {
      const Vector q = RandomWithinLimits(lwr, rng);
      const Vector qd = Vector::Random(7) * 2;
      KDL::JntArray kq(7), kqd(7), kc(7), kg(7);
      kq.data = q;
      kqd.data = qd;
      KDL::JntSpaceInertiaMatrix kM(7);
      dyn.JntToMass(kq, kM);
      dyn.JntToCoriolis(kq, kqd, kc);
      dyn.JntToGravity(kq, kg);
      INFO("q = " << q.transpose());
      CHECK((lwr.MassMatrix(q) - kM.data).norm() < 1e-12);
      CHECK((lwr.CoriolisTimesQd(q, qd) - kc.data).norm() < 1e-11);
      CHECK((lwr.GravityTorque(q, Eigen::Vector3d(g.x(), g.y(), g.z())) - kg.data).norm() < 1e-11);
      // The allocation-free g(q) of the gravity compensator (subtree masses and centres of mass).
      RobotEvaluation scratch = lwr.MakeEvaluation();
      Vector held(7);
      lwr.GravityTorque(q.data(), Eigen::Vector3d(g.x(), g.y(), g.z()), &scratch, held.data());
      CHECK((held - kg.data).norm() < 1e-11);
      // And a different FK solver of KDL's.
      KDL::ChainFkSolverPos_recursive fk(chain);
      KDL::Frame flange;
      fk.JntToCart(kq, flange);
      const Eigen::Matrix4d T = lwr.FramePose(q, tip);
      for (int r = 0; r < 3; ++r) CHECK(T(r, 3) == Approx(flange.p(r)).margin(1e-13));
    }
  }
}

TEST_CASE("the hand on the arm: M qdd + C qd + g equals KDL's tree Newton-Euler") {
  for (const RobotModel* model : {&Allegro(), &LwrWithAllegro(), &Clash(), &LwrWithClash()}) {
    INFO(model->name());
    const KDL::Tree& tree = model->impl().tree;
    const int n = model->num_joints();
    REQUIRE(static_cast<int>(tree.getNrOfJoints()) == n);
    // KDL numbers the tree's joints its own way (q_nr): map them by name.
    std::vector<int> kdl_index(n);
    for (const auto& [name, element] : tree.getSegments()) {
      const KDL::Segment& s = GetTreeElementSegment(element);
      if (s.getJoint().getType() != KDL::Joint::None)
        kdl_index[model->JointIndex(s.getJoint().getName())] = GetTreeElementQNr(element);
    }
    const Eigen::Vector3d g(0.5, 2.0, -9.81);
    KDL::TreeIdSolver_RNE rne(tree, KDL::Vector(g[0], g[1], g[2]));
    std::mt19937 rng(5);
    for (int trial = 0; trial < 3; ++trial) {
      const Vector q = RandomWithinLimits(*model, rng);
      const Vector qd = Vector::Random(n), qdd = Vector::Random(n) * 3;
      KDL::JntArray kq(n), kqd(n), kqdd(n), ktau(n);
      for (int i = 0; i < n; ++i) {
        kq(kdl_index[i]) = q[i];
        kqd(kdl_index[i]) = qd[i];
        kqdd(kdl_index[i]) = qdd[i];
      }
      REQUIRE(rne.CartToJnt(kq, kqd, kqdd, KDL::WrenchMap(), ktau) >= 0);
      const Vector ours =
          model->MassMatrix(q) * qdd + model->CoriolisTimesQd(q, qd) + model->GravityTorque(q, g);
      for (int i = 0; i < n; ++i) CHECK(ours[i] == Approx(ktau(kdl_index[i])).margin(1e-11));
      // At rest the same solver gives g(q), which the allocation-free GravityTorque must match.
      KDL::JntArray zero(n), kg(n);
      REQUIRE(rne.CartToJnt(kq, zero, zero, KDL::WrenchMap(), kg) >= 0);
      RobotEvaluation scratch = model->MakeEvaluation();
      Vector held(n);
      model->GravityTorque(q.data(), g, &scratch, held.data());
      for (int i = 0; i < n; ++i) CHECK(held[i] == Approx(kg(kdl_index[i])).margin(1e-11));
    }
  }
}

TEST_CASE("a robot with joints locked is the full robot with those joints held still") {
  // Holding joints still removes their rows and columns from M, C qd and g, and leaves every
  // frame where the full robot at those positions puts it: the hand without its ring finger,
  // and the LWR carrying the hand with the arm's wrist locked.
  for (const auto& [model, lock] :
       std::vector<std::pair<const RobotModel*, std::vector<std::string>>>{
           {&Allegro(), {"ring_joint_0", "ring_joint_1", "ring_joint_2", "ring_joint_3"}},
           {&LwrWithAllegro(), {"lwr_joint_6", "lwr_joint_7", "thumb_joint_2"}}}) {
    INFO(model->name());
    std::mt19937 rng(3);
    const Vector q = RandomWithinLimits(*model, rng);
    Vector qd = Vector::Random(model->num_joints());
    Vector at(static_cast<int>(lock.size()));
    for (std::size_t k = 0; k < lock.size(); ++k) {
      at[static_cast<int>(k)] = q[model->JointIndex(lock[k])];
      qd[model->JointIndex(lock[k])] = 0;
    }
    const RobotModel fewer = model->WithJointsLocked(lock, at);
    REQUIRE(fewer.num_joints() == model->num_joints() - static_cast<int>(lock.size()));
    std::vector<int> kept;
    for (const std::string& j : fewer.joint_names()) kept.push_back(model->JointIndex(j));
    Vector qk(fewer.num_joints()), qdk(fewer.num_joints());
    for (int i = 0; i < fewer.num_joints(); ++i) {
      qk[i] = q[kept[i]];
      qdk[i] = qd[kept[i]];
    }
    const Eigen::Vector3d g(0.2, -0.4, -9.81);
    const Matrix M = model->MassMatrix(q), Mk = fewer.MassMatrix(qk);
    const Vector c = model->CoriolisTimesQd(q, qd), ck = fewer.CoriolisTimesQd(qk, qdk);
    const Vector gq = model->GravityTorque(q, g), gk = fewer.GravityTorque(qk, g);
    for (int i = 0; i < fewer.num_joints(); ++i) {
      for (int j = 0; j < fewer.num_joints(); ++j)
        CHECK(Mk(i, j) == Approx(M(kept[i], kept[j])).margin(1e-12));
      CHECK(ck[i] == Approx(c[kept[i]]).margin(1e-11));
      CHECK(gk[i] == Approx(gq[kept[i]]).margin(1e-11));
    }
    for (const std::string& link : model->link_names())
      CHECK((fewer.FramePose(qk, link) - model->FramePose(q, link)).norm() < 1e-12);
    CHECK(fewer.total_mass() == Approx(model->total_mass()).epsilon(1e-12));
  }
  const RobotModel& hand = Allegro();
  CHECK_THROWS_WITH(hand.WithJointsLocked({"ring_joint_9"}, Vector::Zero(1)),
                    Catch::Contains("no movable joint named 'ring_joint_9'"));
  CHECK_THROWS_WITH(hand.WithJointsLocked({"ring_joint_1"}, Vector::Constant(1, 5.0)),
                    Catch::Contains("outside its limits"));
  CHECK_THROWS_WITH(hand.WithJointsLocked({"ring_joint_1", "ring_joint_1"}, Vector::Zero(2)),
                    Catch::Contains("listed twice"));
  CHECK_THROWS_WITH(hand.WithJointsLocked({"ring_joint_1"}, Vector::Zero(2)),
                    Catch::Contains("give one per joint"));
}

TEST_CASE("the shipped robots load with their joints, limits and masses") {
  const RobotModel& lwr = Lwr();
  // Issue 14's masses, which are the ISIR CAD model's rounded to 1 g (the file uses the latter).
  CHECK(lwr.total_mass() == Approx(4 * 2.303 + 1.601 + 1.493 + 0.109).epsilon(1e-4));
  CHECK(lwr.upper_limits()[1] == Approx(120 * M_PI / 180));
  CHECK(lwr.effort_limits()[0] == 176);
  CHECK(lwr.effort_limits()[6] == 38);
  const RobotModel& allegro = Allegro();
  CHECK(allegro.num_joints() == 16);
  for (int i = 0; i < 16; ++i) CHECK(allegro.effort_limits()[i] == 0.7);
  CHECK(Wam().num_joints() == 7);
  CHECK(Wam().total_mass() == Approx(10.76768767 + 3.87493756 + 1.80228141 + 2.40016804 +
                                     0.12376019 + 0.41797364 + 0.06864753));
  CHECK(Clash().num_joints() == 6);
  CHECK(LwrWithClash().num_joints() == 13);
  const RobotModel& both = LwrWithAllegro();
  CHECK(both.num_joints() == 23);
  // The palm (0.4154 kg, the hand's root) is carried by the arm once mounted.
  CHECK(both.total_mass() == Approx(lwr.total_mass() + allegro.total_mass() + 0.4154));
  CHECK(both.joint_names()[0] == "lwr_joint_1");
  // The palm sits 2 cm beyond the flange.
  Vector q = Vector::Zero(23);
  q[0] = 0.4;
  q[3] = 1.0;
  const Eigen::Matrix4d flange = both.FramePose(q, "lwr_flange");
  Eigen::Matrix4d offset = Eigen::Matrix4d::Identity();
  offset(2, 3) = 0.02;
  CHECK((both.FramePose(q, "palm") - flange * offset).norm() < 1e-12);
}

TEST_CASE("malformed robot descriptions are refused with the file, the element and the fix") {
  const TwoLinkArm arm;
  const std::string good = arm.Urdf();
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto at = s.find(from);
    REQUIRE(at != std::string::npos);
    s.replace(at, from.size(), to);
    return s;
  };
  SECTION("a missing file") {
    const std::string e = ErrorOf([] { RobotModel::FromUrdfFile("/nonexistent/arm.urdf"); });
    CHECK_THAT(e, Catch::Contains("/nonexistent/arm.urdf") && Catch::Contains("cannot open"));
    CHECK_THAT(ErrorOf([] { RobotModelPath("no_such_robot.urdf"); }),
               Catch::Contains("no_such_robot.urdf") && Catch::Contains("HANDSIM_ROBOT_MODELS"));
  }
  SECTION("an unknown joint type, read from a file") {
    const auto path = std::filesystem::temp_directory_path() / "handsim_bad_joint.urdf";
    std::ofstream(path) << with("type='continuous'", "type='hinge'");
    const std::string e = ErrorOf([&] { RobotModel::FromUrdfFile(path.string()); });
    CHECK_THAT(e, Catch::Contains(path.string()) && Catch::Contains("shoulder") &&
                      Catch::Contains("hinge") && Catch::Contains("revolute, continuous"));
    std::filesystem::remove(path);
  }
  SECTION("a floating joint") {
    const std::string e = ErrorOf(
        [&] { RobotModel::FromUrdfString(with("type='continuous'", "type='floating'"), "arm"); });
    CHECK_THAT(e, Catch::Contains("arm: joint 'shoulder'") && Catch::Contains("fixed base"));
  }
  SECTION("a moving link without inertia") {
    std::string s = good;
    const auto a = s.find("<inertial>"), b = s.find("</inertial>") + 11;
    s.erase(a, b - a);
    const std::string e = ErrorOf([&] { RobotModel::FromUrdfString(s, "arm.urdf"); });
    CHECK_THAT(e, Catch::Contains("arm.urdf: link 'link1'") && Catch::Contains("no <inertial>") &&
                      Catch::Contains("fixed joint if it is only a frame"));
  }
  SECTION("a rotational inertia that is not positive definite") {
    const std::string ixx = "ixx='" + std::to_string(0.4 * arm.I1) + "'";
    const std::string e =
        ErrorOf([&] { RobotModel::FromUrdfString(with(ixx, "ixx='-0.01'"), "arm.urdf"); });
    CHECK_THAT(e, Catch::Contains("arm.urdf: link 'link1'") &&
                      Catch::Contains("not positive definite") && Catch::Contains("moments > 0"));
    // Positive moments that no rigid body has: 0.01 + 0.012 < 0.031.
    const std::string e2 = ErrorOf([&] {
      RobotModel::FromUrdfString(
          with(ixx + " iyy='" + std::to_string(0.8 * arm.I1) + "'", "ixx='0.01' iyy='0.012'"),
          "arm.urdf");
    });
    CHECK_THAT(
        e2, Catch::Contains("link 'link1'") && Catch::Contains("add up to at least the largest"));
  }
  SECTION("a zero mass") {
    const std::string e = ErrorOf([&] {
      RobotModel::FromUrdfString(
          with("mass value='" + std::to_string(arm.m2) + "'", "mass value='0'"), "arm.urdf");
    });
    CHECK_THAT(e, Catch::Contains("link 'link2'") && Catch::Contains("mass value> > 0"));
  }
  SECTION("not XML at all") {
    const std::string e = ErrorOf([] { RobotModel::FromUrdfString("<robot name='x'><link", "x"); });
    CHECK_THAT(e, Catch::Contains("x: not a usable URDF description"));
  }
  SECTION("a frame name that does not exist") {
    const RobotModel m = RobotModel::FromUrdfString(good, "arm.urdf");
    const std::string e = ErrorOf([&] { m.FrameIndex("gripper"); });
    CHECK_THAT(
        e, Catch::Contains("arm.urdf: no link (frame) named 'gripper'") && Catch::Contains("tip"));
    CHECK_THAT(ErrorOf([&] { Lwr().WithMounted(Allegro(), "lwr_hand"); }),
               Catch::Contains("'lwr_hand'"));
    CHECK_THAT(ErrorOf([&] { Lwr().WithMounted(Lwr(), "lwr_flange"); }),
               Catch::Contains("in both robots") && Catch::Contains("prefix"));
  }
}
