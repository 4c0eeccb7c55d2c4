#include "diagrams/paper002/grasp_demonstration.h"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "blocks/control/pose_spring_damper.h"
#include "blocks/math/mux.h"
#include "blocks/sinks/signal_log.h"
#include "blocks/sources/signal_generator.h"
#include "diagrams/registry.h"
#include "diagrams/run.h"
#include "framework/diagram_builder.h"
#include "learning/covariance_stiffness.h"
#include "plants/robots/free_body.h"

namespace handsim {
namespace {

constexpr double kDegree = std::numbers::pi / 180;
constexpr double kDampingRatio = 0.7;
constexpr double kPushForce = 0.5, kPushTorque = 5e-3, kPushPeriod = 0.05;
constexpr double kLogPeriod = 1.0 / 240;  // the paper's recording rate
constexpr double kDuration = 50.0;        // 12,000 samples

// A uniform solid cylinder along z: principal moments [kg*m^2].
Eigen::Vector3d CylinderInertia(double m, double r, double l) {
  const double transverse = m * (3 * r * r + l * l) / 12;
  return {transverse, transverse, m * r * r / 2};
}

Vector GraspStiffness(const DemonstrationGrasp& g) {
  Vector k(6);
  k << g.translational, g.rotational;
  return k;
}

// Damping ratio 0.7 on each axis: d = 2 zeta sqrt(k m) (or sqrt(k I)).
Vector GraspDamping(const DemonstrationGrasp& g) {
  const Eigen::Vector3d inertia = CylinderInertia(g.mass, g.radius, g.length);
  Vector d(6);
  for (int i = 0; i < 3; ++i) {
    d[i] = 2 * kDampingRatio * std::sqrt(g.translational[i] * g.mass);
    d[3 + i] = 2 * kDampingRatio * std::sqrt(g.rotational[i] * inertia[i]);
  }
  return d;
}

}  // namespace

namespace {

// The demonstrator's stiffness on the three axes of one group: the captions' orderings as tiers
// (0 the softest; "~" the same tier, "<" the next), tier t at k_softest * kTierRatio^t.
constexpr double kTierRatio = 3;  // "<": a third of an order of magnitude, clearly felt
// The softest axis yields 10 mm to a 1-sigma push (0.5 N) and 5 deg to a 1-sigma twist
// (5e-3 N*m): a give a hand shows without regrasping, far above motion capture's 0.1 mm.
constexpr double kSoftestYield = 0.010, kSoftestTwist = 5 * kDegree;
Eigen::Vector3d TierStiffness(const Eigen::Vector3i& tiers, double softest) {
  Eigen::Vector3d k;
  for (int i = 0; i < 3; ++i) k[i] = softest * std::pow(kTierRatio, tiers[i]);
  return k;
}
Eigen::Vector3d Translational(const Eigen::Vector3i& tiers) {
  return TierStiffness(tiers, kPushForce / kSoftestYield);
}
Eigen::Vector3d Rotational(const Eigen::Vector3i& tiers) {
  return TierStiffness(tiers, kPushTorque / kSoftestTwist);
}

}  // namespace

std::vector<DemonstrationGrasp> DemonstrationGrasps() {
  // Tiers per axis (x, y, z), read off each caption.
  return {
      {"glass", "Fig 6", Translational({0, 2, 1}), Rotational({0, 1, 0}), 0.25, 0.035, 0.12,
       "k_tx < k_tz < k_ty; k_rx ~ k_rz < k_ry"},
      {"cup", "Fig 7", Translational({0, 1, 0}), Rotational({0, 2, 1}), 0.3, 0.04, 0.10,
       "k_tx ~ k_tz < k_ty; k_rx < k_rz < k_ry"},
      {"screwdriver_side", "Fig 8", Translational({0, 1, 0}), Rotational({0, 1, 0}), 0.1, 0.015,
       0.20, "k_tx ~ k_tz < k_ty; k_rx ~ k_rz < k_ry"},
      {"screwdriver_top", "Fig 9", Translational({0, 1, 0}), Rotational({1, 0, 1}), 0.1, 0.015,
       0.20, "k_tx ~ k_tz < k_ty; k_ry < k_rx ~ k_rz"},
  };
}

std::unique_ptr<Diagram> BuildGraspDemonstration(const DemonstrationGrasp& g) {
  DiagramBuilder b;
  FreeBodyOptions body;
  body.mass = g.mass;
  body.inertia = CylinderInertia(g.mass, g.radius, g.length);
  body.gravity.setZero();  // the demonstrator carries the weight
  auto* object = b.AddNamedSystem<FreeBody>("object", body);
  PoseSpringDamperOptions grasp;
  grasp.stiffness = GraspStiffness(g);
  grasp.damping = GraspDamping(g);
  auto* hand = b.AddNamedSystem<PoseSpringDamper>("grasp", grasp);
  b.Connect(*object, "pose", *hand, "pose");
  b.Connect(*object, "velocity", *hand, "velocity");
  b.Connect(*hand, "wrench", *object, "contact_wrench");
  auto* pushes = b.AddNamedSystem<Mux>("perturbation", std::vector<int>(6, 1));
  const char* axes[] = {"fx", "fy", "fz", "tx", "ty", "tz"};
  for (int i = 0; i < 6; ++i) {
    SignalGeneratorOptions o;
    o.amplitude = i < 3 ? kPushForce : kPushTorque;
    o.sample_period = kPushPeriod;
    o.seed = static_cast<std::uint64_t>(i) + 1;
    auto* push = b.AddNamedSystem<SignalGenerator>(std::string("push_") + axes[i],
                                                   Waveform::kRandom, o, i < 3 ? "N" : "N*m");
    b.Connect(*push, "y", *pushes, "u" + std::to_string(i));
  }
  b.Connect(*pushes, "y", *object, "external_wrench");
  b.ExportOutput(object->get_output_port("pose"), "pose");
  b.ExportOutput(pushes->get_output_port("y"), "perturbation");
  return b.Build("grasp_demonstration");
}

Matrix DemonstrationDisplacements(const SignalLog& log) {
  const int rows = log.rows();
  Matrix x(rows, 6);
  const char* names[] = {"pose[0]", "pose[1]", "pose[2]", "pose[3]",
                         "pose[4]", "pose[5]", "pose[6]"};
  std::vector<int> col;
  for (const char* n : names) col.push_back(log.ColumnIndex(n));
  for (int r = 0; r < rows; ++r) {
    for (int i = 0; i < 3; ++i) x(r, i) = log.value(r, col[i]);
    const Eigen::Matrix3d R = Eigen::Quaterniond(log.value(r, col[3]), log.value(r, col[4]),
                                                 log.value(r, col[5]), log.value(r, col[6]))
                                  .normalized()
                                  .toRotationMatrix();
    x(r, 3) = std::atan2(R(2, 1), R(2, 2));                // roll
    x(r, 4) = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));  // pitch
    x(r, 5) = std::atan2(R(1, 0), R(0, 0));                // yaw
  }
  return x;
}

namespace {

DiagramEntry DemonstrationEntry(const DemonstrationGrasp& g, const std::string& name) {
  DiagramEntry e;
  e.name = name;
  e.paper = "002";
  e.description = "Section IV.A's demonstration, simulated: the " + g.name +
                  " held by a demonstrator's anisotropic grasp and perturbed at random, recorded "
                  "at 240 Hz for eq 9";
  e.duration = kDuration;
  e.simulator.integrator = "cvode-bdf";
  e.simulator.rtol = 1e-6;
  e.simulator.atol = 1e-9;
  e.log_period = kLogPeriod;
  e.build = [g] { return BuildGraspDemonstration(g); };
  e.units = {{"pose", "m"}, {"perturbation", "N"}};
  return e;
}

// Eq 9's diagonal stiffness of one demonstration, each group divided by its smallest entry.
struct Relative {
  Eigen::Vector3d translational, rotational;
};
Relative RelativeStiffness(const Eigen::VectorXd& k) {
  return {k.head<3>() / k.head<3>().minCoeff(), k.tail<3>() / k.tail<3>().minCoeff()};
}

// Least-squares slope of log(learned) against log(demonstrated) over one group's axes: eq 9
// assumes variance ~ 1/k, i.e. a slope of 1.
double LogSlope(const Eigen::Vector3d& demonstrated, const Eigen::Vector3d& learned) {
  const Eigen::Array3d x = demonstrated.array().log(), y = learned.array().log();
  const double mx = x.mean(), my = y.mean();
  const double sxx = ((x - mx) * (x - mx)).sum();
  return sxx > 0 ? ((x - mx) * (y - my)).sum() / sxx : 1.0;
}

std::string Triple(const Eigen::Vector3d& v) {
  char text[80];
  std::snprintf(text, sizeof text, "(%.3g, %.3g, %.3g)", v[0], v[1], v[2]);
  return text;
}

// The orderings of the demonstrator's group recovered: every pair that differs by more than a
// factor 1.5 keeps its order, every pair within 1.1 stays within 1.3 (the captions' "~").
bool SameOrdering(const Eigen::Vector3d& demonstrated, const Eigen::Vector3d& learned) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double d = demonstrated[i] / demonstrated[j], l = learned[i] / learned[j];
      if (d > 1.5 && !(l > 1)) return false;
      if (d < 1.1 && d > 1 / 1.1 && !(l < 1.3 && l > 1 / 1.3)) return false;
    }
  return true;
}

StudyEntry RelativeStiffnessStudy() {
  StudyEntry study;
  study.name = "robust_grasp_relative_stiffness";
  study.paper = "002";
  study.description =
      "Figs 6-9: eq 9 on 12,000 samples of each simulated demonstration (glass, cup, "
      "screwdriver side and top grasps) against the demonstrator's own stiffness; whether the "
      "captions' orderings are recovered, and eq 9's assumption variance ~ 1/k";
  study.run = [] {
    std::vector<KeyFigure> figures;
    // A control that isolates the cause of any mismatch: pushes held 1 s (quasi-static: far
    // slower than every axis's natural period, 0.05-0.5 s) over 600 s, where Sigma = K^-1 S K^-1
    // and eq 9 must give K^2 / S -- a slope of 2 whatever the inertias.
    struct Case {
      const char* label;
      double push_period, duration;
    };
    const Case cases[] = {{"", kPushPeriod, kDuration}, {" (slow pushes, 1 s)", 1.0, 600.0}};
    for (const DemonstrationGrasp& g : DemonstrationGrasps())
      for (const Case& c : cases) {
        const PreparedDiagram prepared(DemonstrationEntry(g, "grasp_demonstration_" + g.name));
        RunRequest request = prepared.DefaultRequest();
        request.t_final = c.duration;
        for (const char* axis : {"fx", "fy", "fz", "tx", "ty", "tz"})
          request.parameters.push_back({std::string("push_") + axis + ".sample_period",
                                        Matrix::Constant(1, 1, c.push_period)});
        const RunResult r = prepared.Run(request);
        if (!r.ok) throw SimulationError("robust_grasp_relative_stiffness: " + r.error);
        const Matrix x = DemonstrationDisplacements(r.log);
        const Eigen::VectorXd k =
            learning::StiffnessFromPerturbations(x, Eigen::VectorXd::Zero(6), 1.0).diagonal();
        const Relative learned = RelativeStiffness(k);
        const Relative demonstrated = RelativeStiffness(GraspStiffness(g));
        const bool translation = SameOrdering(demonstrated.translational, learned.translational);
        const bool rotation = SameOrdering(demonstrated.rotational, learned.rotational);
        const std::string label = g.figure + " " + g.name + c.label;
        figures.push_back({label + ": orderings recovered (translation and rotation)",
                           translation && rotation ? 1.0 : 0.0, "1", g.ordering,
                           "learned k_t " + Triple(learned.translational) + " against " +
                               Triple(demonstrated.translational) + "; k_r " +
                               Triple(learned.rotational) + " against " +
                               Triple(demonstrated.rotational) + " (each / its smallest)",
                           g.figure +
                               ": eq 9 on a perturbed demonstration recovers the grasp's "
                               "stiffness ordering (" +
                               g.name + c.label + ")",
                           Verdict(translation && rotation)});
        figures.push_back({label + ": slope of log(learned) on log(demonstrated), translation",
                           LogSlope(demonstrated.translational, learned.translational), "1", "",
                           "1 if the variance went as 1/k (eq 9's assumption)"});
        figures.push_back({label + ": the same, rotation",
                           LogSlope(demonstrated.rotational, learned.rotational), "1", "", ""});
        figures.push_back({label + ": samples", static_cast<double>(x.rows()), "1",
                           "more than 10,000 at 240 Hz", ""});
      }
    return figures;
  };
  return study;
}

}  // namespace

void RegisterGraspDemonstrations(DiagramRegistry* registry) {
  registry->Add(DemonstrationEntry(DemonstrationGrasps().front(), "grasp_demonstration"));
  registry->AddStudy(RelativeStiffnessStudy());
}

}  // namespace handsim

HANDSIM_REGISTER_DIAGRAMS(RegisterGraspDemonstrations);
