// GaussianMixtureRegressionBlock against closed forms: on a one-component model (x -> Cholesky
// vector l) its output "y" is the linear regression m_O + C_OI / C_I (x - m_I) written out, with
// limited generalisation eq 24 for one component by hand, and its "stiffness" output is L^T L of
// that l; the block reads a model file; the parameter c is range-checked. End to end (the README's
// workflow): signals.csv -> EM -> model file -> block in a diagram gives the demonstrated local
// stiffening at the glass and the default stiffness far away, SPD everywhere. The stable
// dynamical system block outputs A (x - x*) written out for a one-component model, and a model
// written to a file and read back predicts the same velocities (two components).
#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "blocks/learning/gmr_block.h"
#include "blocks/learning/stable_ds_block.h"
#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"
#include "learning/cholesky_stiffness.h"
#include "learning/gaussian_mixture.h"
#include "learning/model_io.h"
#include "learning/signal_table.h"
#include "learning/stable_ds.h"

using namespace handsim;
using Catch::Contains;

namespace {

// One component over (x, L1..L6): x ~ N(0.1 m, 0.01 m^2); L1 = 20 + 30 (x - 0.1) (covariance
// 0.3 with x), the others independent of x.
std::shared_ptr<const learning::LearnedModel> Model(bool limited) {
  Eigen::VectorXd mean(7);
  mean << 0.1, 20, 1, 0, 15, 2, 10;
  Eigen::MatrixXd covariance = Eigen::MatrixXd::Identity(7, 7);
  covariance(0, 0) = 0.01;
  covariance(0, 1) = covariance(1, 0) = 0.3;
  covariance(1, 1) = 10.0;
  learning::RegressionSpec spec;
  spec.inputs = {0};
  spec.outputs = {1, 2, 3, 4, 5, 6};
  spec.output_kind = learning::RegressionOutputKind::kCholeskyStiffness;
  if (limited) {
    spec.generalisation_c = 2.0;
    spec.default_output = Eigen::VectorXd::Constant(6, 0.0);
    spec.default_output << 10, 0, 0, 10, 0, 10;
  }
  std::vector<learning::ModelVariable> variables = {{"x", "m"}};
  for (int i = 1; i <= 6; ++i) variables.push_back({"L" + std::to_string(i), "sqrt(N/m)"});
  return std::make_shared<const learning::LearnedModel>(learning::LearnedModel{
      learning::GaussianMixture({1.0}, {mean}, {covariance}), variables, "one component", spec});
}

}  // namespace

TEST_CASE("the GMR block outputs the closed-form regression and L^T L") {
  GaussianMixtureRegressionBlock block(Model(false));
  auto context = block.CreateDefaultContext();
  const double x = 0.25;
  context->FixInputPort(0, Eigen::VectorXd::Constant(1, x));
  const Eigen::VectorXd y = block.get_output_port(0).Eval(*context);
  // m_O + C_OI / C_I (x - m_I): L1 = 20 + 0.3 / 0.01 (0.25 - 0.1) = 24.5, the rest their means.
  Eigen::VectorXd expected(6);
  expected << 24.5, 1, 0, 15, 2, 10;
  CHECK((y - expected).norm() < 1e-12);
  // K = L^T L with L = [24.5 1 0; 0 15 2; 0 0 10]: columns (24.5,0,0), (1,15,0), (0,2,10).
  const Eigen::VectorXd k = block.get_output_port("stiffness").Eval(*context);
  Eigen::Matrix3d expected_k;
  expected_k << 24.5 * 24.5, 24.5, 0, 24.5, 1 + 225, 30, 0, 30, 4 + 100;
  CHECK((Eigen::Map<const Eigen::Matrix3d>(k.data()) - expected_k).norm() < 1e-10);
}

TEST_CASE("the GMR block with limited generalisation follows eq 24-26 and its parameter c") {
  GaussianMixtureRegressionBlock block(Model(true));
  auto context = block.CreateDefaultContext();
  const double x = 0.35;  // 2.5 standard deviations out
  context->FixInputPort(0, Eigen::VectorXd::Constant(1, x));
  // One component: p' = a / (a + 1 - exp(-q / (2c))), a = N(x; 0.1, 0.01) [1/m], q = 6.25.
  auto expected_l1 = [&](double c) {
    const double a = std::exp(-0.5 * 6.25) / std::sqrt(2 * std::numbers::pi * 0.01);
    const double w = a / (a + 1 - std::exp(-6.25 / (2 * c)));
    return w * (20 + 30 * (x - 0.1)) + (1 - w) * 10.0;
  };
  CHECK(block.get_output_port(0).Eval(*context)[0] == Approx(expected_l1(2.0)).epsilon(1e-12));
  context->SetNumericParameter(block.GetParameterIndex("c"), 0.1);
  CHECK(block.get_output_port(0).Eval(*context)[0] == Approx(expected_l1(0.1)).epsilon(1e-12));
  CHECK_THROWS_WITH(context->SetNumericParameter(block.GetParameterIndex("c"), 0.0), Contains("c"));
}

TEST_CASE("the GMR block reads a model file") {
  const std::string path =
      (std::filesystem::temp_directory_path() / "handsim_gmr_block_test.json").string();
  learning::WriteModel(path, *Model(true));
  const auto block = GaussianMixtureRegressionBlock::FromFile(path);
  std::remove(path.c_str());
  auto context = block->CreateDefaultContext();
  context->FixInputPort(0, Eigen::VectorXd::Constant(1, 0.1));  // at the mean: plain GMR
  CHECK(block->get_output_port(0).Eval(*context)[0] == Approx(20.0).epsilon(1e-14));
  CHECK(block->get_input_port("x").size() == 1);
  CHECK(block->get_output_port("stiffness").size() == 9);
}

TEST_CASE("fit from signals, save, use in a diagram: the learned stiffness is local, SPD, default far") {
  // Demonstrations (the README's workflow): near the glass (|x| < ~3 cm) the teacher stiffened
  // to ~1000 N/m along x; elsewhere the default 535 N/m. Logged as x[0..2], l[0..5].
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = 2000;
  Eigen::MatrixXd data(n, 9);
  for (int i = 0; i < n; ++i) {
    const bool near = i % 2 == 0;
    const Eigen::Vector3d x = near ? Eigen::Vector3d(0.01 * normal(rng), 0.01 * normal(rng), 0.01 * normal(rng))
                                   : Eigen::Vector3d(0.2 + 0.03 * normal(rng), 0.1 + 0.03 * normal(rng),
                                                     0.03 * normal(rng));
    const Eigen::Matrix3d k = Eigen::Vector3d(near ? 1000.0 : 535.0, 535.0, 535.0).asDiagonal();
    data.row(i) << x.transpose(), learning::CholeskyVectorFromStiffness(k).transpose();
  }
  const std::string csv = (std::filesystem::temp_directory_path() / "handsim_teach_signals.csv").string();
  {
    std::ofstream out(csv);
    out << "time,x[0],x[1],x[2],l[0],l[1],l[2],l[3],l[4],l[5]\n";
    out.precision(17);
    for (int i = 0; i < n; ++i) {
      out << 0.002 * i;
      for (int j = 0; j < 9; ++j) out << ',' << data(i, j);
      out << '\n';
    }
  }
  const Eigen::MatrixXd logged = learning::ReadSignalColumns(
      csv, {"x[0]", "x[1]", "x[2]", "l[0]", "l[1]", "l[2]", "l[3]", "l[4]", "l[5]"});
  std::remove(csv.c_str());
  learning::EmOptions em;
  em.components = 2;
  const learning::GaussianMixture mixture = learning::FitGaussianMixture(logged, em).model;
  learning::RegressionSpec spec;
  spec.inputs = {0, 1, 2};
  spec.outputs = {3, 4, 5, 6, 7, 8};
  spec.output_kind = learning::RegressionOutputKind::kCholeskyStiffness;
  spec.generalisation_c = learning::GaussianMixtureRegression::GeneralisationFromZ(0.5);
  spec.default_output = learning::CholeskyVectorFromStiffness(535.0 * Eigen::Matrix3d::Identity());
  std::vector<learning::ModelVariable> variables = {{"x", "m"}, {"y", "m"}, {"z", "m"}};
  for (int i = 1; i <= 6; ++i) variables.push_back({"L" + std::to_string(i), "sqrt(N/m)"});
  const std::string model_path = (std::filesystem::temp_directory_path() / "handsim_pouring.json").string();
  learning::WriteModel(model_path, {mixture, variables, "pouring", spec});

  auto stiffness_at = [&](const Eigen::Vector3d& x) {
    DiagramBuilder builder;
    auto* source = builder.AddNamedSystem<Constant>("x", Vector(x), "m");
    auto* block = builder.AddSystem(GaussianMixtureRegressionBlock::FromFile(model_path));
    builder.Connect(source->get_output_port(0), block->get_input_port("x"));
    builder.ExportOutput(block->get_output_port("stiffness"), "stiffness");
    auto diagram = builder.Build("learned_stiffness");
    auto context = diagram->CreateDefaultContext();
    const Eigen::VectorXd k = diagram->get_output_port(0).Eval(*context);
    return Eigen::Matrix3d(Eigen::Map<const Eigen::Matrix3d>(k.data()));
  };
  const Eigen::Matrix3d at_glass = stiffness_at(Eigen::Vector3d::Zero());
  const Eigen::Matrix3d far_away = stiffness_at(Eigen::Vector3d(2.0, -1.5, 1.0));  // 2 m out
  std::remove(model_path.c_str());
  CHECK(at_glass(0, 0) == Approx(1000.0).epsilon(0.01));   // the demonstrated stiffening
  CHECK(at_glass(1, 1) == Approx(535.0).epsilon(0.01));
  CHECK((far_away - 535.0 * Eigen::Matrix3d::Identity()).norm() < 1e-6);  // back to the default
  for (const Eigen::Matrix3d& k : {at_glass, far_away}) {
    CHECK((k - k.transpose()).norm() < 1e-12);
    CHECK(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(k).eigenvalues().minCoeff() > 0.0);
  }
}

TEST_CASE("the stable dynamical system block outputs A (x - x*) for one component") {
  // One component: h_1 = 1 everywhere, so f(x) = A (x - x*). A + A^T = diag(-2, -1) < 0.
  Eigen::MatrixXd a(2, 2);
  a << -1.0, 2.0, -2.0, -0.5;  // [1/s]
  Eigen::VectorXd target(2);
  target << 0.3, -0.1;  // [m]
  const learning::GaussianMixture gating(
      {1.0}, {Eigen::Vector2d(0.5, 0.2)},
      {Eigen::Matrix2d(Eigen::Vector2d(0.04, 0.09).asDiagonal())});
  StableDynamicalSystemBlock block(std::make_shared<const learning::StableDynamicalSystem>(
      gating, std::vector<Eigen::MatrixXd>{a}, target));
  CHECK(block.get_input_port("x").size() == 2);
  auto context = block.CreateDefaultContext();
  context->FixInputPort(0, Eigen::VectorXd(Eigen::Vector2d(0.7, 0.4)));
  // x - x* = (0.4, 0.5): x' = (-0.4 + 1.0, -0.8 - 0.25) = (0.6, -1.05) m/s.
  const Eigen::VectorXd xdot = block.get_output_port("xdot").Eval(*context);
  CHECK(xdot[0] == Approx(0.6).epsilon(1e-14));
  CHECK(xdot[1] == Approx(-1.05).epsilon(1e-14));
  context->FixInputPort(0, target);  // at the target: at rest
  CHECK(block.get_output_port(0).Eval(*context).norm() == 0.0);
}

TEST_CASE("a stable dynamical system written to a model file and read back predicts the same") {
  // Two components gated by Gaussians at (0.5, 0.1) and (0, 0.5) m: off the target the weights
  // mix, so the file must carry gating, matrices and target exactly.
  const learning::GaussianMixture gating(
      {0.3, 0.7}, {Eigen::Vector2d(0.5, 0.1), Eigen::Vector2d(0.0, 0.5)},
      {Eigen::Matrix2d(Eigen::Vector2d(0.04, 0.02).asDiagonal()),
       (Eigen::Matrix2d() << 0.05, 0.01, 0.01, 0.03).finished()});
  Eigen::MatrixXd a0(2, 2), a1(2, 2);
  a0 << -1.0, 3.0, -3.0, -1.0;
  a1 << -2.0, 0.1, 0.0, -0.7;
  const learning::StableDynamicalSystem ds(gating, {a0, a1}, Eigen::Vector2d(0.2, 0.1));
  const std::string path =
      (std::filesystem::temp_directory_path() / "handsim_seds_block_test.json").string();
  learning::WriteDynamicalSystem(path, {ds, {{"x", "m"}, {"y", "m"}}, "two-region motion"});
  const learning::LearnedDynamicalSystem read = learning::ReadDynamicalSystem(path);
  const auto block = StableDynamicalSystemBlock::FromFile(path);
  const learning::LearnedModel gating_only = learning::ReadModel(path);  // the GMM part, reused
  std::remove(path.c_str());
  CHECK(read.variables[1].unit == "m");
  CHECK(read.description == "two-region motion");
  CHECK(gating_only.mixture.weight(1) == gating.weight(1));
  auto context = block->CreateDefaultContext();
  for (const Eigen::Vector2d& x :
       {Eigen::Vector2d(0.7, 0.4), Eigen::Vector2d(-0.3, 0.6), Eigen::Vector2d(0.25, 0.2)}) {
    // The truth by hand: h_k = pi_k N(x; mu_k, S_k) / sum, f = sum_k h_k A_k (x - x*).
    double h[2];
    for (int k = 0; k < 2; ++k) {
      const Eigen::Matrix2d s = gating.covariance(k);
      const Eigen::Vector2d e = x - gating.mean(k);
      h[k] = gating.weight(k) * std::exp(-0.5 * e.dot(s.inverse() * e)) /
             (2 * std::numbers::pi * std::sqrt(s.determinant()));
    }
    const Eigen::Vector2d offset = x - Eigen::Vector2d(0.2, 0.1);
    const Eigen::Vector2d expected = (h[0] * a0 * offset + h[1] * a1 * offset) / (h[0] + h[1]);
    Eigen::VectorXd before(2), after(2);
    ds.Velocity(x, before);
    read.system.Velocity(x, after);
    CHECK(after == before);  // round-trip precision: bit for bit
    CHECK((before - expected).norm() < 1e-12 * (1 + expected.norm()));
    context->FixInputPort(0, Eigen::VectorXd(x));
    CHECK((block->get_output_port(0).Eval(*context) - expected).norm() <
          1e-12 * (1 + expected.norm()));
  }
}
