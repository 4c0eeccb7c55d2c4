// DsMotionGenerator: paper 004's motion generation (section 5.1, eq 13-14). A learned stable
// dynamical system gives the desired velocity relative to a target that may move (the glass);
// the set point integrates it open loop, one control iteration at a time:
//   x_t = x^d_t - x*_t (eq 13d),  x^d_t+1 = x_t + dt f(x_t) + x*_t (eq 13c),
// started at the end-effector's position (eq 13a). The orientation set point is the spherical
// interpolation between a default and a pouring orientation (eq 14a) by the weight
// w = exp(-kappa |x^r - x*|^2) of the end-effector's actual distance to the target (eq 14b): the
// bottle turns as it nears the glass and turns back if it is pulled away.
#pragma once

#include <Eigen/Geometry>
#include <memory>

#include "framework/leaf_system.h"
#include "learning/stable_ds.h"

namespace handsim {

struct DsMotionOptions {
  double period = 0.002;  ///< dt [s], one control iteration (paper 004: 0.002), > 0
  /// kappa [1/m^2] of eq 14b, > 0. The paper's "0.06" read per cm^2: in m^-2 the weight would be
  /// above 0.98 anywhere within 0.5 m of the glass, so the bottle would pour all the way there.
  /// Per cm^2 it is 600 m^-2: w = 0.5 at 3.4 cm, below 0.01 beyond 8.8 cm.
  double kappa = 600;
  Eigen::Quaterniond rest = Eigen::Quaterniond::Identity();  ///< r^a, the default orientation
  Eigen::Quaterniond pour = Eigen::Quaterniond::Identity();  ///< r^b, the pouring orientation
};

class DsMotionGenerator final : public LeafSystem {
 public:
  /// `ds`: a three-dimensional stable dynamical system trained on positions relative to the
  /// target (its own target at the origin) [m -> m/s]. Inputs "target" (3) x* [m] and
  /// "position" (3) x^r, the end-effector's actual position [m]. Output "pose_d" (12) = [x^d (3)
  /// [m]; R_d (9, column-major)], laid out as CartesianImpedanceController's "pose_d", and "w"
  /// (1), eq 14b's weight. Discrete state x^d, updated every `period`; parameter "kappa".
  /// Quaternions must have unit norm (to 1e-9).
  DsMotionGenerator(std::shared_ptr<const learning::StableDynamicalSystem> ds,
                    const DsMotionOptions& options = {});

 private:
  void Start(const Context& context, DiscreteValues* next) const;
  void Step(const Context& context, DiscreteValues* next) const;
  double Weight(const Context& context) const;
  void CalcPose(const Context& context, VectorView pose) const;
  void CalcWeight(const Context& context, VectorView w) const;

  std::shared_ptr<const learning::StableDynamicalSystem> ds_;
  double period_;
  Eigen::Quaterniond rest_, pour_;
  InputPortIndex target_, position_;
  ParameterIndex kappa_;
};

}  // namespace handsim
