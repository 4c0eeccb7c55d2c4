// Paper 004's pouring task (diagrams/paper004/pouring): the task's poses against their geometry,
// the learned reach against its convergence, the taught default against eq 8 at the wiggle's
// variance, the teaching samples against eq 11-12 at the grip's distance, the regression against
// its data and its default, and the autonomous runs against the task's measures and the statics
// of a push (F / K).
#include "diagrams/paper004/pouring.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "diagrams/registry.h"
#include "diagrams/run.h"
#include "learning/cholesky_stiffness.h"
#include "learning/gmr.h"

using namespace handsim;

namespace {

constexpr double kPi = std::numbers::pi;

// |H(f)|^2 of the interface's default band-pass (0.5-10 Hz, Butterworth of order 4 per edge,
// bilinear with pre-warped edges, 2 ms): 1 / (1 + (w_l / w)^8) / (1 + (w / w_h)^8), w = tan(pi f
// T).
double GainSquared(double f) {
  const auto w = [](double hz) { return std::tan(kPi * hz * 0.002); };
  return 1 / (1 + std::pow(w(0.5) / w(f), 8)) / (1 + std::pow(w(f) / w(10.0), 8));
}

// Eq 8 (errata): k_max below lambda_low, linear to k_min at lambda_high.
double Eq8(double variance) {
  const double lo = 5, hi = 40;
  if (variance <= lo) return 1000;
  if (variance >= hi) return 70;
  return 1000 - (1000 - 70) * (variance - lo) / (hi - lo);
}

Eigen::Matrix3d Stiffness(const SignalLog& log, int row) {
  Eigen::Matrix3d K;
  for (int i = 0; i < 9; ++i)
    K.data()[i] = log.Column("stiffness[" + std::to_string(i) + "]")[static_cast<std::size_t>(row)];
  return K;
}

int RowAt(const SignalLog& log, double t) {
  int row = 0;
  while (row + 1 < log.rows() && log.times[static_cast<std::size_t>(row)] < t) ++row;
  return row;
}

Eigen::Vector3d Logged3(const SignalLog& log, const std::string& name, int row) {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i)
    v[i] = log.Column(name + "[" + std::to_string(i) + "]")[static_cast<std::size_t>(row)];
  return v;
}

}  // namespace

TEST_CASE("the pouring task's start poses hold the bottle upright at the starts, within limits") {
  const PouringTask& task = ThePouringTask();
  const RobotModel& model = *task.arm_and_bottle;
  REQUIRE(task.start_poses.size() == task.starts.size());
  for (std::size_t i = 0; i < task.starts.size(); ++i) {
    const Eigen::Matrix4d T = model.FramePose(task.start_poses[i], "bottle_mouth");
    CHECK((T.topRightCorner<3, 1>() - task.pouring_point - task.starts[i]).norm() < 1e-6);
    CHECK(T(2, 0) == Approx(1).margin(1e-6));  // the bottle's axis along base z
    for (int j = 0; j < 7; ++j) {
      CHECK(task.start_poses[i][j] > model.lower_limits()[j]);
      CHECK(task.start_poses[i][j] < model.upper_limits()[j]);
    }
  }
  // r^b is r^a turned by 90 degrees; the pouring pose reaches it at x* within the limits.
  CHECK(task.rest.angularDistance(task.pour) == Approx(kPi / 2));
  const Eigen::Matrix4d T = model.FramePose(task.pour_pose, "bottle_mouth");
  CHECK((T.topRightCorner<3, 1>() - task.pouring_point).norm() < 1e-6);
  CHECK(std::abs(T(2, 0)) < 1e-6);  // the neck horizontal
  for (int j = 0; j < 7; ++j) {
    CHECK(task.pour_pose[j] > model.lower_limits()[j]);
    CHECK(task.pour_pose[j] < model.upper_limits()[j]);
  }
}

// SEDS (section 5.1.1): V = |x|^2 falls at every step (x^T f(x) < 0, the constraint's Lyapunov
// argument) from every start, the demonstrated ones and others, and after 15 s the bottle is
// within 2 % of its start's distance (the learned reach is slow near the glass: 1-6 mm).
TEST_CASE("the learned reach converges to the glass from the demonstrated starts and others") {
  const PouringTask& task = ThePouringTask();
  std::vector<Eigen::Vector3d> starts = task.starts;
  starts.emplace_back(0.3, 0.3, 0.3);   // beyond the glass, not demonstrated
  starts.emplace_back(0.0, 0.0, -0.1);  // below it
  for (const Eigen::Vector3d& s : starts) {
    Eigen::Vector3d x = s, v;
    bool falling = true;
    for (int k = 0; k < 7500; ++k) {  // 15 s at eq 13's dt
      task.reach->Velocity(x, v);
      falling = falling && x.dot(v) < 0;
      x += 0.002 * v;
    }
    CHECK(falling);
    CHECK(x.norm() < 0.02 * s.norm());
  }
}

// Fig 5: the window holds whole periods of the 2, 3 and 5 Hz wiggles, so its covariance is
// diag((8 N)^2 / 2 |H(f_i)|^2), and eq 8 gives each axis its stiffness.
TEST_CASE("the spherical wiggle teaches eq 8's stiffness at each axis's variance") {
  const Eigen::Matrix3d K = TaughtDefaultStiffness();
  const double f[3] = {2, 3, 5};
  for (int i = 0; i < 3; ++i) CHECK(K(i, i) == Approx(Eq8(32 * GainSquared(f[i]))).epsilon(0.01));
  CHECK((K - Eigen::Matrix3d(K.diagonal().asDiagonal())).norm() < 0.01 * K.norm());
  CHECK(K.diagonal().maxCoeff() < 535);  // below k_d: a low default
}

// Eq 11-12: each recorded sample's stiffness is k_d + (k_max - k_d) (psi - psi_low) /
// (psi_high - psi_low) with psi = F(d) / A, F the grip at the sample's distance d from x*.
TEST_CASE("the teaching runs' samples follow eq 12 at the grip's pressure") {
  const PouringStiffnessModel& taught = TaughtPouringStiffness();
  REQUIRE(taught.samples_per_run.size() == 3);
  for (int n : taught.samples_per_run) CHECK(n > 100);
  const double k_d = TaughtDefaultStiffness().trace() / 3;
  int checked = 0;
  for (Eigen::Index r = 0; r < taught.samples.rows(); ++r) {
    const double d = taught.samples.row(r).head<3>().norm();
    const double grip =
        d <= 0.05 ? 50 : (d >= 0.15 ? 0 : 25 * (1 + std::cos(kPi * (d - 0.05) / 0.1)));
    const double psi = grip / 4e-3;
    const double expected =
        std::clamp(k_d + (1000 - k_d) * (psi - 2500) / (12500 - 2500), 70.0, 1000.0);
    const Eigen::Matrix3d K =
        learning::StiffnessFromCholeskyVector(taught.samples.row(r).tail<6>().transpose());
    CHECK(K(0, 0) == Approx(expected).epsilon(0.03));
    CHECK(K(1, 1) == Approx(expected).epsilon(0.03));
    CHECK(std::abs(K(0, 1)) < 1e-6 * expected);
    ++checked;
  }
  CHECK(checked == taught.samples.rows());
}

// Eq 26: at the glass the regression gives what was taught there (k_max), far from every
// sample it gives the default m_b exactly.
TEST_CASE("the pouring stiffness model is k_max at the glass and the default far from it") {
  const PouringStiffnessModel& taught = TaughtPouringStiffness();
  const learning::RegressionSpec& spec = *taught.model->regression;
  const learning::GaussianMixtureRegression gmr(taught.model->mixture, spec.inputs, spec.outputs);
  learning::CholeskyVector l;
  gmr.PredictLimited(Eigen::Vector3d::Zero(), *spec.generalisation_c, spec.default_output, l);
  CHECK(learning::StiffnessFromCholeskyVector(l)(1, 1) == Approx(1000).epsilon(0.03));
  gmr.PredictLimited(Eigen::Vector3d(-0.2, -0.25, 0.6), *spec.generalisation_c, spec.default_output,
                     l);
  CHECK((learning::StiffnessFromCholeskyVector(l) - TaughtDefaultStiffness()).norm() <
        1e-3 * TaughtDefaultStiffness().norm());
}

TEST_CASE("the autonomous pouring run pours over the glass and ends stiff and turned") {
  const RunResult result = RunDefault(BuiltinDiagrams(), "pouring");
  REQUIRE(result.ok);
  const SignalLog& log = result.log;
  const int end = log.rows() - 1;
  const PouringTask& task = ThePouringTask();
  CHECK((Logged3(log, "mouth_position", end) - task.pouring_point).norm() < 0.005);
  const double rotation[3] = {log.Column("mouth_rotation[0]")[static_cast<std::size_t>(end)],
                              log.Column("mouth_rotation[1]")[static_cast<std::size_t>(end)],
                              log.Column("mouth_rotation[2]")[static_cast<std::size_t>(end)]};
  CHECK(BottleTilt(rotation) == Approx(kPi / 2).margin(0.05));
  CHECK(Stiffness(log, end)(1, 1) == Approx(1000).epsilon(0.05));
  CHECK(Stiffness(log, 0)(1, 1) == Approx(TaughtDefaultStiffness()(1, 1)).epsilon(0.01));
  // Pouring starts (tilt 45 degrees) with the mouth over the glass.
  for (int r = 0; r < log.rows(); ++r) {
    const double R[3] = {log.Column("mouth_rotation[0]")[static_cast<std::size_t>(r)],
                         log.Column("mouth_rotation[1]")[static_cast<std::size_t>(r)],
                         log.Column("mouth_rotation[2]")[static_cast<std::size_t>(r)]};
    if (BottleTilt(R) < kPi / 4) continue;
    const Eigen::Vector3d x = Logged3(log, "relative_position", r);
    CHECK(std::hypot(x[0], x[1]) < kGlassRadius);
    break;
  }
}

// A push held long enough to settle yields the arm by F / K along it (K_P's yy entry, the push
// along base y): 10 N on the stiff arm while pouring, on the compliant one while reaching.
TEST_CASE("a push yields the pouring arm by F / K_yy, and the reaching arm by more") {
  double yield[2] = {0, 0};
  const char* names[2] = {"pouring_push_pouring", "pouring_push_reaching"};
  const PouringVariant variants[2] = {PouringVariant::kPushPouring, PouringVariant::kPushReaching};
  for (int i = 0; i < 2; ++i) {
    const RunResult result = RunDefault(BuiltinDiagrams(), names[i]);
    REQUIRE(result.ok);
    const PouringPush p = PushOf(variants[i]);
    const int row = RowAt(result.log, p.end - 0.2);  // the end of the hold
    const double error = result.log.Column("mouth_position[1]")[static_cast<std::size_t>(row)] -
                         result.log.Column("pose_d[1]")[static_cast<std::size_t>(row)];
    const double k_yy = Stiffness(result.log, row)(1, 1);
    yield[i] = error;
    if (i == 0) CHECK(error == Approx(10 / k_yy).epsilon(0.15));
  }
  CHECK(yield[0] < 0.5 * yield[1]);
}

TEST_CASE("with the glass moved during the reach the bottle pours over the glass's new place") {
  const RunResult result = RunDefault(BuiltinDiagrams(), "pouring_glass_moved");
  REQUIRE(result.ok);
  const SignalLog& log = result.log;
  const int end = log.rows() - 1;
  const Eigen::Vector3d glass = Logged3(log, "glass", end);
  CHECK((glass - ThePouringTask().pouring_point - Eigen::Vector3d(0.1, 0, 0)).norm() < 1e-12);
  CHECK((Logged3(log, "mouth_position", end) - glass).norm() < 0.005);
}
