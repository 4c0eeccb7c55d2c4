// Paper 001's task-oriented stiffness functions (eq 1-10) against independent truths: joint
// stiffness seen through a diagonal Jacobian and a two-link planar finger computed by hand
// (eq 5), the wrench of a force about a point and a two-contact pinch by hand (eq 1), the radius
// of the stiffness ellipsoid of a diagonal and a rotated K (eq 3), three springs in series placed
// by their distances to a goal plane (eq 6-7), the centroid of a triangle (eq 8-9), and a small
// look-up table whose optimum is found by hand (eq 10).
#include "blocks/stiffness/task_stiffness.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>
#include <vector>

using namespace handsim::stiffness;
using Catch::Contains;

namespace {

Eigen::MatrixXd Diag(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v[i++] = x;
  return v.asDiagonal();
}

// The two-link planar finger (links 0.1 m, in the xy plane) at q = (0, pi/2): tip at (0.1, 0.1).
// J = [-l1 s1 - l2 s12, -l2 s12; l1 c1 + l2 c12, l2 c12; 0, 0] = [-0.1 -0.1; 0.1 0; 0 0].
Eigen::MatrixXd PlanarFingerJacobian() {
  Eigen::MatrixXd J(3, 2);
  J << -0.1, -0.1, 0.1, 0, 0, 0;
  return J;
}

}  // namespace

TEST_CASE("EndpointStiffness: a diagonal Jacobian scales each joint stiffness by 1/J_ii^2",
          "[task_stiffness]") {
  // Eq 5: joint i moves the tip J_ii m/rad along axis i, so k_Cart,i = k_q,i / J_ii^2.
  const Eigen::MatrixXd J = Diag({0.1, 0.05, 0.2});
  const Eigen::Matrix3d K = EndpointStiffness(J, Diag({2, 3, 4}));
  const Eigen::Matrix3d expected = Eigen::Vector3d(200, 1200, 100).asDiagonal();
  CHECK((K - expected).norm() < 1e-9);
}

TEST_CASE("EndpointStiffness: two-link planar finger by hand, zero out of its plane",
          "[task_stiffness]") {
  // K_q = diag(2, 1) N m/rad. In the plane J2 is invertible: K = J2^-T K_q J2^-1 with
  // J2^-1 = [0 10; -10 -10], giving [100 100; 100 300] N/m. The finger cannot move along z:
  // zero stiffness there (the pseudo-inverse on range J), not infinite.
  const Eigen::Matrix3d K = EndpointStiffness(PlanarFingerJacobian(), Diag({2, 1}));
  Eigen::Matrix3d expected;
  expected << 100, 100, 0, 100, 300, 0, 0, 0, 0;
  CHECK((K - expected).norm() < 1e-8);
}

TEST_CASE("EndpointStiffness: one-joint finger, stiffness only along its line of motion",
          "[task_stiffness]") {
  // J = (0, 0.05, 0) m/rad, k_q = 5 N m/rad: k = 5 / 0.05^2 = 2000 N/m along y, zero elsewhere.
  Eigen::MatrixXd J(3, 1);
  J << 0, 0.05, 0;
  const Eigen::Matrix3d K = EndpointStiffness(J, Diag({5}));
  Eigen::Matrix3d expected = Eigen::Matrix3d::Zero();
  expected(1, 1) = 2000;
  CHECK((K - expected).norm() < 1e-8);
}

TEST_CASE("EndpointStiffness: bad arguments name what to fix", "[task_stiffness]") {
  CHECK_THROWS_WITH(EndpointStiffness(Eigen::MatrixXd::Identity(2, 2), Diag({1, 1})),
                    Contains("3 x m"));
  CHECK_THROWS_WITH(EndpointStiffness(PlanarFingerJacobian(), Diag({1, 1, 1})),
                    Contains("must be 2 x 2"));
  CHECK_THROWS_WITH(EndpointStiffness(PlanarFingerJacobian(), Diag({1, -1})),
                    Contains("positive definite"));
  Eigen::MatrixXd asymmetric(2, 2);
  asymmetric << 1, 0.5, 0, 1;
  CHECK_THROWS_WITH(EndpointStiffness(PlanarFingerJacobian(), asymmetric), Contains("symmetric"));
  CHECK_THROWS_AS(EndpointStiffness(PlanarFingerJacobian(), Diag({1, 1}) * NAN),
                  std::invalid_argument);
}

TEST_CASE("HardFingerGraspMatrix: a force at a contact makes its moment about the centre",
          "[task_stiffness]") {
  // Force (0, 2, 0) N at (0.1, 0, 0) m about the origin: moment r x f = (0, 0, 0.2) N m.
  const std::vector<Eigen::Vector3d> contacts = {{0.1, 0, 0}, {0, 0.3, 0}};
  const Eigen::MatrixXd G = HardFingerGraspMatrix(contacts, Eigen::Vector3d::Zero());
  REQUIRE(G.rows() == 6);
  REQUIRE(G.cols() == 6);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(6);
  f[1] = 2;
  Eigen::VectorXd expected(6);
  expected << 0, 2, 0, 0, 0, 0.2;
  CHECK((G * f - expected).norm() < 1e-12);
  // Force (1, 0, 0) N at (0, 0.3, 0) about the centre (0, 0.1, 0): r = (0, 0.2, 0),
  // r x f = (0, 0, -0.2) N m.
  const Eigen::MatrixXd G2 = HardFingerGraspMatrix(contacts, Eigen::Vector3d(0, 0.1, 0));
  Eigen::VectorXd f2 = Eigen::VectorXd::Zero(6);
  f2[3] = 1;
  expected << 1, 0, 0, 0, 0, -0.2;
  CHECK((G2 * f2 - expected).norm() < 1e-12);
  CHECK_THROWS_WITH(HardFingerGraspMatrix({}, Eigen::Vector3d::Zero()), Contains("no contact"));
}

TEST_CASE("HardFingerGraspStiffness: a two-contact pinch by hand", "[task_stiffness]") {
  // Contacts at centre +- (a, 0, 0), each an isotropic spring k. Translation: 2k on every axis.
  // Rotation theta about y (or z) moves each contact a theta across the line: each spring gives
  // a moment k a^2 theta, 2 k a^2 in all; rotation about x (the line of the contacts) moves
  // neither contact: 0. The +-a offsets cancel the translation-rotation coupling.
  const double a = 0.04, k = 500;
  const Eigen::Vector3d c(0.3, -0.1, 0.2);
  const std::vector<Eigen::Vector3d> contacts = {c + Eigen::Vector3d(a, 0, 0),
                                                 c - Eigen::Vector3d(a, 0, 0)};
  const Eigen::Matrix3d Ki = k * Eigen::Matrix3d::Identity();
  const auto K = HardFingerGraspStiffness(contacts, c, BlockDiagonalContactStiffness({Ki, Ki}));
  Eigen::Matrix<double, 6, 1> diagonal;
  diagonal << 2 * k, 2 * k, 2 * k, 0, 2 * k * a * a, 2 * k * a * a;
  CHECK((K - Eigen::Matrix<double, 6, 6>(diagonal.asDiagonal())).norm() < 1e-9);
  CHECK_THROWS_WITH(HardFingerGraspStiffness(contacts, c, Eigen::MatrixXd::Identity(3, 3)),
                    Contains("must be 6 x 6"));
}

TEST_CASE("TransmissionRatio: the axis stiffness for a diagonal K", "[task_stiffness]") {
  const Eigen::Matrix3d K = Eigen::Vector3d(100, 400, 900).asDiagonal();
  CHECK(TransmissionRatio(K, Eigen::Vector3d::UnitX()) == Approx(100));
  CHECK(TransmissionRatio(K, Eigen::Vector3d::UnitY()) == Approx(400));
  CHECK(TransmissionRatio(K, -3 * Eigen::Vector3d::UnitZ()) == Approx(900));  // length ignored
  CHECK_THROWS_WITH(TransmissionRatio(K, Eigen::Vector3d::Zero()), Contains("zero"));
  CHECK_THROWS_WITH(TransmissionRatio(-K, Eigen::Vector3d::UnitX()),
                    Contains("positive semi-definite"));
}

TEST_CASE("TransmissionRatio: the radius of a rotated stiffness ellipsoid", "[task_stiffness]") {
  // K = R diag(100, 400, 900) R^T, R = 30 deg about z. Along R e1 (an eigenvector): 100.
  // Along the world x axis: R^T x = (c, -s, 0), K^-1 x = R (c/100, -s/400, 0), whose length is
  // sqrt(0.75/1e4 + 0.25/1.6e5) = 8.75e-3 m/N, so sigma = 1 / 8.75e-3 = 800/7 N/m. (The
  // directional stiffness x^T K x would give 175 and (x^T K^-1 x)^-1/2 about 11.09: neither.)
  const double angle = M_PI / 6;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d K = R * Eigen::Vector3d(100, 400, 900).asDiagonal() * R.transpose();
  CHECK(TransmissionRatio(K, R.col(0)) == Approx(100));
  CHECK(TransmissionRatio(K, R.col(1)) == Approx(400));
  CHECK(TransmissionRatio(K, Eigen::Vector3d::UnitX()) == Approx(800.0 / 7));
}

TEST_CASE("TransmissionRatio: a planar finger pushes in its plane only", "[task_stiffness]") {
  // K = [100 100; 100 300] in xy: K^-1 = [0.015 -0.005; -0.005 0.005], |K^-1 x| = 0.005 sqrt 10,
  // sigma = 200 / sqrt 10 N/m. Any direction leaving the plane: 0.
  const Eigen::MatrixXd J = PlanarFingerJacobian();
  const Eigen::MatrixXd Kq = Diag({2, 1});
  CHECK(FingerTransmissionRatio(J, Kq, Eigen::Vector3d::UnitX()) == Approx(200 / std::sqrt(10)));
  CHECK(FingerTransmissionRatio(J, Kq, Eigen::Vector3d::UnitZ()) == 0);
  CHECK(FingerTransmissionRatio(J, Kq, Eigen::Vector3d(1, 0, 1)) == 0);
}

TEST_CASE("FingerTransmissionRange and DesiredTransmissionRatio", "[task_stiffness]") {
  // J = diag(0.1) m/rad: K_Cart = K_q / 0.01. Along x: k_min = 1 -> 100, k_max = 10 -> 1000 N/m.
  const Eigen::MatrixXd J = 0.1 * Eigen::MatrixXd::Identity(3, 3);
  const Eigen::MatrixXd Kmin = Diag({1, 2, 3}), Kmax = Diag({10, 20, 30});
  const TransmissionRange range = FingerTransmissionRange(J, Kmin, Kmax, Eigen::Vector3d::UnitX());
  CHECK(range.sigma_min == Approx(100));
  CHECK(range.sigma_max == Approx(1000));
  // sigma_des = 100 + 0.06 (1000 - 100) = 154 N/m.
  CHECK(DesiredTransmissionRatio(range, 0.06) == Approx(154));
  CHECK(DesiredTransmissionRatio(range, 0) == Approx(100));
  CHECK(DesiredTransmissionRatio(range, 1) == Approx(1000));
  CHECK_THROWS_WITH(FingerTransmissionRange(J, Kmax, Kmin, Eigen::Vector3d::UnitX()),
                    Contains("swapped"));
  CHECK_THROWS_WITH(DesiredTransmissionRatio(range, -0.1), Contains("K%"));
}

TEST_CASE("Finger roles: three fingers in series by their distances to the goal plane",
          "[task_stiffness]") {
  // Fingertips about a virtual object at o, z offsets 0.03, -0.05, 0.02 m; x_ref = (0, 0, 0.07):
  // the goal plane is z = o_z + 0.07, so delta = (-0.04, -0.12, -0.05) m. K_i = c delta_i with
  // sum 1/K_i = 1/0.3: sum 1/delta = -25 - 25/3 - 20 = -160/3, c = 0.3 * -160/3 = -16, so
  // K = (0.64, 1.92, 0.8); check: 1/0.64 + 1/1.92 + 1/0.8 = 10/3.
  const Eigen::Vector3d o(0.5, -0.2, 1.0);
  const std::vector<Eigen::Vector3d> tips = {o + Eigen::Vector3d(0.02, 0.01, 0.03),
                                             o + Eigen::Vector3d(-0.03, 0, -0.05),
                                             o + Eigen::Vector3d(0.01, -0.01, 0.02)};
  const Eigen::Vector3d x_ref(0, 0, 0.07);
  const Eigen::VectorXd delta = GoalPlaneDistances(tips, x_ref);
  CHECK(delta[0] == Approx(-0.04));
  CHECK(delta[1] == Approx(-0.12));
  CHECK(delta[2] == Approx(-0.05));
  const FingerRoles roles = AssignFingerRoles(tips, x_ref, 0.3);
  CHECK(roles.behaviour[0] == Approx(0.64));
  CHECK(roles.behaviour[1] == Approx(1.92));
  CHECK(roles.behaviour[2] == Approx(0.8));

  // Fingers 0 and 2 coupled (the index fingers): delta_index = 2 (0.04)(0.05)/(-0.09) = -2/45 m;
  // sum 1/delta = 2 (-22.5) - 25/3 = -160/3 again, c = -16: K_index = 16 * 2/45 = 32/45,
  // K_thumb = 1.92; check: 2 * 45/32 + 1/1.92 = 10/3.
  const FingerRoles coupled = AssignFingerRoles(tips, x_ref, 0.3, std::make_pair(0, 2));
  CHECK(coupled.distance[0] == Approx(-2.0 / 45));
  CHECK(coupled.distance[2] == Approx(-2.0 / 45));
  CHECK(coupled.behaviour[0] == Approx(32.0 / 45));
  CHECK(coupled.behaviour[2] == Approx(32.0 / 45));
  CHECK(coupled.behaviour[1] == Approx(1.92));
  CHECK_THROWS_WITH(AssignFingerRoles(tips, x_ref, 0.3, std::make_pair(0, 3)),
                    Contains("out of range"));
  CHECK_THROWS_WITH(GoalPlaneDistances(tips, Eigen::Vector3d::Zero()), Contains("zero"));
}

TEST_CASE("Finger roles: a finger on the goal plane takes no part (footnote 2)",
          "[task_stiffness]") {
  // delta = (-0.04, -0.12, 0): the first two in series make 0.3: sum 1/delta = -25 - 25/3 =
  // -100/3, c = -10, K = (0.4, 1.2, 0); check 1/0.4 + 1/1.2 = 10/3.
  Eigen::VectorXd delta(3);
  delta << -0.04, -0.12, 0;
  const Eigen::VectorXd K = FingerTaskBehaviours(delta, 0.3);
  CHECK(K[0] == Approx(0.4));
  CHECK(K[1] == Approx(1.2));
  CHECK(K[2] == 0);
  CHECK(CoupledFingerDistance(0.04, 0.06) == Approx(0.048));  // 2 * 0.0024 / 0.1
  CHECK_THROWS_WITH(CoupledFingerDistance(0.04, -0.04), Contains("undefined"));
  delta << -0.04, 0.12, -0.01;
  CHECK_THROWS_WITH(FingerTaskBehaviours(delta, 0.3), Contains("between the fingers"));
  CHECK_THROWS_WITH(FingerTaskBehaviours(Eigen::VectorXd::Zero(3), 0.3), Contains("goal plane"));
}

TEST_CASE("Virtual object frame and internal stiffness on a triangle", "[task_stiffness]") {
  // Triangle (0,0,0), (0.06,0,0), (0,0.03,0): centroid (0.02, 0.01, 0).
  const std::vector<Eigen::Vector3d> tips = {{0, 0, 0}, {0.06, 0, 0}, {0, 0.03, 0}};
  CHECK((VirtualObjectPosition(tips) - Eigen::Vector3d(0.02, 0.01, 0)).norm() < 1e-15);
  const std::vector<Eigen::Vector3d> d = GraspDirections(tips);
  REQUIRE(d.size() == 3);
  CHECK((d[0] - Eigen::Vector3d(0.02, 0.01, 0)).norm() < 1e-15);
  CHECK((d[1] - Eigen::Vector3d(-0.04, 0.01, 0)).norm() < 1e-15);
  CHECK((d[2] - Eigen::Vector3d(0.02, -0.02, 0)).norm() < 1e-15);
  CHECK(InternalBehaviourPerFinger(0.3, 3) == Approx(0.1));
  CHECK_THROWS_WITH(InternalBehaviourPerFinger(0.3, 0), Contains("number of fingers"));
  CHECK_THROWS_WITH(VirtualObjectPosition({}), Contains("no fingertip"));
}

TEST_CASE("ChooseFromStiffnessTable: the optimum of a small table by hand", "[task_stiffness]") {
  // J = identity [m/rad], so K_Cart = K_q numerically; task along x, grasp along y, so
  // sigma_task = k_x and sigma_grasp = k_y of the entry. Entries A = (100, 100, 100),
  // B = (300, 100, 100), C = (200, 300, 100).
  const std::vector<std::vector<Eigen::MatrixXd>> table = {
      {Diag({100, 100, 100}), Diag({100, 100, 100}), Diag({100, 100, 100})},
      {Diag({300, 100, 100}), Diag({300, 100, 100}), Diag({300, 100, 100})},
      {Diag({200, 300, 100}), Diag({200, 300, 100}), Diag({200, 300, 100})}};
  auto goal = [](double task, double grasp) {
    FingerStiffnessGoal g;
    g.jacobian = Eigen::MatrixXd::Identity(3, 3);
    g.task_direction = Eigen::Vector3d::UnitX();
    g.grasp_direction = Eigen::Vector3d(0, -0.02, 0);
    g.desired_task_ratio = task;
    g.desired_grasp_ratio = grasp;
    return g;
  };
  // Finger 0 wants (250, 280): costs A 150+180, B 50+180, C 50+20 -> C (70).
  // Finger 1 wants (300, 100): A 200, B 0, C 100+200 -> B (0).
  // Finger 2 wants (200, 250): A 100+150, B 100+150, C 0+50 -> C (50).
  const std::vector<FingerStiffnessGoal> fingers = {goal(250, 280), goal(300, 100), goal(200, 250)};
  const StiffnessTableChoice alone = ChooseFromStiffnessTable(fingers, table);
  CHECK(alone.entry == std::vector<int>{2, 1, 2});
  CHECK(alone.cost[0] == Approx(70));
  CHECK(alone.cost[1] == Approx(0).margin(1e-9));
  CHECK(alone.cost[2] == Approx(50));
  CHECK(alone.task_ratio[0] == Approx(200));
  CHECK(alone.grasp_ratio[0] == Approx(300));

  // Fingers 1 and 2 coupled: sums A 200+250 = 450, B 0+250 = 250, C 300+50 = 350 -> B for both.
  const StiffnessTableChoice coupled =
      ChooseFromStiffnessTable(fingers, table, std::make_pair(1, 2));
  CHECK(coupled.entry == std::vector<int>{2, 1, 1});
  CHECK(coupled.cost[2] == Approx(250));

  CHECK_THROWS_WITH(ChooseFromStiffnessTable(fingers, {{Diag({1, 1, 1})}}),
                    Contains("1 joint stiffness matrices but there are 3 fingers"));
  CHECK_THROWS_WITH(ChooseFromStiffnessTable(fingers, {}), Contains("empty"));
  std::vector<std::vector<Eigen::MatrixXd>> not_spd = table;
  not_spd[1][2] = Diag({300, -100, 100});
  CHECK_THROWS_WITH(ChooseFromStiffnessTable(fingers, not_spd),
                    Contains("table entry 1, finger 2") && Contains("positive definite"));
  std::vector<FingerStiffnessGoal> bad = fingers;
  bad[0].grasp_direction.setZero();
  CHECK_THROWS_WITH(ChooseFromStiffnessTable(bad, table), Contains("non-zero"));
}

TEST_CASE("StiffnessTableFromSettings: a linear map of the setting s", "[task_stiffness]") {
  const auto table = StiffnessTableFromSettings({0, 0.5, 1}, {Diag({1, 2})}, {Diag({3, 6})});
  REQUIRE(table.size() == 3);
  CHECK((table[0][0] - Diag({1, 2})).norm() < 1e-15);
  CHECK((table[1][0] - Diag({2, 4})).norm() < 1e-15);
  CHECK((table[2][0] - Diag({3, 6})).norm() < 1e-15);
  CHECK_THROWS_WITH(StiffnessTableFromSettings({1.5}, {Diag({1, 2})}, {Diag({3, 6})}),
                    Contains("[0, 1]"));
  CHECK_THROWS_WITH(StiffnessTableFromSettings({0.5}, {Diag({1, 2})}, {}),
                    Contains("one minimum and one maximum"));
}
