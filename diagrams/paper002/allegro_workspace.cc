#include "diagrams/paper002/allegro_workspace.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <utility>

#include "blocks/control/object_impedance_controller.h"
#include "diagrams/paper002/allegro_grasp.h"
#include "diagrams/registry.h"
#include "framework/check.h"
#include "learning/gaussian_mixture.h"
#include "plants/robots/fingertip_reach.h"

namespace handsim {

namespace {

Eigen::Matrix3d VirtualFrameRotation(const std::array<Eigen::Vector3d, 3>& p) {
  return ObjectImpedanceController::ComputeVirtualFrame(p[0], p[1], p[2]).rotation;
}

Eigen::Matrix3d RotationOf(const ObjectPose& pose) {
  const Eigen::Vector3d v = pose.tail<3>();
  const double angle = v.norm();
  if (angle == 0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

Eigen::Vector3d RotationVector(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd a(r);
  return a.angle() * a.axis();
}

// The evaluation `e` must have been made for the three fingertip frames.
std::array<Eigen::Vector3d, 3> TipPositions(const RobotModel& hand, const Vector& q,
                                            RobotEvaluation* e) {
  const Vector qd = Vector::Zero(hand.num_joints());
  hand.Evaluate(q.data(), qd.data(), Eigen::Vector3d::Zero(), false, e);
  std::array<Eigen::Vector3d, 3> p;
  for (std::size_t i = 0; i < 3; ++i) p[i] = e->frames[i].position;
  return p;
}

}  // namespace

HeldObjectKinematics::HeldObjectKinematics(std::shared_ptr<const RobotModel> hand,
                                           const std::vector<std::string>& tips, Vector q0,
                                           double contact_cone)
    : hand_(std::move(hand)), q0_(std::move(q0)), cos_cone_(std::cos(contact_cone)) {
  if (!(contact_cone > 0 && contact_cone <= 3.141592653589793))
    throw DiagramError("HeldObjectKinematics: contact_cone must lie in (0, pi] rad");
  if (tips.size() != 3) throw DiagramError("HeldObjectKinematics: give three fingertip frames");
  if (q0_.size() != hand_->num_joints())
    throw DiagramError("HeldObjectKinematics: q0 has " + std::to_string(q0_.size()) +
                       " joints, the hand " + std::to_string(hand_->num_joints()));
  for (const std::string& t : tips) frames_.push_back(hand_->FrameIndex(t));
  RobotEvaluation e = hand_->MakeEvaluation(frames_);
  const std::array<Eigen::Vector3d, 3> p = TipPositions(*hand_, q0_, &e);
  centroid0_ = (p[0] + p[1] + p[2]) / 3;
  frame0_ = VirtualFrameRotation(p);
  for (std::size_t i = 0; i < 3; ++i) {
    local_[i] = p[i] - centroid0_;
    pad_normal_[i] = e.frames[i].rotation.transpose() * (-local_[i].normalized());
  }
}

std::array<Eigen::Vector3d, 3> HeldObjectKinematics::TipTargets(const ObjectPose& pose) const {
  const Eigen::Matrix3d r = RotationOf(pose);
  std::array<Eigen::Vector3d, 3> targets;
  for (std::size_t i = 0; i < 3; ++i) targets[i] = pose.head<3>() + r * local_[i];
  return targets;
}

bool HeldObjectKinematics::Reach(const ObjectPose& pose, Vector* q, double tolerance) const {
  const std::array<Eigen::Vector3d, 3> targets = TipTargets(pose);
  RobotEvaluation e = hand_->MakeEvaluation(frames_);
  FingertipReachOptions options;
  options.tolerance = tolerance;
  if (!ReachFingertips(*hand_, {targets.begin(), targets.end()}, q, &e, options)) return false;
  // Reached; held if each pad still faces the object's normal within the cone.
  const Eigen::Matrix3d r = RotationOf(pose);
  for (std::size_t i = 0; i < 3; ++i)
    if ((r * -local_[i].normalized()).dot(e.frames[i].rotation * pad_normal_[i]) < cos_cone_)
      return false;
  return true;
}

ObjectPose HeldObjectKinematics::VirtualFramePose(const Vector& q) const {
  RobotEvaluation e = hand_->MakeEvaluation(frames_);
  const std::array<Eigen::Vector3d, 3> p = TipPositions(*hand_, q, &e);
  const ObjectImpedanceController::VirtualFrame frame =
      ObjectImpedanceController::ComputeVirtualFrame(p[0], p[1], p[2]);
  ObjectPose pose;
  pose.head<3>() = frame.origin;
  pose.tail<3>() = RotationVector(frame.rotation * frame0_.transpose());
  return pose;
}

WorkspaceDemonstration DemonstrateWorkspace(const HeldObjectKinematics& grasp,
                                            const WorkspaceDemonstrationOptions& o) {
  if (o.samples < 1 || !(o.period > 0) || !(o.correlation_time > 0) || !(o.speed >= 0) ||
      !(o.angular_speed >= 0))
    throw DiagramError(
        "DemonstrateWorkspace: samples >= 1, period > 0, correlation_time > 0, speed and "
        "angular_speed >= 0");
  std::mt19937_64 random(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  // Ornstein-Uhlenbeck velocity sampled exactly at the period: v <- a v + sqrt(1 - a^2) sigma xi.
  const double a = std::exp(-o.period / o.correlation_time), b = std::sqrt(1 - a * a);
  Eigen::Vector3d v = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
  Eigen::Vector3d position = grasp.VirtualFramePose(grasp.q0()).head<3>();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Vector q = grasp.q0();
  WorkspaceDemonstration d;
  d.poses.resize(o.samples, 6);
  d.q.reserve(static_cast<std::size_t>(o.samples));
  for (int k = 0; k < o.samples; ++k) {
    for (int j = 0; j < 3; ++j) {
      v[j] = a * v[j] + b * o.speed * normal(random);
      w[j] = a * w[j] + b * o.angular_speed * normal(random);
    }
    ObjectPose next;
    next.head<3>() = position + o.period * v;
    const Eigen::Matrix3d turned =
        RotationOf((ObjectPose() << Eigen::Vector3d::Zero(), o.period * w).finished()) * rotation;
    next.tail<3>() = RotationVector(turned);
    Vector q_next = q;
    if (grasp.Reach(next, &q_next)) {
      q = q_next;
      position = next.head<3>();
      rotation = turned;
    } else {
      // The fingers cannot follow: the demonstrator feels the limit and turns back.
      v = -v;
      w = -w;
      ++d.turned_back;
    }
    d.poses.row(k) = grasp.VirtualFramePose(q).transpose();
    d.q.push_back(q);
  }
  return d;
}

namespace {

// The fraction of the rows of `poses` inside the workspace of `model` at `threshold`.
double FractionInside(const learning::GaussianMixture& model, double threshold,
                      const Eigen::MatrixXd& poses) {
  int inside = 0;
  for (Eigen::Index i = 0; i < poses.rows(); ++i)
    if (learning::InsideWorkspace(model, poses.row(i).transpose(), threshold)) ++inside;
  return static_cast<double>(inside) / static_cast<double>(poses.rows());
}

StudyEntry AllegroWorkspaceStudy() {
  StudyEntry study;
  study.name = "allegro_workspace";
  study.paper = "002";
  study.description =
      "Fig 3 and eq 10: simulated back-driving demonstrations of the Allegro hand holding an "
      "object (100 Hz; the fingers follow by inverse kinematics within their limits and a 45 deg "
      "contact cone) of 1, 5 and 20 min -> GMM by BIC -> the 95.45 % threshold; how much of a "
      "second, held-out 5 min demonstration each covers, and random poses in the demonstrated "
      "range that the hand can or cannot hold";
  study.run = [] {
    const HeldObjectKinematics grasp(AllegroThreeFingerHand(), AllegroGraspTips(),
                                     AllegroPreGraspPose(*AllegroThreeFingerHand()));
    WorkspaceDemonstrationOptions options;
    constexpr int kPerMinute = 6000;  // at the options' 100 Hz
    options.samples = 5 * kPerMinute;
    options.seed = 2;
    const WorkspaceDemonstration held_out = DemonstrateWorkspace(grasp, options);
    options.seed = 1;
    options.samples = 20 * kPerMinute;
    const WorkspaceDemonstration full = DemonstrateWorkspace(grasp, options);

    std::vector<KeyFigure> k;
    k.push_back({"steps the fingers could not follow, 20 min",
                 static_cast<double>(full.turned_back), "1", "",
                 "of " + std::to_string(options.samples) + " (the demonstrator turned back)"});
    for (const int minutes : {1, 5, 20}) {
      // The first `minutes` of the same demonstration.
      const Eigen::MatrixXd train = full.poses.topRows(minutes * kPerMinute);
      const learning::BicSelection selection =
          learning::SelectComponentsByBic(train, 1, 8, learning::EmOptions{});
      const learning::GaussianMixture& model = selection.best.model;
      const double threshold = learning::CoverageLogDensityThreshold(model, train, 0.9545);
      const double held_out_inside = FractionInside(model, threshold, held_out.poses);
      const std::string label = std::to_string(minutes) + " min demonstration: ";
      // The threshold covers 95.45 % of the training poses by its definition; the paper's claim
      // that the model generalises beyond the demonstration is judged on the held-out one, with
      // the longest demonstration (within 5 % of the training coverage).
      const bool longest = minutes == 20;
      k.push_back({label + "held-out demonstration inside", held_out_inside, "1",
                   "95.45 % of the training poses",
                   std::to_string(model.num_components()) +
                       " components (lowest BIC of 1-8); training poses inside " +
                       FormatNumber(FractionInside(model, threshold, train)),
                   longest ? "Section IV.A: the workspace GMM generalises beyond its demonstration "
                             "(a held-out one inside as often as the training poses, 95 %)"
                           : "",
                   longest ? Verdict(held_out_inside >= 0.9045) : ClaimVerdict::kNone});
    }
    return k;
  };
  return study;
}

}  // namespace

void RegisterAllegroWorkspace(DiagramRegistry* registry) {
  registry->AddStudy(AllegroWorkspaceStudy());
}

}  // namespace handsim

HANDSIM_REGISTER_DIAGRAMS(RegisterAllegroWorkspace);
