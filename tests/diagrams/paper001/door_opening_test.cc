// Paper 001's door diagrams against independent truths: the grasp of Fig 6 (tips on the bar,
// the index fingers behind it), the table the joints realise is the one eq 10 searches, and the
// supervisor's tries: a door that cannot open takes the whole schedule of footnote 3 and fails,
// one that any setting opens takes one try.
#include "diagrams/paper001/door_opening.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "blocks/stiffness/stiffness_adaptation.h"
#include "diagrams/registry.h"
#include "diagrams/run.h"

using namespace handsim;

namespace {

SignalLog RunDoor(DoorStiffnessMethod method, double force) {
  const PreparedDiagram prepared(DoorOpeningEntry(method));
  RunRequest request = prepared.DefaultRequest();
  request.parameters = {{"door.holding_force", Matrix::Constant(1, 1, force)}};
  RunResult r = prepared.Run(request);
  REQUIRE(r.ok);
  return r.log;
}

double Last(const SignalLog& log, const char* column) {
  return log.value(log.rows() - 1, log.ColumnIndex(column));
}

}  // namespace

TEST_CASE("the door grasp of Fig 6: index tips behind the bar, the thumb in front") {
  const DoorGrasp& g = DoorHandleGrasp();
  const double reach = g.bar_radius + g.tip_radius;
  for (std::size_t i = 0; i < g.tips.size(); ++i) {
    const Eigen::Vector2d tip(g.tips[i].x(), g.tips[i].z());
    CHECK((tip - g.bar_centre).norm() == Approx(reach).epsilon(1e-9));
  }
  CHECK(g.tips[0].x() < g.bar_centre.x());  // index_a on the door's side (pull is +x)
  CHECK(g.tips[1].x() < g.bar_centre.x());
  CHECK(g.tips[2].x() > g.bar_centre.x());  // the thumb on the other side
  CHECK(g.q.minCoeff() >= g.hand->lower_limits().minCoeff());
  // Eq 6-7: the index fingers, farther from the goal plane, take the larger share.
  const TaskOrientedStiffnessSetting pull(DoorTaskSettingOptions(Eigen::Vector3d::UnitX()));
  CHECK(pull.TaskShare(0) > pull.TaskShare(2));
  const TaskOrientedStiffnessSetting push(DoorTaskSettingOptions(-Eigen::Vector3d::UnitX()));
  CHECK(push.TaskShare(0) < push.TaskShare(2));
}

TEST_CASE("the joints realise the table eq 10 searches") {
  const Matrix table = ClashLikeStiffnessTable();
  const TaskOrientedStiffnessSetting block(DoorTaskSettingOptions(Eigen::Vector3d::UnitX()));
  CHECK(block.num_entries() == table.cols());
  const SignalLog log = RunDoor(DoorStiffnessMethod::kTaskOriented, 0.5);
  // One try (any setting opens a 0.5 N door), at K_task% = 0: the softest entry of each group.
  CHECK(Last(log, "tries") == 1);
  CHECK(Last(log, "succeeded") == 1);
  const std::vector<int> e = block.ChooseEntries(0, 0);
  const int col = log.ColumnIndex("joint_stiffness[0]");
  CHECK(log.value(log.rows() - 1, col) == Approx(table(0, e[0])));
  CHECK(Last(log, "sigma_index") == Approx(block.TaskSigma(0, e[0])).epsilon(1e-9));
  CHECK(Last(log, "sigma_thumb") == Approx(block.TaskSigma(2, e[1])).epsilon(1e-9));
}

TEST_CASE("a door the hand cannot open takes every setting of the schedule, then fails") {
  const SignalLog log = RunDoor(DoorStiffnessMethod::kStepWise, 1000);
  const std::vector<double> sequence = AdaptationSequence(AdaptationSchedule::StepWise());
  CHECK(Last(log, "tries") == sequence.size());
  CHECK(Last(log, "setting") == Approx(1.0));
  CHECK(Last(log, "done") == 1);
  CHECK(Last(log, "succeeded") == 0);
  // Each try ends with a hooked finger slipping off the bar (the stiffest setting pulls 15-16 N).
  const std::vector<double> slipped = log.Column("outcome[1]");
  CHECK(*std::max_element(slipped.begin(), slipped.end()) == 1);
}

TEST_CASE("with its full dynamics the hand's index fingers meet their extension stop") {
  // The cross-check of the tip model: the same grasp, the hand as a RigidBodyTreePlant with the
  // URDF's joint limits. The 13.4 N door opens in the first try at the softest setting, and the
  // index fingers' proximal joints (at -0.167 rad in the grasp) reach their -0.2 rad stop: the
  // stop, not the passive stiffness, carries the pull.
  const PreparedDiagram prepared(DoorOpeningEntry(DoorStiffnessMethod::kTaskOriented, true));
  RunRequest request = prepared.DefaultRequest();
  const RunResult r = prepared.Run(request);
  REQUIRE(r.ok);
  CHECK(Last(r.log, "tries") == 1);
  CHECK(Last(r.log, "succeeded") == 1);
  const std::vector<double> q0 = r.log.Column("q[0]");
  CHECK(*std::min_element(q0.begin(), q0.end()) < -0.199);
}
