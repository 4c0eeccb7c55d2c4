// Paper 004's match-lighting task (diagrams/paper004/match_lighting): the demonstration's GP
// against the demonstrated geometry, the strike's contact force against the statics of the
// match's spring in series with the arm's joint springs (eq 5 with K_q^-1 mapped to the head),
// and the taught elbow profile against the perturbation interface's limits.
#include "diagrams/paper004/match_lighting.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "diagrams/registry.h"
#include "diagrams/run.h"
#include "plants/robots/match_strike.h"

using namespace handsim;

namespace {

// Where the head is, on the arm's model, at the reference's q_d(t).
Eigen::Vector3d ReferenceHead(const MatchTask& task, double t) {
  Eigen::VectorXd q(7);
  task.reference->Predict(t, q);
  return task.arm_and_tool->FramePose(q, "match_head").topRightCorner<3, 1>();
}

double Depth(const MatchTask& task, const Eigen::Vector3d& head) {
  return (task.surface_point - head).dot(task.surface_normal);
}

}  // namespace

// The demonstration: the head 20 mm off the strip at the start, pressed 1.85 N / 600 N/m = 3.08
// mm into it through the stroke, and the stroke 40 mm along it; the GP (eq 17) reproduces it.
TEST_CASE("the match task's GP reference presses the demonstrated depth along the strip") {
  const MatchTask& task = TheMatchTask();
  CHECK(task.demonstrated_depth == Approx(1.85 / 600));
  CHECK(task.surface_normal.norm() == Approx(1));
  CHECK(std::abs(task.surface_normal.dot(task.stroke_direction)) < 1e-12);
  CHECK(Depth(task, ReferenceHead(task, 0.2)) == Approx(-0.020).margin(1e-4));
  const Eigen::Vector3d start = ReferenceHead(task, task.strike_start);
  const Eigen::Vector3d end = ReferenceHead(task, task.strike_end);
  for (double t : {task.strike_start, 0.5 * (task.strike_start + task.strike_end), task.strike_end})
    CHECK(Depth(task, ReferenceHead(task, t)) == Approx(1.85 / 600).margin(1e-4));
  CHECK((end - start).dot(task.stroke_direction) == Approx(0.040).margin(2e-4));
}

// Mid-stroke, at constant speed, the stiff arm's head is in quasi-static balance: the match's
// spring k (MatchStrike's 600 N/m) in series with the arm's joint springs seen at the head,
// C = J K^-1 J^T. The strip pushes f = F_n (n - mu s) on the head (friction against the stroke
// s), which deflects it by u = C f, so F_n = k (d - n.u) gives F_n = k d / (1 + k n^T C (n - mu
// s)). With the elbow at 50 N*m/rad the same balance gives 0.37 N, below the 1 N the match needs
// to light: the soft elbow (slower, so not yet in balance mid-stroke) never reaches it.
double SeriesForce(const MatchTask& task, double t, double elbow_stiffness) {
  const double k = MatchStrikeOptions{}.stiffness, mu = MatchStrikeOptions{}.friction;
  Eigen::VectorXd q(7);
  task.reference->Predict(t, q);
  const Matrix J = task.arm_and_tool->FrameJacobian(q, "match_head").topRows(3);
  Vector compliance = Vector::Constant(7, 1.0 / 1000);
  compliance[3] = 1.0 / elbow_stiffness;
  const Eigen::Matrix3d C = J * compliance.asDiagonal() * J.transpose();
  const Eigen::Vector3d n = task.surface_normal, s = task.stroke_direction;
  return k * task.demonstrated_depth / (1 + k * n.dot(C * (n - mu * s)));
}

std::vector<double> NormalForce(const std::string& diagram, std::vector<double>* times) {
  const PreparedDiagram prepared(BuiltinDiagrams().Find(diagram));
  const RunResult run = prepared.Run(prepared.DefaultRequest());
  REQUIRE(run.ok);
  *times = run.log.times;
  return run.log.Column("normal_force");
}

TEST_CASE("the strike's normal force is the match's spring in series with the arm's joints") {
  const MatchTask& task = TheMatchTask();
  const double t = 0.5 * (task.strike_start + task.strike_end);
  std::vector<double> times;
  const std::vector<double> stiff = NormalForce("match_lighting_high", &times);
  double at = 0;
  for (std::size_t r = 0; r < times.size(); ++r)
    if (std::abs(times[r] - t) < 1e-9) at = stiff[r];
  CHECK(at == Approx(SeriesForce(task, t, 1000)).epsilon(0.05));
  const double soft_balance = SeriesForce(task, t, 50);
  CHECK(soft_balance < MatchStrikeOptions{}.light_force);
  const std::vector<double> soft = NormalForce("match_lighting_low", &times);
  CHECK(*std::max_element(soft.begin(), soft.end()) < MatchStrikeOptions{}.light_force);
}

// The teaching run: with the teacher's wiggle the interface lowers the elbow from k_max = 1000 to
// its k_min = 70 N*m/rad within the striking phase; before the wiggle it stays at k_max.
TEST_CASE("the taught elbow profile falls from k_max to k_min in the striking phase") {
  const auto profile = TaughtElbowStiffness();
  const MatchTask& task = TheMatchTask();
  Eigen::VectorXd k(1);
  profile->Predict(1.0, k);
  CHECK(k[0] == Approx(1000).epsilon(0.02));
  profile->Predict(task.strike_end - 0.05, k);
  CHECK(k[0] == Approx(70).epsilon(0.1));
}
