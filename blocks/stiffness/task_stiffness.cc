#include "blocks/stiffness/task_stiffness.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "blocks/stiffness/grasp_stiffness.h"
#include "framework/check.h"

namespace handsim::stiffness {

namespace {

[[noreturn]] void Fail(const std::string& function, const std::string& what) {
  throw std::invalid_argument("handsim::stiffness::" + function + ": " + what);
}

std::string Size(const Eigen::MatrixXd& M) {
  return std::to_string(M.rows()) + " x " + std::to_string(M.cols());
}

void CheckJacobian(const std::string& function, const Eigen::MatrixXd& J) {
  if (J.rows() != 3 || J.cols() < 1)
    Fail(function, "the translational Jacobian must be 3 x m with m >= 1 joints, not " + Size(J));
  if (!J.allFinite()) Fail(function, "the Jacobian has a non-finite entry");
}

// K_q must be m x m, finite, symmetric (relative 1e-9) and positive definite.
void CheckJointStiffness(const std::string& function, const Eigen::MatrixXd& K_q, Eigen::Index m,
                         const std::string& name = "the joint stiffness K_q") {
  if (K_q.rows() != m || K_q.cols() != m)
    Fail(function, name + " must be " + std::to_string(m) + " x " + std::to_string(m) +
                       " (one row per joint of the Jacobian), not " + Size(K_q));
  if (!K_q.allFinite()) Fail(function, name + " has a non-finite entry");
  if ((K_q - K_q.transpose()).norm() > 1e-9 * K_q.norm())
    Fail(function, name + " must be symmetric");
  Eigen::LLT<Eigen::MatrixXd> llt(K_q);
  if (llt.info() != Eigen::Success)
    Fail(function, name +
                       " must be positive definite [N m/rad] (a joint with zero or negative "
                       "stiffness has none)");
}

Eigen::Vector3d UnitDirection(const std::string& function, const Eigen::Vector3d& direction,
                              const std::string& name) {
  if (!direction.allFinite()) Fail(function, name + " has a non-finite component");
  const double norm = direction.norm();
  if (!(norm > 0)) Fail(function, name + " is zero: give a non-zero direction");
  return direction / norm;
}

void CheckFingertips(const std::string& function, const std::vector<Eigen::Vector3d>& points,
                     const std::string& name = "fingertip") {
  if (points.empty()) Fail(function, "no " + name + "s were given");
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      Fail(function, name + " " + std::to_string(i) + " has a non-finite coordinate");
}

void CheckCoupling(const std::string& function, std::optional<std::pair<int, int>> coupled,
                   std::size_t num_fingers) {
  if (!coupled) return;
  const auto [i, j] = *coupled;
  const int n = static_cast<int>(num_fingers);
  if (i < 0 || j < 0 || i >= n || j >= n)
    Fail(function, "coupled fingers (" + std::to_string(i) + ", " + std::to_string(j) +
                       ") out of range: the hand has " + std::to_string(n) + " fingers");
  if (i == j) Fail(function, "a finger cannot be coupled to itself (" + std::to_string(i) + ")");
}

}  // namespace

// ---- Endpoint and grasp stiffness (eq 1, 2, 5) ----

Eigen::Matrix3d EndpointStiffness(const Eigen::MatrixXd& jacobian,
                                  const Eigen::MatrixXd& joint_stiffness) {
  CheckJacobian("EndpointStiffness", jacobian);
  CheckJointStiffness("EndpointStiffness", joint_stiffness, jacobian.cols());
  // Eq 5: the compliance C = J K_q^-1 J^T (positive semi-definite; range(C) = range(J) because
  // K_q^-1 is positive definite).
  const Eigen::MatrixXd KinvJt = joint_stiffness.llt().solve(jacobian.transpose());
  Eigen::Matrix3d C = jacobian * KinvJt;
  C = 0.5 * (C + C.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
  const Eigen::Vector3d& lambda = eig.eigenvalues();
  const double tolerance = 1e-10 * lambda.cwiseAbs().maxCoeff();
  // The pseudo-inverse on range(J): invert the compliance where the finger can yield, zero
  // stiffness where it cannot move (see the header).
  Eigen::Vector3d inverse = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k)
    if (lambda[k] > tolerance && lambda[k] > 0) inverse[k] = 1 / lambda[k];
  const Eigen::Matrix3d K =
      eig.eigenvectors() * inverse.asDiagonal() * eig.eigenvectors().transpose();
  return 0.5 * (K + K.transpose());
}

Eigen::MatrixXd HardFingerGraspMatrix(const std::vector<Eigen::Vector3d>& contact_points,
                                      const Eigen::Vector3d& centre) {
  CheckFingertips("HardFingerGraspMatrix", contact_points, "contact point");
  if (!centre.allFinite()) Fail("HardFingerGraspMatrix", "the centre has a non-finite coordinate");
  // Paper 000's GraspMatrix maps the object's twist about C to the contact points' displacements
  // (h x 6); with the contact frames parallel to C at the points, its transpose maps contact
  // forces to the wrench about C: the G of eq 1.
  HandStiffnessModel hand;
  for (const Eigen::Vector3d& p : contact_points) {
    FingerStiffnessModel finger;
    finger.jacobian = Matrix6Xd::Zero(6, 1);  // not used by GraspMatrix
    finger.fingertip_in_object.position = p - centre;
    finger.contact = ContactType::kPointWithFriction;
    hand.fingers.push_back(finger);
  }
  return GraspMatrix(hand).transpose();
}

Eigen::Matrix<double, 6, 6> HardFingerGraspStiffness(
    const std::vector<Eigen::Vector3d>& contact_points, const Eigen::Vector3d& centre,
    const Eigen::MatrixXd& contact_stiffness) {
  const Eigen::MatrixXd G = HardFingerGraspMatrix(contact_points, centre);
  const Eigen::Index h = G.cols();
  if (contact_stiffness.rows() != h || contact_stiffness.cols() != h)
    Fail("HardFingerGraspStiffness", "the contact stiffness K_c must be " + std::to_string(h) +
                                         " x " + std::to_string(h) + " (3 rows per contact), not " +
                                         Size(contact_stiffness));
  if (!contact_stiffness.allFinite())
    Fail("HardFingerGraspStiffness", "the contact stiffness K_c has a non-finite entry");
  if ((contact_stiffness - contact_stiffness.transpose()).norm() > 1e-9 * contact_stiffness.norm())
    Fail("HardFingerGraspStiffness", "the contact stiffness K_c must be symmetric");
  // Eq 1: K = G K_c G^T, which is paper 000's eq 11 G'^T K_c G' with G' = G^T.
  return GraspStiffness(G.transpose(), contact_stiffness);
}

Eigen::MatrixXd BlockDiagonalContactStiffness(const std::vector<Eigen::Matrix3d>& finger_blocks) {
  if (finger_blocks.empty()) Fail("BlockDiagonalContactStiffness", "no finger blocks were given");
  const Eigen::Index n = static_cast<Eigen::Index>(finger_blocks.size());
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(3 * n, 3 * n);
  for (Eigen::Index i = 0; i < n; ++i) K.block<3, 3>(3 * i, 3 * i) = finger_blocks[i];
  return K;
}

// ---- Stiffness transmission ratio (eq 3) ----

double TransmissionRatio(const Eigen::Matrix3d& cartesian_stiffness,
                         const Eigen::Vector3d& direction) {
  const Eigen::Vector3d x = UnitDirection("TransmissionRatio", direction, "the direction");
  const Eigen::Matrix3d& K = cartesian_stiffness;
  if (!K.allFinite()) Fail("TransmissionRatio", "the stiffness K has a non-finite entry");
  if ((K - K.transpose()).norm() > 1e-9 * K.norm())
    Fail("TransmissionRatio", "the stiffness K must be symmetric");
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (K + K.transpose()));
  const Eigen::Vector3d& lambda = eig.eigenvalues();
  const double scale = lambda.cwiseAbs().maxCoeff();
  if (lambda.minCoeff() < -1e-9 * scale)
    Fail("TransmissionRatio", "the stiffness K must be positive semi-definite [N/m]");
  // Eq 3 as printed, sigma = (x^T K (J J^T) K x)^(-1/2), is the task-compatibility index of the
  // manipulability literature: with K in N/m and J in m/rad it has units 1/N, and it changes
  // with J at a fixed K. The text defines sigma as the length from the origin to the surface of
  // the stiffness ellipsoid along x, "the stiffness or force application capability" along x.
  // The ellipsoid whose radii are stiffnesses [N/m] is the image of the unit displacement sphere,
  // {f = K u : |u| = 1} = {f : f^T K^-2 f = 1} (semi-axes: K's eigenvalues along its
  // eigenvectors; not {x^T K^-1 x = 1}, whose semi-axes sqrt(k) are in sqrt(N/m)). Its radius
  // along x is sigma = (x^T K^-2 x)^(-1/2) = 1 / |K^-1 x|: the force along x the finger applies
  // per metre of displacement it yields. For a diagonal K and an axis this is that axis' k.
  // That is the reading implemented (the J J^T factor drops out).
  Eigen::Vector3d Kplus_x = Eigen::Vector3d::Zero();
  Eigen::Vector3d out_of_range = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d v = eig.eigenvectors().col(k);
    const double component = v.dot(x);
    if (lambda[k] > 1e-10 * scale && lambda[k] > 0)
      Kplus_x += (component / lambda[k]) * v;
    else
      out_of_range += component * v;
  }
  // A flat ellipsoid (singular K): the finger cannot push along a direction leaving range(K).
  if (out_of_range.norm() > 1e-9 || Kplus_x.norm() == 0) return 0;
  return 1 / Kplus_x.norm();
}

double FingerTransmissionRatio(const Eigen::MatrixXd& jacobian,
                               const Eigen::MatrixXd& joint_stiffness,
                               const Eigen::Vector3d& direction) {
  return TransmissionRatio(EndpointStiffness(jacobian, joint_stiffness), direction);
}

TransmissionRange FingerTransmissionRange(const Eigen::MatrixXd& jacobian,
                                          const Eigen::MatrixXd& min_joint_stiffness,
                                          const Eigen::MatrixXd& max_joint_stiffness,
                                          const Eigen::Vector3d& direction) {
  TransmissionRange range;
  range.sigma_min = FingerTransmissionRatio(jacobian, min_joint_stiffness, direction);
  range.sigma_max = FingerTransmissionRatio(jacobian, max_joint_stiffness, direction);
  if (range.sigma_min > range.sigma_max * (1 + 1e-12))
    Fail("FingerTransmissionRange",
         "sigma at the minimum joint stiffness (" + FormatNumber(range.sigma_min) +
             " N/m) exceeds sigma at the maximum (" + FormatNumber(range.sigma_max) +
             " N/m): are min_joint_stiffness and max_joint_stiffness swapped?");
  return range;
}

double DesiredTransmissionRatio(const TransmissionRange& range, double behaviour) {
  if (!std::isfinite(behaviour) || behaviour < 0)
    Fail("DesiredTransmissionRatio",
         "the behaviour K% must be a finite fraction >= 0 (0.06 is "
         "6 %), not " +
             FormatNumber(behaviour));
  if (!std::isfinite(range.sigma_min) || !std::isfinite(range.sigma_max) || range.sigma_min < 0 ||
      range.sigma_min > range.sigma_max)
    Fail("DesiredTransmissionRatio",
         "the range must satisfy 0 <= sigma_min <= sigma_max [N/m], not [" +
             FormatNumber(range.sigma_min) + ", " + FormatNumber(range.sigma_max) + "]");
  return range.sigma_min + behaviour * (range.sigma_max - range.sigma_min);
}

// ---- Finger roles (eq 6-7) ----

Eigen::VectorXd GoalPlaneDistances(const std::vector<Eigen::Vector3d>& fingertips,
                                   const Eigen::Vector3d& task_vector) {
  CheckFingertips("GoalPlaneDistances", fingertips);
  const Eigen::Vector3d normal =
      UnitDirection("GoalPlaneDistances", task_vector, "the task vector x_ref");
  const Eigen::Vector3d goal = VirtualObjectPosition(fingertips) + task_vector;  // x_desB, eq 6
  Eigen::VectorXd delta(static_cast<Eigen::Index>(fingertips.size()));
  for (std::size_t i = 0; i < fingertips.size(); ++i)
    delta[static_cast<Eigen::Index>(i)] = (fingertips[i] - goal).dot(normal);
  return delta;
}

double CoupledFingerDistance(double delta_i, double delta_j) {
  if (!std::isfinite(delta_i) || !std::isfinite(delta_j))
    Fail("CoupledFingerDistance", "the distances must be finite");
  if (delta_i + delta_j == 0)
    Fail("CoupledFingerDistance", "delta_i + delta_j = 0 (" + FormatNumber(delta_i) + " m, " +
                                      FormatNumber(delta_j) +
                                      " m): the harmonic mean is undefined; the coupled fingers "
                                      "must lie on one side of the goal plane");
  return 2 * delta_i * delta_j / (delta_i + delta_j);  // section III-b (errata)
}

Eigen::VectorXd FingerTaskBehaviours(const Eigen::VectorXd& distances, double task_behaviour) {
  if (distances.size() == 0) Fail("FingerTaskBehaviours", "no distances were given");
  if (!distances.allFinite()) Fail("FingerTaskBehaviours", "the distances must be finite");
  if (!(task_behaviour > 0) || !std::isfinite(task_behaviour))
    Fail("FingerTaskBehaviours",
         "the task behaviour K_task must be finite and > 0, not " + FormatNumber(task_behaviour));
  constexpr double kOnPlane = 1e-12;  // [m]
  double inverse_sum = 0;             // sum_j 1 / delta_j over the involved fingers
  int positive = 0, negative = 0;
  for (Eigen::Index i = 0; i < distances.size(); ++i) {
    if (std::abs(distances[i]) <= kOnPlane) continue;  // footnote 2: not involved
    inverse_sum += 1 / distances[i];
    (distances[i] > 0 ? positive : negative) += 1;
  }
  if (positive + negative == 0)
    Fail("FingerTaskBehaviours",
         "every finger lies on the goal plane (delta_i = 0): none can "
         "take part in the task; move the goal plane (x_ref)");
  if (positive > 0 && negative > 0)
    Fail("FingerTaskBehaviours",
         "the goal plane passes between the fingers (distances of both "
         "signs would give negative stiffness): place it beyond all of "
         "them (a longer x_ref)");
  // Eq 6: K_i = c delta_i; eq 7: 1/K_task = sum 1/(c delta_i), so c = K_task sum 1/delta_i.
  const double c = task_behaviour * inverse_sum;
  Eigen::VectorXd K(distances.size());
  for (Eigen::Index i = 0; i < distances.size(); ++i)
    K[i] = std::abs(distances[i]) <= kOnPlane ? 0.0 : c * distances[i];
  return K;
}

FingerRoles AssignFingerRoles(const std::vector<Eigen::Vector3d>& fingertips,
                              const Eigen::Vector3d& task_vector, double task_behaviour,
                              std::optional<std::pair<int, int>> coupled) {
  FingerRoles roles;
  roles.distance = GoalPlaneDistances(fingertips, task_vector);
  CheckCoupling("AssignFingerRoles", coupled, fingertips.size());
  if (coupled) {
    const double shared =
        CoupledFingerDistance(roles.distance[coupled->first], roles.distance[coupled->second]);
    roles.distance[coupled->first] = shared;
    roles.distance[coupled->second] = shared;
  }
  roles.behaviour = FingerTaskBehaviours(roles.distance, task_behaviour);
  return roles;
}

// ---- Virtual object frame and internal stiffness (eq 8-9) ----

Eigen::Vector3d VirtualObjectPosition(const std::vector<Eigen::Vector3d>& fingertips) {
  CheckFingertips("VirtualObjectPosition", fingertips);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : fingertips) sum += p;
  return sum / static_cast<double>(fingertips.size());  // eq 8
}

std::vector<Eigen::Vector3d> GraspDirections(const std::vector<Eigen::Vector3d>& fingertips) {
  const Eigen::Vector3d centre = VirtualObjectPosition(fingertips);
  std::vector<Eigen::Vector3d> directions;
  directions.reserve(fingertips.size());
  for (const Eigen::Vector3d& p : fingertips) directions.push_back(centre - p);  // eq 9
  return directions;
}

double InternalBehaviourPerFinger(double grasp_behaviour, int num_fingers) {
  if (!std::isfinite(grasp_behaviour) || grasp_behaviour < 0)
    Fail("InternalBehaviourPerFinger",
         "the grasp behaviour K_grasp% must be a finite fraction "
         ">= 0, not " +
             FormatNumber(grasp_behaviour));
  if (num_fingers < 1)
    Fail("InternalBehaviourPerFinger",
         "the number of fingers must be >= 1, not " + std::to_string(num_fingers));
  return grasp_behaviour / num_fingers;
}

// ---- Optimisation over a look-up table (eq 10) ----

StiffnessTableChoice ChooseFromStiffnessTable(
    const std::vector<FingerStiffnessGoal>& fingers,
    const std::vector<std::vector<Eigen::MatrixXd>>& table,
    std::optional<std::pair<int, int>> coupled) {
  const std::string fn = "ChooseFromStiffnessTable";
  if (fingers.empty()) Fail(fn, "no fingers were given");
  if (table.empty()) Fail(fn, "the look-up table is empty");
  CheckCoupling(fn, coupled, fingers.size());
  const std::size_t n = fingers.size();
  for (std::size_t e = 0; e < table.size(); ++e)
    if (table[e].size() != n)
      Fail(fn, "table entry " + std::to_string(e) + " has " + std::to_string(table[e].size()) +
                   " joint stiffness matrices but there are " + std::to_string(n) + " fingers");
  for (std::size_t i = 0; i < n; ++i) {
    const FingerStiffnessGoal& f = fingers[i];
    const std::string which = "finger " + std::to_string(i) + ": ";
    if (!std::isfinite(f.desired_task_ratio) || !std::isfinite(f.desired_grasp_ratio))
      Fail(fn, which + "the desired ratios must be finite [N/m]");
    if (f.task_direction.norm() == 0 || f.grasp_direction.norm() == 0)
      Fail(fn, which +
                   "the task and grasp directions must be non-zero (a fingertip at the "
                   "virtual object has no grasp direction)");
  }

  // ratios[e][i]: (sigma_task, sigma_grasp) of finger i at entry e; cost[e][i] its eq 10 cost.
  std::vector<std::vector<double>> task(table.size(), std::vector<double>(n));
  std::vector<std::vector<double>> grasp = task, cost = task;
  for (std::size_t e = 0; e < table.size(); ++e)
    for (std::size_t i = 0; i < n; ++i) {
      const FingerStiffnessGoal& f = fingers[i];
      try {
        const Eigen::Matrix3d K = EndpointStiffness(f.jacobian, table[e][i]);
        task[e][i] = TransmissionRatio(K, f.task_direction);
        grasp[e][i] = TransmissionRatio(K, f.grasp_direction);
      } catch (const std::invalid_argument& error) {
        Fail(fn, "table entry " + std::to_string(e) + ", finger " + std::to_string(i) + ": " +
                     error.what());
      }
      cost[e][i] = std::abs(grasp[e][i] - f.desired_grasp_ratio) +
                   std::abs(task[e][i] - f.desired_task_ratio);  // eq 10
    }

  StiffnessTableChoice choice;
  choice.entry.assign(n, -1);
  auto best_entry = [&](auto&& entry_cost) {
    int best = 0;
    double best_cost = std::numeric_limits<double>::infinity();
    for (std::size_t e = 0; e < table.size(); ++e) {
      const double c = entry_cost(e);
      if (c < best_cost) best_cost = c, best = static_cast<int>(e);
    }
    return best;
  };
  if (coupled) {
    const auto [a, b] = *coupled;
    const int shared = best_entry([&](std::size_t e) { return cost[e][a] + cost[e][b]; });
    choice.entry[a] = choice.entry[b] = shared;
  }
  for (std::size_t i = 0; i < n; ++i)
    if (choice.entry[i] < 0)
      choice.entry[i] = best_entry([&](std::size_t e) { return cost[e][i]; });
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t e = static_cast<std::size_t>(choice.entry[i]);
    choice.task_ratio.push_back(task[e][i]);
    choice.grasp_ratio.push_back(grasp[e][i]);
    choice.cost.push_back(cost[e][i]);
  }
  return choice;
}

std::vector<std::vector<Eigen::MatrixXd>> StiffnessTableFromSettings(
    const std::vector<double>& settings, const std::vector<Eigen::MatrixXd>& min_joint_stiffness,
    const std::vector<Eigen::MatrixXd>& max_joint_stiffness) {
  const std::string fn = "StiffnessTableFromSettings";
  if (settings.empty()) Fail(fn, "no settings were given");
  if (min_joint_stiffness.empty() || min_joint_stiffness.size() != max_joint_stiffness.size())
    Fail(fn, "give one minimum and one maximum K_q per finger (" +
                 std::to_string(min_joint_stiffness.size()) + " and " +
                 std::to_string(max_joint_stiffness.size()) + " were given)");
  for (std::size_t i = 0; i < min_joint_stiffness.size(); ++i) {
    const std::string which = "finger " + std::to_string(i) + "'s ";
    CheckJointStiffness(fn, min_joint_stiffness[i], min_joint_stiffness[i].rows(),
                        which + "minimum K_q");
    CheckJointStiffness(fn, max_joint_stiffness[i], min_joint_stiffness[i].rows(),
                        which + "maximum K_q");
  }
  std::vector<std::vector<Eigen::MatrixXd>> table;
  for (double s : settings) {
    if (!(s >= 0 && s <= 1)) Fail(fn, "a setting must lie in [0, 1], not " + FormatNumber(s));
    std::vector<Eigen::MatrixXd> entry;
    for (std::size_t i = 0; i < min_joint_stiffness.size(); ++i)
      entry.push_back(min_joint_stiffness[i] +
                      s * (max_joint_stiffness[i] - min_joint_stiffness[i]));
    table.push_back(std::move(entry));
  }
  return table;
}

}  // namespace handsim::stiffness
