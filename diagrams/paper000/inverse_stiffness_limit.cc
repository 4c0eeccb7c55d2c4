// Paper 000's inverse stiffness model at its limit (issue 19), as a study: is the strategy's step 2
// (K_x : K_y of 10 asked) and step 3 (compliance centre at the 40 mm bolt tip asked) short of what
// is asked because of the local solver or because of the hand? It compares the local solver
// (stiffness::SolveJointStiffness) with two global searches of the same distance over the same
// joint-stiffness box (NLopt's MLSL multistart and DIRECT-L), and tabulates what the hand can
// realise at all -- the largest K_x / K_y (alone, and with the rotational stiffnesses about Ox and
// Oy held at k_rot_high) and the highest compliance centre -- against the bound ratio
// k_max / k_min, with the strategy's k_min. A study writes no plot: the table is its key figures.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "blocks/stiffness/achievable_stiffness.h"
#include "blocks/stiffness/stiffness_subsystem.h"
#include "diagrams/registry.h"
#include "framework/check.h"
#include "plants/assembly/three_finger_bolt_grasp.h"

namespace handsim {

namespace {

using stiffness::AchievableExtreme;
using stiffness::ComplianceCentreHeight;
using stiffness::InverseStiffnessResult;
using stiffness::LateralStiffnessRatio;

// The bound ratios k_max / k_min of the table (the strategy's own is 1000).
constexpr double kBoundRatios[] = {10, 100, 1000, 1e4, 1e5};

// Three significant digits, for the notes.
std::string Short(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", x);
  return text;
}

std::string Joints(const Eigen::VectorXd& k) {
  std::string text = "k =";
  for (Eigen::Index j = 0; j < k.size(); ++j) text += " " + Short(k[j]);
  return text + " N*m/rad";
}

std::vector<KeyFigure> RunInverseStiffnessLimit() {
  const stiffness::HandStiffnessModel hand = assembly::ThreeFingerBoltGrasp();
  const StiffnessStrategySettings settings;
  stiffness::InverseStiffnessOptions options;
  options.k_min = settings.joint_stiffness_min;
  options.k_max = settings.joint_stiffness_max;
  solvers::GlobalBoxSearchOptions multistart, direct;
  direct.algorithm = solvers::GlobalBoxAlgorithm::kDirect;

  std::vector<KeyFigure> k;
  const std::string desired_ratio = FormatNumber(settings.k_high / settings.k_low);
  for (int step : {2, 3}) {
    const std::string s = "step " + std::to_string(step) + ": ";
    const stiffness::Matrix6d desired = StiffnessSubsystem::DesiredGraspStiffness(step, settings);
    const InverseStiffnessResult local = stiffness::SolveJointStiffness(hand, desired, options);
    const InverseStiffnessResult global_m =
        stiffness::SolveJointStiffnessGlobally(hand, desired, options, multistart);
    const InverseStiffnessResult global_d =
        stiffness::SolveJointStiffnessGlobally(hand, desired, options, direct);
    k.push_back({s + "distance, local solver", local.residual, "1", "",
                 "||log(K_d^-1/2 K_C K_d^-1/2)||_F; " + Joints(local.joint_stiffness)});
    k.push_back({s + "distance, global (MLSL multistart)", global_m.residual, "1", "",
                 "relative gap to the local solver " +
                     Short((local.residual - global_m.residual) / global_m.residual) +
                     " (> 0: the global search does better); " + Joints(global_m.joint_stiffness)});
    k.push_back({s + "distance, global (DIRECT-L)", global_d.residual, "1", "",
                 "relative gap to the local solver " +
                     Short((local.residual - global_d.residual) / global_d.residual)});
    if (step == 2) {
      const double realised = LateralStiffnessRatio(local.grasp_stiffness);
      k.push_back({s + "K_x / K_y, local solver", realised, "1", "",
                   "asked " + desired_ratio + " (k_high / k_low)",
                   "Step 2: the inverse model realises step 2's grasp stiffness, K_x : K_y = " +
                       desired_ratio + " with the other axes as asked",
                   Verdict(realised >= settings.k_high / settings.k_low)});
      k.push_back({s + "K_x / K_y, global optimum of the distance",
                   LateralStiffnessRatio(global_m.grasp_stiffness), "1", "",
                   "asked " + desired_ratio});
    } else {
      k.push_back(
          {s + "compliance-centre height, local solver",
           ComplianceCentreHeight(local.grasp_stiffness), "m", "",
           "asked " + FormatNumber(settings.compliance_centre_offset) + " m (the bolt tip)"});
      k.push_back({s + "compliance-centre height, global optimum of the distance",
                   ComplianceCentreHeight(global_m.grasp_stiffness), "m", "",
                   "asked " + FormatNumber(settings.compliance_centre_offset) + " m"});
    }
  }

  // Step 2's compromise moved by the weights: the other four axes (z, rx, ry, rz) weighted w.
  const stiffness::Matrix6d step2 = StiffnessSubsystem::DesiredGraspStiffness(2, settings);
  for (double w : {0.5, 0.3, 0.1}) {
    stiffness::InverseStiffnessOptions weighted = options;
    weighted.weights << 1, 1, w, w, w, w;
    const InverseStiffnessResult local = stiffness::SolveJointStiffness(hand, step2, weighted);
    const InverseStiffnessResult global =
        stiffness::SolveJointStiffnessGlobally(hand, step2, weighted, multistart);
    const stiffness::Matrix6d& K = local.grasp_stiffness;
    k.push_back({"step 2 with weights (1, 1, w, w, w, w), w = " + FormatNumber(w) +
                     ": K_x / K_y, local solver",
                 LateralStiffnessRatio(K), "1", "",
                 "distance local " + Short(local.residual) + ", global " + Short(global.residual) +
                     "; K_x " + Short(K(0, 0)) + ", K_y " + Short(K(1, 1)) + ", K_z " +
                     Short(K(2, 2)) + " N/m, K_rx " + Short(K(3, 3)) + ", K_ry " + Short(K(4, 4)) +
                     " N*m/rad (asked " + FormatNumber(settings.k_high) + ", " +
                     FormatNumber(settings.k_low) + ", " + FormatNumber(settings.k_axial) +
                     " N/m, " + FormatNumber(settings.k_rot_high) + " N*m/rad)"});
  }

  // What any joint stiffness in the box can realise, against the bounds.
  for (double bound_ratio : kBoundRatios) {
    const double k_min = settings.joint_stiffness_min, k_max = k_min * bound_ratio;
    const std::string b = "k_max / k_min = " + FormatNumber(bound_ratio) + " (k_max " +
                          FormatNumber(k_max) + " N*m/rad): ";
    const AchievableExtreme ratio = stiffness::MaximiseLateralStiffnessRatio(hand, k_min, k_max);
    const AchievableExtreme held =
        stiffness::MaximiseLateralStiffnessRatio(hand, k_min, k_max, {}, settings.k_rot_high);
    const AchievableExtreme centre = stiffness::MaximiseComplianceCentreHeight(hand, k_min, k_max);
    // The claims are judged at the registered bounds, the hand the strategy runs on.
    const bool registered =
        std::abs(bound_ratio * k_min - settings.joint_stiffness_max) < 1e-9 * k_max;
    k.push_back({b + "largest K_x / K_y", ratio.value, "1", "",
                 "K_x " + Short(ratio.grasp_stiffness(0, 0)) + " N/m, K_y " +
                     Short(ratio.grasp_stiffness(1, 1)) + " N/m, K_rx " +
                     Short(ratio.grasp_stiffness(3, 3)) + ", K_ry " +
                     Short(ratio.grasp_stiffness(4, 4)) + " N*m/rad there; " +
                     Joints(ratio.joint_stiffness),
                 registered ? "Step 2's K_x : K_y = " + desired_ratio +
                                  " is within the hand's reach, the other axes left free"
                            : "",
                 registered ? Verdict(ratio.value >= settings.k_high / settings.k_low)
                            : ClaimVerdict::kNone});
    k.push_back({b + "largest K_x / K_y with K_rx, K_ry >= k_rot_high", held.value, "1", "",
                 "k_rot_high = " + FormatNumber(settings.k_rot_high) + " N*m/rad; " +
                     Joints(held.joint_stiffness)});
    k.push_back({b + "highest compliance centre", centre.value, "m", "",
                 "step 3 asks " + FormatNumber(settings.compliance_centre_offset) + " m; " +
                     Joints(centre.joint_stiffness),
                 registered ? "Step 3: the hand's joint stiffnesses put the compliance centre " +
                                  FormatNumber(settings.compliance_centre_offset) +
                                  " m from the grasp, at the bolt tip"
                            : "",
                 registered ? Verdict(centre.value >= settings.compliance_centre_offset)
                            : ClaimVerdict::kNone});
  }
  return k;
}

}  // namespace

void RegisterInverseStiffnessLimit(DiagramRegistry* registry) {
  StudyEntry study;
  study.name = "inverse_stiffness_limit";
  study.paper = "000";
  study.description =
      "The inverse stiffness model at its limit: the local solver against global searches (NLopt "
      "MLSL multistart, DIRECT-L) of the same distance over the joint-stiffness box for steps 2 "
      "and 3, and the largest K_x / K_y and compliance-centre height any joint stiffness realises, "
      "against the bound ratio k_max / k_min (k_min = 0.05 N*m/rad)";
  study.run = RunInverseStiffnessLimit;
  registry->AddStudy(study);
}

}  // namespace handsim

HANDSIM_REGISTER_DIAGRAMS(RegisterInverseStiffnessLimit);
