// Paper 004's teaching interfaces against closed forms. The perturbation interface fed a sinusoid
// of amplitude A at frequency f along a unit direction u: after its band-pass filter the signal is
// A |H(f)| sin(.) u, whose covariance over a window of whole periods is (A |H|)^2 / 2 u u^T, so
// eq 8-10 give K = k(lambda) u u^T + k_max (I - u u^T). |H| is the analogue Butterworth magnitude
// at the pre-warped frequency (the bilinear transform maps it exactly), computed here from its
// formula, not from the filter. Out of band the stiffness stays k_max; in joint space only the
// wiggled joint softens; with grasp pressure eq 12 is checked at and between its thresholds. The
// skin (eq 11), the simulated teacher and its proximity grip (the pouring task's teaching runs)
// against their formulas by hand.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "blocks/learning/perturbation_interface.h"
#include "blocks/sensors/artificial_skin.h"
#include "blocks/sources/constant.h"
#include "blocks/sources/proximity_grip.h"
#include "blocks/sources/simulated_teacher.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"

using namespace handsim;
using Catch::Contains;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kPeriod = 0.002;  // paper 004's dt

// |H(f)|^2 of a Butterworth band-pass of order n per edge, bilinear with pre-warped edges:
// 1 / (1 + (w_l / w)^(2n)) * 1 / (1 + (w / w_h)^(2n)), w = tan(pi f T).
double GainSquared(double f, double low, double high, int order) {
  const double w = std::tan(kPi * f * kPeriod);
  const double wl = std::tan(kPi * low * kPeriod);
  const double wh = std::tan(kPi * high * kPeriod);
  return 1.0 / (1.0 + std::pow(wl / w, 2 * order)) / (1.0 + std::pow(w / wh, 2 * order));
}

double Eq8(double lambda, double k_min, double k_max, double low, double high) {
  if (lambda <= low) return k_max;
  if (lambda >= high) return k_min;
  return k_max - (k_max - k_min) * (lambda - low) / (high - low);
}

struct Run {
  PerturbationInterfaceOptions options;
  double frequency = 6;
  double amplitude = 2;  // [N]
  Eigen::Vector3d direction{1.0 / 3, 2.0 / 3, 2.0 / 3};
  double lambda_low = 0.5, lambda_high = 3.0;  // [N^2]
  double psi = -1;                             // < 0: no pressure input

  Run() {
    options.band_low = 2;
    options.band_high = 10;
    options.window = 1.0;  // whole periods of every frequency used here
    options.interaction_unit = "N";
  }
  // The block's "stiffness" at time t.
  Vector StiffnessAt(double t) {
    DiagramBuilder b;
    SimulatedTeacherOptions teach;
    teach.frequencies = Vector::Constant(1, frequency);
    teach.durations = Vector::Constant(1, 1e4);
    teach.grip_forces = Vector::Zero(1);
    teach.amplitude = amplitude;
    teach.direction = direction;
    auto* teacher = b.AddNamedSystem<SimulatedTeacher>("teacher", teach);
    options.pressure = psi >= 0;
    auto* block = b.AddNamedSystem<PerturbationInterface>("interface", options);
    b.Connect(teacher->get_output_port("force"), block->get_input_port("interaction"));
    if (psi >= 0) {
      auto* pressure = b.AddNamedSystem<Constant>("psi", psi, "Pa");
      b.Connect(*pressure, "y", *block, "grasp_pressure");
    }
    b.ExportOutput(block->get_output_port("stiffness"), "stiffness");
    auto diagram = b.Build("run");
    auto context = diagram->CreateDefaultContext();
    Context& own = context->GetMutableSubsystemContext(*block);
    own.SetNumericParameter(block->GetParameterIndex("lambda_low"), lambda_low);
    own.SetNumericParameter(block->GetParameterIndex("lambda_high"), lambda_high);
    if (psi >= 0) {
      own.SetNumericParameter(block->GetParameterIndex("psi_low"), 2000.0);
      own.SetNumericParameter(block->GetParameterIndex("psi_high"), 10000.0);
    }
    Simulator sim(*diagram, std::move(context));
    sim.AdvanceTo(t);
    return diagram->get_output_port("stiffness").Eval(sim.get_context());
  }
};

}  // namespace

TEST_CASE("a wiggle in band along u lowers the Cartesian stiffness along u only (eq 7-10)") {
  Run run;
  const Vector k = run.StiffnessAt(4.0);  // the filter's transient has decayed by e^-14
  const Eigen::Map<const Eigen::Matrix3d> K(k.data());
  const double lambda = run.amplitude * run.amplitude / 2 * GainSquared(6, 2, 10, 4);
  const double k_u = Eq8(lambda, 70, 1000, run.lambda_low, run.lambda_high);
  INFO("lambda = " << lambda << " N^2, k along u = " << k_u << " N/m, K =\n" << K);
  REQUIRE(k_u < 900);  // the case tests a real decrease
  const Eigen::Vector3d u = run.direction;
  const Eigen::Matrix3d expected =
      k_u * u * u.transpose() + 1000 * (Eigen::Matrix3d::Identity() - u * u.transpose());
  CHECK((K - expected).cwiseAbs().maxCoeff() < 1e-3 * 1000);
  CHECK(u.dot(K * u) == Approx(k_u).epsilon(1e-4));
  const Eigen::Vector3d across = Eigen::Vector3d(2, -1, 0).normalized();  // perpendicular to u
  CHECK(across.dot(K * across) == Approx(1000).epsilon(1e-6));
}

TEST_CASE("wiggles below and above the band leave the stiffness at k_max") {
  for (const double f : {1.0, 20.0}) {
    Run run;
    run.frequency = f;
    // Through the band's edges the variance is (A^2 / 2) / 257 here, below lambda_low.
    REQUIRE(run.amplitude * run.amplitude / 2 * GainSquared(f, 2, 10, 4) < run.lambda_low);
    const Vector k = run.StiffnessAt(4.0);
    const Eigen::Map<const Eigen::Matrix3d> K(k.data());
    INFO("f = " << f << " Hz, K =\n" << K);
    CHECK((K - 1000 * Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-9);
  }
}

TEST_CASE("in joint space only the wiggled joint softens, by eq 8 of its variance") {
  Run run;
  run.options.space = StiffnessSpace::kJoint;
  run.direction = Eigen::Vector3d(0, 1, 0);
  run.amplitude = 1.5;
  const Vector k = run.StiffnessAt(4.0);
  const double lambda = run.amplitude * run.amplitude / 2 * GainSquared(6, 2, 10, 4);
  REQUIRE(k.size() == 3);
  CHECK(k[0] == Approx(1000));
  CHECK(k[1] == Approx(Eq8(lambda, 70, 1000, run.lambda_low, run.lambda_high)).epsilon(1e-4));
  CHECK(k[2] == Approx(1000));
}

TEST_CASE("grasp pressure: eq 12 at and between its thresholds, clipped to k_max") {
  // psi_low = 2000 Pa, psi_high = 10000 Pa, k_d = 535 N/m; no wiggle (amplitude 0): lambda = 0.
  const double k_d = 535, k_max = 1000;
  const auto eq12 = [&](double psi, double lambda, double low, double high) {
    const double k = k_d + (k_max - k_d) / (10000.0 - 2000.0) * std::max(psi - 2000.0, 0.0) -
                     (k_d - 70) / (high - low) * std::max(lambda - low, 0.0);
    return std::clamp(k, 70.0, k_max);
  };
  for (const double psi : {0.0, 2000.0, 6000.0, 10000.0, 15000.0}) {
    Run run;
    run.amplitude = 0;
    run.psi = psi;
    const Vector k = run.StiffnessAt(0.1);
    const Eigen::Map<const Eigen::Matrix3d> K(k.data());
    INFO("psi = " << psi << " Pa");
    CHECK((K - eq12(psi, 0, 0.5, 3) * Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-9);
  }
  CHECK(eq12(6000, 0, 0.5, 3) == Approx(767.5));  // halfway from k_d to k_max
  CHECK(eq12(15000, 0, 0.5, 3) == 1000);          // unclipped it would be 1290.6 N/m
  SECTION("pressure and an in-band wiggle together") {
    Run run;
    run.psi = 6000;
    run.amplitude = 1.5;  // lambda ~ 1.1 N^2: between the thresholds
    const Vector k = run.StiffnessAt(4.0);
    const Eigen::Map<const Eigen::Matrix3d> K(k.data());
    const double lambda = run.amplitude * run.amplitude / 2 * GainSquared(6, 2, 10, 4);
    const Eigen::Vector3d u = run.direction;
    CHECK(u.dot(K * u) == Approx(eq12(6000, lambda, 0.5, 3)).epsilon(1e-4));
    const Eigen::Vector3d across = Eigen::Vector3d(2, -1, 0).normalized();
    CHECK(across.dot(K * across) == Approx(767.5).epsilon(1e-6));
  }
}

TEST_CASE("the perturbation interface refuses bad options and parameters, naming them") {
  PerturbationInterfaceOptions o;
  o.channels = 2;
  CHECK_THROWS_WITH(PerturbationInterface(o),
                    Contains("PerturbationInterface") && Contains("'channels'"));
  o = {};
  o.window = 0.002;
  CHECK_THROWS_WITH(PerturbationInterface(o), Contains("'window'"));
  o = {};
  o.band_high = 300;
  CHECK_THROWS_WITH(PerturbationInterface(o), Contains("'band_high'") && Contains("Nyquist"));
  Run run;
  run.lambda_low = 4;  // above lambda_high = 3
  CHECK_THROWS_WITH(run.StiffnessAt(0.01), Contains("interface") && Contains("'lambda_low'"));
}

TEST_CASE("the skin reads F / A under the palm, and eq 11 counts only a two-sided grasp") {
  ArtificialSkinOptions o;
  o.taxels_per_side = 5;
  o.covered_taxels = 3;
  ArtificialSkin skin(o);
  auto context = skin.CreateDefaultContext();  // A = 4e-3 m^2, epsilon = 2.5e3 Pa
  const auto read = [&](double agonist, double antagonist) {
    context->FixInputPort(0, Vector::Constant(1, agonist));
    context->FixInputPort(1, Vector::Constant(1, antagonist));
    return Vector(skin.get_output_port("readings").Eval(*context));
  };
  Vector r = read(20, 24);  // 5000 Pa and 6000 Pa: within epsilon
  CHECK(r.head(3).isApproxToConstant(5000));
  CHECK(r.segment(3, 2).isZero());
  CHECK(r.segment(5, 3).isApproxToConstant(6000));
  CHECK(r[10] == Approx(5500));  // (5000 + 6000) / 2
  r = read(20, 0);               // a push on one side: no grasp
  CHECK(r[10] == 0);
  r = read(40, 20);  // 10000 vs 5000 Pa: too unequal
  CHECK(r[10] == 0);
  r = read(-5, 1000);  // no tension; clipped at the 1e5 Pa full scale
  CHECK(r[0] == 0);
  CHECK(r[5] == Approx(1e5));
}

TEST_CASE("the simulated teacher's wiggle and grip follow its schedule's closed form") {
  SimulatedTeacherOptions o;
  o.frequencies = Vector(2);
  o.frequencies << 3, 12;
  o.durations = Vector(2);
  o.durations << 0.5, 1.0;
  o.grip_forces = Vector(2);
  o.grip_forces << 0, 20;
  o.amplitude = 10;
  o.direction = Eigen::Vector3d(0, 3, 4);  // unit (0, 0.6, 0.8)
  o.start_time = 0.2;
  SimulatedTeacher teacher(o);
  auto context = teacher.CreateDefaultContext();
  const auto at = [&](double t) {
    context->SetTime(t);
    return Vector(teacher.get_output_port("all").Eval(*context));
  };
  CHECK(at(0.1).isZero());
  Vector y = at(0.5);  // 0.3 s into phase 1
  double force = 10 * std::sin(2 * kPi * 3 * 0.3);
  CHECK(y[0] == 0);
  CHECK(y[1] == Approx(0.6 * force));
  CHECK(y[2] == Approx(0.8 * force));
  CHECK(y.segment(3, 3).isZero());
  CHECK(y[6] == 0);
  CHECK(y[7] == 3);
  y = at(0.96);  // 0.26 s into phase 2, after 1.5 cycles of phase 1
  force = 10 * std::sin(2 * kPi * (1.5 + 12 * 0.26));
  CHECK(y[1] == Approx(0.6 * force));
  CHECK(y[2] == Approx(0.8 * force));
  CHECK(y[6] == 20);
  CHECK(y[7] == 12);
  // The wiggle runs on through the phase change: 1e-9 s apart, nearly equal.
  CHECK(std::abs(at(0.7 + 1e-9)[2] - at(0.7 - 1e-9)[2]) < 1e-6);
  CHECK(at(1.8).isZero());  // the schedule is over
  o.durations[1] = 0;
  CHECK_THROWS_WITH(SimulatedTeacher(o), Contains("'durations'[1]"));
}

TEST_CASE("the proximity grip is F_max near the target, 0 far from it, half-way at the middle") {
  ProximityGripOptions o;
  o.max_force = 40;
  o.start_distance = 0.15;
  o.full_distance = 0.05;
  ProximityGrip grip(o);
  auto context = grip.CreateDefaultContext();
  const Eigen::Vector3d target(0.6, 0.1, -0.2);
  context->FixInputPort(1, Vector(target));
  const auto at = [&](const Eigen::Vector3d& offset) {
    context->FixInputPort(0, Vector(target + offset));
    return grip.get_output_port("grip_force").Eval(*context)[0];
  };
  // The distance is the Euclidean norm: (0.03, 0.04, 0) is 0.05 m away, (0.06, 0.08, 0) 0.1 m.
  CHECK(at(Eigen::Vector3d::Zero()) == 40);
  CHECK(at(Eigen::Vector3d(0.03, 0.04, 0)) == Approx(40));
  CHECK(at(Eigen::Vector3d(0.06, 0.08, 0)) == Approx(20));  // (1 + cos(pi / 2)) / 2 = 1/2
  // A quarter of the way from full to start: (1 + cos(pi / 4)) / 2 = 0.8536.
  CHECK(at(Eigen::Vector3d(0, 0, -0.075)) == Approx(40 * (1 + std::sqrt(0.5)) / 2));
  CHECK(at(Eigen::Vector3d(0.09, 0.12, 0)) == 0);  // 0.15 m
  CHECK(at(Eigen::Vector3d(1, 0, 0)) == 0);
  o.full_distance = 0.2;
  CHECK_THROWS_WITH(ProximityGrip(o), Contains("full_distance < start_distance"));
}
