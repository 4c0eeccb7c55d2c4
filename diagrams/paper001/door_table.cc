// Paper 001's Table I as a study: the door of door_opening held by 9.3, 11, 13.4 and 15.6 N,
// opened by the task-oriented adaptation and by the step-wise baseline; success, tries and the
// stiffness capabilities at the end, beside the paper's values (errata of the papers' README).
// The paper's sigmas are normalised ("[-]", its normalisation is not given); ours are in N/m, so
// the trends are compared, not the values. Also Fig 6 right: the fingers' stiffness ellipses in
// their plane (the x-z plane, a 2-D projection) for pulling, pushing and the middle setting.
#include <Eigen/Dense>
#include <atomic>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "diagrams/paper001/door_opening.h"
#include "diagrams/registry.h"
#include "diagrams/run.h"
#include "framework/check.h"

namespace handsim {

namespace {

struct DoorRun {
  bool ok = false;
  bool succeeded = false;
  int tries = 0;
  double setting = 0;  ///< K_task% [%] or the common setting [1] of the last try
  double sigma_collective = 0, sigma_index = 0, sigma_thumb = 0;  ///< [N/m], last try
};

struct PaperRow {
  double force = 0;
  const char* success = "";
  const char* collective = "";
  const char* fingers = "";
};

// Table I (errata). The step-wise rows for 13.4 and 15.6 N are lost.
const PaperRow kTaskRows[] = {{9.3, "True", "1.353", "6.991 | 2.082"},
                              {11, "True", "1.498", "10.36 | 2.174"},
                              {13.4, "True", "1.73", "16.67 | 2.397"},
                              {15.6, "False", "1.978", "25.15 | 2.667"}};
const PaperRow kStepRows[] = {{9.3, "True", "1.662", "18.71 | 2.265"},
                              {11, "True", "1.662", "18.71 | 2.265"},
                              {13.4, "(lost)", "(lost)", "(lost)"},
                              {15.6, "(lost)", "(lost)", "(lost)"}};

DoorRun RunDoor(const PreparedDiagram& prepared, double force) {
  RunRequest request = prepared.DefaultRequest();
  request.parameters = {{"door.holding_force", Matrix::Constant(1, 1, force)}};
  const RunResult r = prepared.Run(request);
  DoorRun d;
  d.ok = r.ok && r.log.rows() > 0;
  if (!d.ok) return d;
  const int last = r.log.rows() - 1;
  auto at = [&](const char* column) { return r.log.value(last, r.log.ColumnIndex(column)); };
  d.succeeded = at("succeeded") > 0.5;
  d.tries = static_cast<int>(at("tries") + 0.5);
  const bool task = prepared.entry().name == "door_opening";
  d.setting = at(task ? "task_behaviour" : "setting");
  d.sigma_collective = at("sigma_collective");
  d.sigma_index = at("sigma_index");
  d.sigma_thumb = at("sigma_thumb");
  return d;
}

// Each finger's planar Cartesian stiffness (eq 5 in the x-z plane) at table entry `entry`.
Eigen::Matrix2d PlanarStiffness(int finger, int entry) {
  const DoorGrasp& g = DoorHandleGrasp();
  const Matrix table = ClashLikeStiffnessTable();
  const Eigen::MatrixXd& j3 = g.jacobians[static_cast<std::size_t>(finger)];
  Eigen::Matrix2d j;
  j << j3(0, 0), j3(0, 1), j3(2, 0), j3(2, 1);
  const std::vector<int>& joints = g.joints[static_cast<std::size_t>(finger)];
  Eigen::Matrix2d c = Eigen::Matrix2d::Zero();
  for (int a = 0; a < 2; ++a) c += j.col(a) * j.col(a).transpose() / table(joints[a], entry);
  return c.inverse();
}

// The ellipse {K u : |u| = 1} of a 2 x 2 stiffness: its semi-axes [N/m] and the major axis'
// angle from +x towards +z [deg].
std::string EllipseText(const Eigen::Matrix2d& k) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(k);
  const Eigen::Vector2d major = eig.eigenvectors().col(1);
  double angle = std::atan2(major.y(), major.x()) * 180 / M_PI;
  if (angle < -90) angle += 180;
  if (angle > 90) angle -= 180;
  return "semi-axes " + FormatNumber(std::round(eig.eigenvalues()[1])) + " and " +
         FormatNumber(std::round(eig.eigenvalues()[0])) + " N/m, major axis at " +
         FormatNumber(std::round(angle)) + " deg from x_ref towards z";
}

std::vector<KeyFigure> DoorTable() {
  const double forces[] = {9.3, 11, 13.4, 15.6};
  const PreparedDiagram task(DoorOpeningEntry(DoorStiffnessMethod::kTaskOriented));
  const PreparedDiagram step(DoorOpeningEntry(DoorStiffnessMethod::kStepWise));
  std::vector<DoorRun> runs(8);
  std::atomic<int> next{0};
  auto work = [&] {
    for (int i = next++; i < 8; i = next++)
      runs[static_cast<std::size_t>(i)] = RunDoor(i < 4 ? task : step, forces[i % 4]);
  };
  const unsigned workers = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (unsigned w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();

  std::vector<KeyFigure> k;
  int total_tries = 0;
  for (int i = 0; i < 8; ++i) {
    const DoorRun& d = runs[static_cast<std::size_t>(i)];
    const bool is_task = i < 4;
    const PaperRow& p = is_task ? kTaskRows[i % 4] : kStepRows[i % 4];
    const std::string label = std::string(is_task ? "task-oriented" : "step-wise") + ", " +
                              FormatNumber(forces[i % 4]) + " N: ";
    total_tries += d.tries;
    if (!d.ok) {
      k.push_back({label + "run", 0, "1", "", "the run failed"});
      continue;
    }
    k.push_back({label + "success", d.succeeded ? 1.0 : 0.0, "1", p.success,
                 std::to_string(d.tries) + " tries, the last at " +
                     (is_task ? "K_task% = " + FormatNumber(d.setting) + " %"
                              : "setting " + FormatNumber(d.setting))});
    k.push_back({label + "tries", static_cast<double>(d.tries), "1", "", ""});
    k.push_back({label + "collective sigma (eq 7's series sum)", d.sigma_collective, "N/m",
                 std::string(p.collective) + " [-]", "at the last try"});
    k.push_back({label + "sigma, index finger (inside the handle)", d.sigma_index, "N/m",
                 std::string(p.fingers) + " [-] (per finger; the columns' fingers are lost)",
                 "at the last try"});
    k.push_back({label + "sigma, thumb", d.sigma_thumb, "N/m", std::string(p.fingers) + " [-]",
                 "at the last try"});
  }
  k.push_back({"tries, all eight runs", static_cast<double>(total_tries), "1", "", ""});

  // Claims.
  bool less = true, any_pair = false;
  std::string less_note;
  for (int f = 0; f < 4; ++f) {
    const DoorRun& t = runs[static_cast<std::size_t>(f)];
    const DoorRun& s = runs[static_cast<std::size_t>(f + 4)];
    if (t.succeeded && s.succeeded) {
      any_pair = true;
      if (!(t.sigma_collective < s.sigma_collective)) less = false;
      less_note += FormatNumber(forces[f]) + " N: " + FormatNumber(t.sigma_collective) + " vs " +
                   FormatNumber(s.sigma_collective) + " N/m; ";
    } else if (s.succeeded && !t.succeeded) {
      less = false;
      less_note += FormatNumber(forces[f]) + " N: only the baseline opens; ";
    }
  }
  k.push_back({"task-oriented below the baseline (forces both open)", less && any_pair ? 1.0 : 0.0,
               "1", "True", less_note,
               "Table I: the task-oriented adaptation opens the door with less stiffness than the "
               "step-wise baseline (more adaptability kept)",
               Verdict(less && any_pair)});
  std::vector<double> needed;
  for (int f = 0; f < 4; ++f)
    if (runs[static_cast<std::size_t>(f)].succeeded)
      needed.push_back(runs[static_cast<std::size_t>(f)].sigma_collective);
  bool rises = needed.size() >= 2 && needed.back() > needed.front();
  for (std::size_t i = 1; i < needed.size(); ++i)
    if (needed[i] < needed[i - 1]) rises = false;
  k.push_back({"task-oriented: collective sigma, highest opened force over lowest",
               needed.size() >= 2 ? needed.back() / needed.front() : 0, "1",
               "1.73 / 1.353 = 1.28 (13.4 N over 9.3 N)",
               std::to_string(needed.size()) +
                   " forces opened; the needed sigma must not fall from one force to the next and "
                   "must end higher",
               "Table I: the stiffness capability the door needs rises with its holding force",
               Verdict(rises)});
  bool index_most = false;
  int task_successes = 0;
  for (int f = 0; f < 4; ++f) {
    const DoorRun& t = runs[static_cast<std::size_t>(f)];
    if (!t.succeeded) continue;
    index_most = (task_successes == 0 || index_most) && t.sigma_index > t.sigma_thumb;
    ++task_successes;
  }
  k.push_back({"task-oriented: index sigma over thumb sigma, 13.4 N",
               runs[2].sigma_thumb > 0 ? runs[2].sigma_index / runs[2].sigma_thumb : 0, "1",
               "16.67 / 2.397 = 6.95 (if the first column is the index)",
               "at every force the task-oriented method opened",
               "Section IV: the finger inside the handle (the index) is the main driver and takes "
               "the largest share of the stiffness",
               Verdict(task_successes > 0 && index_most)});
  k.push_back(
      {"task-oriented, 15.6 N: success", runs[3].succeeded ? 1.0 : 0.0, "1", "False",
       std::string("the baseline at 15.6 N: ") + (runs[7].succeeded ? "opens" : "fails too"),
       "Table I: the highest door force (15.6 N) exceeds what the hand can do",
       Verdict(runs[3].ok && !runs[3].succeeded)});

  // Fig 6 right: the ellipses for pulling and pushing along the same axis at the behaviour that
  // opened the 13.4 N door (trial 3), against the middle setting s = 0.5.
  const double k_task = runs[2].succeeded ? runs[2].setting : 50;
  const TaskOrientedStiffnessSetting pull(DoorTaskSettingOptions(Eigen::Vector3d::UnitX()));
  const TaskOrientedStiffnessSetting push(DoorTaskSettingOptions(-Eigen::Vector3d::UnitX()));
  const std::vector<int> e_pull = pull.ChooseEntries(k_task, 0);
  const std::vector<int> e_push = push.ChooseEntries(k_task, 0);
  const int middle = (pull.num_entries() - 1) / 2;
  const char* names[] = {"index", "thumb"};
  const int finger_of_group[] = {0, 2};
  bool compatible = true;
  for (int gi = 0; gi < 2; ++gi) {
    const int f = finger_of_group[gi];
    const std::string who = std::string("Fig 6: ") + names[gi] + ", ";
    const double s_mid = pull.TaskSigma(f, middle);
    const double s_pull = pull.TaskSigma(f, e_pull[static_cast<std::size_t>(gi)]);
    const double s_push = pull.TaskSigma(f, e_push[static_cast<std::size_t>(gi)]);
    k.push_back({who + "middle setting, sigma along x", s_mid, "N/m", "",
                 EllipseText(PlanarStiffness(f, middle))});
    k.push_back({who + "pulling, sigma along x", s_pull, "N/m", "",
                 "K_task% = " + FormatNumber(k_task) + " %, setting " +
                     FormatNumber(e_pull[static_cast<std::size_t>(gi)] / 100.0) + ": " +
                     EllipseText(PlanarStiffness(f, e_pull[static_cast<std::size_t>(gi)]))});
    k.push_back({who + "pushing, sigma along x", s_push, "N/m", "",
                 "K_task% = " + FormatNumber(k_task) + " %, setting " +
                     FormatNumber(e_push[static_cast<std::size_t>(gi)] / 100.0) + ": " +
                     EllipseText(PlanarStiffness(f, e_push[static_cast<std::size_t>(gi)]))});
  }
  // Task compatibility (Fig 6's caption: "task-compatible capabilities for the index fingers"):
  // pulling gives the index fingers (behind the bar) more than pushing does.
  compatible = pull.TaskSigma(0, e_pull[0]) > pull.TaskSigma(0, e_push[0]);
  k.push_back({"Fig 6: index sigma pulling over pushing",
               pull.TaskSigma(0, e_pull[0]) / pull.TaskSigma(0, e_push[0]), "1", "> 1",
               "the thumb: " + FormatNumber(pull.TaskSigma(2, e_pull[1])) + " N/m pulling, " +
                   FormatNumber(pull.TaskSigma(2, e_push[1])) +
                   " N/m pushing (its grasp direction lies on the task's axis: with K_grasp% = 0 "
                   "eq 10 ties and takes its softest entry)",
               "Fig 6 right: for opposite task directions along one axis the optimised ellipses "
               "of the index fingers grow or shrink according to the task (task compatibility)",
               Verdict(compatible)});
  return k;
}

}  // namespace

void RegisterDoorTable(DiagramRegistry* registry) {
  StudyEntry study;
  study.name = "door_table";
  study.paper = "001";
  study.description =
      "Table I: door_opening (task-oriented) and door_opening_stepwise (baseline) at door forces "
      "9.3, 11, 13.4 and 15.6 N: success, tries, the collective and per-finger sigma along x_ref "
      "at the end, beside the paper's normalised values; the claims; Fig 6 right's ellipses";
  study.run = DoorTable;
  registry->AddStudy(study);
}

}  // namespace handsim

HANDSIM_REGISTER_DIAGRAMS(RegisterDoorTable);
