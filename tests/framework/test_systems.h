// Small leaf systems with known analytic behaviour, shared by the engine tests.
#pragma once

#include <cmath>
#include <vector>

#include "framework/leaf_system.h"

namespace handsim::testing {

/// x'' = -omega^2 x; state (x, v); output x. Exact: x = x0 cos(omega t).
class HarmonicOscillator final : public LeafSystem {
 public:
  explicit HarmonicOscillator(double omega) : omega_(omega) {
    DeclareContinuousState(Vector2d(1.0, 0.0));
    DeclareVectorOutputPort("x", 1, &HarmonicOscillator::CalcX, DependsOn::NoInputs());
  }
  void DoCalcTimeDerivatives(const Context& c, VectorView d) const override {
    const auto x = c.get_continuous_state();
    d[0] = x[1];
    d[1] = -omega_ * omega_ * x[0];
  }

 private:
  using Vector2d = Eigen::Vector2d;
  void CalcX(const Context& c, VectorView y) const { y[0] = c.get_continuous_state()[0]; }
  double omega_;
};

/// Robertson's stiff chemical kinetics; y1 + y2 + y3 = 1 is conserved.
class Robertson final : public LeafSystem {
 public:
  explicit Robertson(bool analytic_jacobian) {
    DeclareContinuousState(Eigen::Vector3d(1, 0, 0));
    if (analytic_jacobian) DeclareTimeDerivativesJacobian(&Robertson::CalcJacobian);
  }
  void DoCalcTimeDerivatives(const Context& c, VectorView d) const override {
    const auto y = c.get_continuous_state();
    d[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
    d[2] = 3e7 * y[1] * y[1];
    d[1] = -d[0] - d[2];
  }

 private:
  void CalcJacobian(const Context& c, Eigen::Ref<Matrix> J) const {
    const auto y = c.get_continuous_state();
    J << -0.04, 1e4 * y[2], 1e4 * y[1],               //
        0.04, -1e4 * y[2] - 6e7 * y[1], -1e4 * y[1],  //
        0, 6e7 * y[1], 0;
  }
};

/// A ball dropped from h0 that bounces with restitution e; impact times recorded in abstract
/// state 0.
class BouncingBall final : public LeafSystem {
 public:
  BouncingBall(double h0, double restitution, double g) : e_(restitution), g_(g) {
    DeclareContinuousState(Eigen::Vector2d(h0, 0));
    DeclareAbstractState(std::vector<double>{});
    DeclareVectorOutputPort("height", 1, &BouncingBall::CalcHeight, DependsOn::NoInputs());
    DeclareWitnessFunction("impact", WitnessDirection::kFalling, &BouncingBall::Height,
                           &BouncingBall::Bounce);
  }
  void DoCalcTimeDerivatives(const Context& c, VectorView d) const override {
    d[0] = c.get_continuous_state()[1];
    d[1] = -g_;
  }
  const std::vector<double>& impacts(const Context& c) const {
    return c.get_abstract_state<std::vector<double>>(AbstractStateIndex{0});
  }

 private:
  double Height(const Context& c) const { return c.get_continuous_state()[0]; }
  void Bounce(const Context& c, State* s) const {
    s->get_mutable_abstract_state<std::vector<double>>(AbstractStateIndex{0})
        .push_back(c.get_time());
    VectorView x = s->get_mutable_continuous_state();
    x[0] = 0;
    x[1] = -e_ * x[1];
  }
  void CalcHeight(const Context& c, VectorView y) const { y[0] = c.get_continuous_state()[0]; }
  double e_, g_;
};

}  // namespace handsim::testing
