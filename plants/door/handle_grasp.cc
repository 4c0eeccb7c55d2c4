#include "plants/door/handle_grasp.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace handsim {

namespace {

constexpr int kMaxFingers = 8;

void CheckRange(double value, double lo, double hi, bool open_low, const char* name) {
  const bool ok = std::isfinite(value) && (open_low ? value > lo : value >= lo) && value <= hi;
  if (!ok)
    throw DiagramError(std::string("HandleGrasp: option '") + name + "' must be in " +
                       (open_low ? "(" : "[") + std::to_string(lo) + ", " + std::to_string(hi) +
                       "], got " + std::to_string(value));
}

// The larger eigenvalue of a symmetric 2 x 2 matrix.
double LargestEigenvalue(const Eigen::Matrix2d& k) {
  const double mean = 0.5 * (k(0, 0) + k(1, 1));
  const double half = 0.5 * (k(0, 0) - k(1, 1));
  return mean + std::sqrt(half * half + k(0, 1) * k(1, 0));
}

}  // namespace

struct HandleGrasp::Forces {
  std::array<Eigen::Vector2d, kMaxFingers> on_tip;  ///< total force on each tip [N]
  std::array<double, kMaxFingers> normal{};         ///< contact normal force [N]
  double on_bar = 0;                                ///< along the pull [N]
};

HandleGrasp::HandleGrasp(const HandleGraspOptions& o)
    : fingers_(o.fingers),
      centre_(o.bar_centre),
      reach_(o.bar_radius + o.tip_radius),
      try_duration_(o.try_duration) {
  const int n = static_cast<int>(fingers_.size());
  if (n < 1 || n > kMaxFingers)
    throw DiagramError("HandleGrasp: option 'fingers' must hold 1 to " +
                       std::to_string(kMaxFingers) + " fingers, got " + std::to_string(n));
  CheckRange(o.bar_radius, 0, 1, true, "bar_radius");
  CheckRange(o.tip_radius, 0, 1, true, "tip_radius");
  CheckRange(o.preload, 0, 0.01, false, "preload");
  CheckRange(o.tip_mass, 0, 10, true, "tip_mass");
  CheckRange(o.finger_damping_ratio, 0, 10, false, "finger_damping_ratio");
  CheckRange(o.contact_stiffness, 0, 1e8, true, "contact_stiffness");
  CheckRange(o.contact_damping_ratio, 0, 10, false, "contact_damping_ratio");
  CheckRange(o.pull_speed, 0, 10, true, "pull_speed");
  CheckRange(o.stroke, 0, 1, true, "stroke");
  CheckRange(o.settle_time, 0, 100, false, "settle_time");
  CheckRange(o.try_duration, o.settle_time + o.stroke / o.pull_speed, 1e6, true, "try_duration");
  for (const HandleGraspFinger& f : fingers_) {
    const std::string who = "HandleGrasp: finger '" + f.name + "' ";
    for (const int j : f.joints)
      if (j < 0 || j >= o.num_joints)
        throw DiagramError(who + "joint index " + std::to_string(j) + " outside 'num_joints' " +
                           std::to_string(o.num_joints));
    if (std::abs(f.jacobian.determinant()) < 1e-12)
      throw DiagramError(who + "has a singular planar jacobian: its tip cannot move in the plane");
    const Eigen::Vector2d d = centre_ - f.tip;
    if (std::abs(d.norm() - reach_) > 1e-6)
      throw DiagramError(who +
                         "tip is not on the bar: its centre must be bar_radius + tip_radius "
                         "from the bar's axis");
    inward_.push_back(d.normalized());
    if (f.hooked && centre_[0] - f.tip[0] + o.tip_radius > o.handle_depth)
      throw DiagramError(who + "does not fit between the bar and the door: option 'handle_depth' " +
                         std::to_string(o.handle_depth) + " m is too small");
  }
  preload_ = DeclareNumericParameter("preload", o.preload, "m", 0, 0.01,
                                     "the closing phase's command past the contact, into the bar");
  mass_ = DeclarePositiveParameter("tip_mass", o.tip_mass, "kg", "each finger's mass at its tip");
  zeta_ = DeclareNumericParameter("finger_damping_ratio", o.finger_damping_ratio, "1", 0, 10,
                                  "the fingers' damping ratio");
  k_c_ = DeclarePositiveParameter("contact_stiffness", o.contact_stiffness, "N/m",
                                  "the fingertip pad's stiffness");
  zeta_c_ = DeclareNumericParameter("contact_damping_ratio", o.contact_damping_ratio, "1", 0, 10,
                                    "the pad's damping ratio");
  speed_ = DeclarePositiveParameter("pull_speed", o.pull_speed, "m/s", "the arm's pulling speed");
  stroke_ = DeclarePositiveParameter("stroke", o.stroke, "m", "the arm's pull per try");
  settle_ = DeclareNumericParameter("settle_time", o.settle_time, "s", 0, 100,
                                    "the palm's rest at the start of each try");
  DeclareVectorInputPort("joint_stiffness", o.num_joints);
  DeclareVectorInputPort("handle", 2);
  Vector x0 = Vector::Zero(4 * n);
  for (int i = 0; i < n; ++i) x0.segment<2>(4 * i) = fingers_[static_cast<std::size_t>(i)].tip;
  DeclareContinuousState(x0);
  DeclareVectorOutputPort("handle_force", 1, &HandleGrasp::CalcHandleForce);
  DeclareVectorOutputPort("palm", 1, &HandleGrasp::CalcPalm, DependsOn::NoInputs());
  DeclareVectorOutputPort("finger_force", n, &HandleGrasp::CalcFingerForce);
  for (int i = 0; i < n; ++i)
    DeclareVectorOutputPort(
        fingers_[static_cast<std::size_t>(i)].name + "_position", 3,
        [this, i](const Context& c, VectorView y) { CalcTipPosition(c, i, y); },
        DependsOn::NoInputs());
  DeclarePeriodicUnrestrictedUpdateEvent(try_duration_, try_duration_, &HandleGrasp::StartTry);
  DeclareDiscontinuityTimes(&HandleGrasp::NextKink);
}

Eigen::Matrix2d HandleGrasp::FingerStiffness(int finger, const ConstVectorView& k_q) const {
  const HandleGraspFinger& f = fingers_[static_cast<std::size_t>(finger)];
  // Eq 5: the compliance J K_q^-1 J^T, summed joint by joint, then inverted.
  Eigen::Matrix2d compliance = Eigen::Matrix2d::Zero();
  for (int j = 0; j < 2; ++j) {
    const double k = k_q[f.joints[static_cast<std::size_t>(j)]];
    if (!(k > 0))
      throw DiagramError("HandleGrasp '" + name() +
                         "': input 'joint_stiffness' must be > 0 for "
                         "finger '" +
                         f.name + "'");
    compliance += f.jacobian.col(j) * f.jacobian.col(j).transpose() / k;
  }
  return compliance.inverse();
}

PalmStroke HandleGrasp::Stroke(const Context& context) const {
  return ReadPalmStroke(context, try_duration_, settle_, speed_, stroke_);
}

double HandleGrasp::PalmTravel(const Context& context, double t, double* rate) const {
  return Stroke(context).Travel(t, rate);
}

double HandleGrasp::NextKink(const Context& context, double t) const {
  return Stroke(context).NextKink(t);
}

void HandleGrasp::ComputeForces(const Context& context, Forces* out) const {
  const ConstVectorView x = context.get_continuous_state();
  const ConstVectorView k_q = EvalVectorInput(context, InputPortIndex(0));
  const ConstVectorView handle = EvalVectorInput(context, InputPortIndex(1));
  const double t = context.get_time();
  const double m = context.get_numeric_parameter_scalar(mass_);
  const double zeta = context.get_numeric_parameter_scalar(zeta_);
  const double k_c = context.get_numeric_parameter_scalar(k_c_);
  const double c_c = 2 * context.get_numeric_parameter_scalar(zeta_c_) * std::sqrt(k_c * m);
  const double preload = context.get_numeric_parameter_scalar(preload_);
  double palm_rate = 0;
  const double palm = PalmTravel(context, t, &palm_rate);
  const Eigen::Vector2d bar = centre_ + Eigen::Vector2d(handle[0], 0);
  const Eigen::Vector2d bar_rate(handle[1], 0);
  out->on_bar = 0;
  for (int i = 0; i < num_fingers(); ++i) {
    const std::size_t s = static_cast<std::size_t>(i);
    const Eigen::Vector2d p = x.segment<2>(4 * i);
    const Eigen::Vector2d pd = x.segment<2>(4 * i + 2);
    const Eigen::Matrix2d k = FingerStiffness(i, k_q);
    const double d = 2 * zeta * std::sqrt(m * LargestEigenvalue(k));
    const Eigen::Vector2d rest = fingers_[s].tip + preload * inward_[s] + Eigen::Vector2d(palm, 0);
    const Eigen::Vector2d rest_rate(palm_rate, 0);
    Eigen::Vector2d f = k * (rest - p) + d * (rest_rate - pd);
    const Eigen::Vector2d from_axis = p - bar;
    const double distance = from_axis.norm();
    double normal = 0;
    if (distance < reach_ && distance > 0) {
      const Eigen::Vector2d n = from_axis / distance;
      const double rate = -(pd - bar_rate).dot(n);
      normal = std::max(0.0, k_c * (reach_ - distance) + c_c * rate);
      f += normal * n;
      out->on_bar -= normal * n[0];
    }
    out->on_tip[s] = f;
    out->normal[s] = normal;
  }
}

void HandleGrasp::DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const {
  Forces f;
  ComputeForces(context, &f);
  const ConstVectorView x = context.get_continuous_state();
  const double m = context.get_numeric_parameter_scalar(mass_);
  for (int i = 0; i < num_fingers(); ++i) {
    derivatives.segment<2>(4 * i) = x.segment<2>(4 * i + 2);
    derivatives.segment<2>(4 * i + 2) = f.on_tip[static_cast<std::size_t>(i)] / m;
  }
}

void HandleGrasp::CalcHandleForce(const Context& context, VectorView y) const {
  Forces f;
  ComputeForces(context, &f);
  y[0] = f.on_bar;
}

void HandleGrasp::CalcPalm(const Context& context, VectorView y) const {
  y[0] = PalmTravel(context, context.get_time());
}

void HandleGrasp::CalcFingerForce(const Context& context, VectorView y) const {
  Forces f;
  ComputeForces(context, &f);
  for (int i = 0; i < num_fingers(); ++i) y[i] = f.normal[static_cast<std::size_t>(i)];
}

void HandleGrasp::CalcTipPosition(const Context& context, int finger, VectorView y) const {
  // In the palm's frame: the tip's (u, w) less the palm's travel along u; y = 0 (the plane).
  const ConstVectorView x = context.get_continuous_state();
  y[0] = x[4 * finger] - PalmTravel(context, context.get_time());
  y[1] = 0;
  y[2] = x[4 * finger + 1];
}

void HandleGrasp::StartTry(const Context&, State* state) const {
  VectorView x = state->get_mutable_continuous_state();
  for (int i = 0; i < num_fingers(); ++i) {
    x.segment<2>(4 * i) = fingers_[static_cast<std::size_t>(i)].tip;
    x.segment<2>(4 * i + 2).setZero();
  }
}

}  // namespace handsim
