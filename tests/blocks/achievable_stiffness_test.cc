// Paper 000's inverse stiffness model at its limit: the global search of the joint-stiffness box
// (SolveJointStiffnessGlobally) recovers a joint stiffness that realises the desired grasp exactly
// and agrees with the local solver (SolveJointStiffness) on the strategy's three steps, and the
// largest K_x / K_y and compliance-centre height over the box (achievable_stiffness.h) are at least
// what any sampled joint stiffness realises and at least what the inverse model's steps reach.
#include "blocks/stiffness/achievable_stiffness.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "blocks/stiffness/stiffness_subsystem.h"
#include "plants/assembly/three_finger_bolt_grasp.h"

using namespace handsim;
using namespace handsim::stiffness;
using assembly::ThreeFingerBoltGrasp;
using Catch::Contains;

namespace {

constexpr solvers::GlobalBoxAlgorithm kAlgorithms[] = {solvers::GlobalBoxAlgorithm::kMultistart,
                                                       solvers::GlobalBoxAlgorithm::kDirect};

solvers::GlobalBoxSearchOptions Search(solvers::GlobalBoxAlgorithm algorithm) {
  solvers::GlobalBoxSearchOptions search;
  search.algorithm = algorithm;
  return search;
}

// Joint stiffnesses drawn log-uniformly in [k_min, k_max] (seeded), 9 joints each.
std::vector<Eigen::VectorXd> SampledJointStiffnesses(int count, double k_min, double k_max) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> u(std::log(k_min), std::log(k_max));
  std::vector<Eigen::VectorXd> samples;
  for (int s = 0; s < count; ++s) {
    Eigen::VectorXd k(9);
    for (int j = 0; j < 9; ++j) k[j] = std::exp(u(random));
    samples.push_back(k);
  }
  return samples;
}

}  // namespace

TEST_CASE("the global inverse model recovers a joint stiffness that realises the grasp exactly") {
  // The closed-form case: a desired grasp stiffness that the forward model (eq 5-11) makes from a
  // known k inside the box, so that the global minimum of the distance is 0, at that k.
  const HandStiffnessModel hand = ThreeFingerBoltGrasp();
  Eigen::VectorXd truth(9);
  truth << 0.3, 12, 0.07, 4.5, 0.9, 30, 0.12, 2.2, 7.7;  // N*m/rad, spread over the box
  const Matrix6d desired = GraspStiffness(hand, truth);
  for (const solvers::GlobalBoxAlgorithm algorithm : kAlgorithms) {
    INFO("algorithm " << static_cast<int>(algorithm));
    const InverseStiffnessResult r =
        SolveJointStiffnessGlobally(hand, desired, {}, Search(algorithm));
    CHECK(r.residual < 1e-8);
    for (int j = 0; j < 9; ++j) CHECK(r.joint_stiffness[j] == Approx(truth[j]).epsilon(1e-6));
    CHECK(GraspStiffnessDistance(r.grasp_stiffness, desired) < 1e-8);
  }
  // Same checks of the arguments as the local solver.
  InverseStiffnessOptions crossed;
  crossed.k_min = 10;
  crossed.k_max = 1;
  CHECK_THROWS_WITH(SolveJointStiffnessGlobally(hand, desired, crossed),
                    Contains("SolveJointStiffnessGlobally") && Contains("must not exceed k_max"));
}

TEST_CASE("the local inverse model is at the global optimum of the strategy's three steps") {
  // Measured: the local and the global residuals agree to 9 digits in step 1 (0.7808) and differ
  // by less than 4e-13 of themselves in steps 2 and 3 (1.2322, 5.6828; study
  // inverse_stiffness_limit), and their joint stiffnesses agree; the tolerance is 1e-6.
  const HandStiffnessModel hand = ThreeFingerBoltGrasp();
  const StiffnessStrategySettings settings;
  InverseStiffnessOptions options;
  options.k_min = settings.joint_stiffness_min;
  options.k_max = settings.joint_stiffness_max;
  for (int step = 1; step <= 3; ++step) {
    INFO("step " << step);
    const Matrix6d desired = StiffnessSubsystem::DesiredGraspStiffness(step, settings);
    const InverseStiffnessResult local = SolveJointStiffness(hand, desired, options);
    for (const solvers::GlobalBoxAlgorithm algorithm : kAlgorithms) {
      INFO("algorithm " << static_cast<int>(algorithm));
      const InverseStiffnessResult global =
          SolveJointStiffnessGlobally(hand, desired, options, Search(algorithm));
      CHECK(local.residual <= global.residual * (1 + 1e-6));
      CHECK(global.residual <= local.residual * (1 + 1e-6));
      CHECK((global.joint_stiffness.array().log() - local.joint_stiffness.array().log())
                .abs()
                .maxCoeff() < 1e-3);
    }
  }
}

TEST_CASE(
    "the largest K_x / K_y and compliance-centre height bound every sampled joint stiffness") {
  const HandStiffnessModel hand = ThreeFingerBoltGrasp();
  const StiffnessStrategySettings settings;
  const double k_min = settings.joint_stiffness_min, k_max = settings.joint_stiffness_max;
  double sampled_ratio = 0, sampled_centre = -1;
  for (const Eigen::VectorXd& k : SampledJointStiffnesses(2000, k_min, k_max)) {
    const Matrix6d K = GraspStiffness(hand, k);
    sampled_ratio = std::max(sampled_ratio, LateralStiffnessRatio(K));
    sampled_centre = std::max(sampled_centre, ComplianceCentreHeight(K));
  }
  const StiffnessSubsystem block(hand, settings);
  const double step2_ratio = LateralStiffnessRatio(block.solution(2).grasp_stiffness);
  const double step3_centre = ComplianceCentreHeight(block.solution(3).grasp_stiffness);
  for (const solvers::GlobalBoxAlgorithm algorithm : kAlgorithms) {
    INFO("algorithm " << static_cast<int>(algorithm));
    const AchievableExtreme ratio =
        MaximiseLateralStiffnessRatio(hand, k_min, k_max, Search(algorithm));
    const AchievableExtreme centre =
        MaximiseComplianceCentreHeight(hand, k_min, k_max, Search(algorithm));
    // What they report is what their joint stiffness realises, within the box.
    CHECK(ratio.joint_stiffness.minCoeff() >= k_min);
    CHECK(ratio.joint_stiffness.maxCoeff() <= k_max);
    CHECK(
        ratio.value ==
        Approx(LateralStiffnessRatio(GraspStiffness(hand, ratio.joint_stiffness))).epsilon(1e-12));
    CHECK(centre.value ==
          Approx(ComplianceCentreHeight(GraspStiffness(hand, centre.joint_stiffness)))
              .epsilon(1e-12));
    // No sample does better, and neither does the inverse model's answer.
    CHECK(ratio.value >= sampled_ratio);
    CHECK(centre.value >= sampled_centre);
    CHECK(ratio.value >= step2_ratio);
    CHECK(centre.value >= step3_centre);
    // Measured (k_max / k_min = 1000): K_x / K_y up to 63.5 (finger 0's abduction at k_max, all
    // else at k_min) and the centre at most 25.8 mm, short of step 3's 40 mm bolt tip.
    CHECK(ratio.value == Approx(63.55).epsilon(0.01));
    CHECK(centre.value == Approx(0.02579).epsilon(0.01));
    CHECK(centre.value < settings.compliance_centre_offset);
  }
}

TEST_CASE(
    "K_x / K_y with the rotational stiffnesses held high, and the limits against the bounds") {
  const HandStiffnessModel hand = ThreeFingerBoltGrasp();
  const StiffnessStrategySettings settings;
  const double k_min = settings.joint_stiffness_min, k_max = settings.joint_stiffness_max;
  const double k_rot = settings.k_rot_high;
  const AchievableExtreme held = MaximiseLateralStiffnessRatio(hand, k_min, k_max, {}, k_rot);
  CHECK(held.grasp_stiffness(3, 3) >= k_rot * (1 - 1e-9));
  CHECK(held.grasp_stiffness(4, 4) >= k_rot * (1 - 1e-9));
  // Every sample that holds the rotations realises no more (independent of the search).
  double sampled = 0;
  int feasible = 0;
  for (const Eigen::VectorXd& k : SampledJointStiffnesses(2000, k_min, k_max)) {
    const Matrix6d K = GraspStiffness(hand, k);
    if (K(3, 3) < k_rot || K(4, 4) < k_rot) continue;
    ++feasible;
    sampled = std::max(sampled, LateralStiffnessRatio(K));
  }
  CHECK(feasible > 10);
  CHECK(held.value >= sampled);
  // Measured: 34.8, still 14 times the 2.51 of the inverse model's step 2, which trades K_x / K_y
  // against the other axes of the distance; less than without the rotational requirement.
  CHECK(held.value == Approx(34.75).epsilon(0.01));
  CHECK(held.value < MaximiseLateralStiffnessRatio(hand, k_min, k_max).value);
  // A wider box reaches at least as much; a narrower one no more. Measured for k_max / k_min =
  // 10, 100, 1000: K_x / K_y 2.62, 7.77, 63.5; centre 15.2, 24.3, 25.8 mm.
  const double narrow_ratio = MaximiseLateralStiffnessRatio(hand, k_min, 10 * k_min).value;
  const double narrow_centre = MaximiseComplianceCentreHeight(hand, k_min, 10 * k_min).value;
  CHECK(narrow_ratio == Approx(2.624).epsilon(0.01));
  CHECK(narrow_centre == Approx(0.01520).epsilon(0.01));
  CHECK(narrow_centre < MaximiseComplianceCentreHeight(hand, k_min, k_max).value);
  // Refused: bad bounds, a negative rotational requirement, one no k meets.
  CHECK_THROWS_WITH(MaximiseLateralStiffnessRatio(hand, 1, 0.5), Contains("0 < k_min <= k_max"));
  CHECK_THROWS_WITH(MaximiseLateralStiffnessRatio(hand, k_min, k_max, {}, -1),
                    Contains("min_rotational_stiffness"));
  CHECK_THROWS_WITH(MaximiseLateralStiffnessRatio(hand, k_min, k_max, {}, 1e3),
                    Contains("no feasible point"));
  CHECK_THROWS_AS(ComplianceCentreHeight(-Matrix6d::Identity()), std::invalid_argument);
}
