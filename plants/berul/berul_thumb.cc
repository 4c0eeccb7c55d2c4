#include "plants/berul/berul_thumb.h"

#include <cmath>
#include <numbers>
#include <string>

namespace handsim {
namespace berul {
namespace {

JointVector LinkAngles(const ThumbModel& m, double theta0) {
  return m.offset + m.coupling * theta0;
}

double RodInertia(const PlanarChain& c, int i) {
  return c.masses[i] * c.lengths[i] * c.lengths[i] / 12.0;
}

// A point (x, y) of the chain plane, turned by psi about the base x axis.
Eigen::Vector3d Turn(const Eigen::Vector2d& p, double psi) {
  return Eigen::Vector3d(p.x(), p.y() * std::cos(psi), p.y() * std::sin(psi));
}

}  // namespace

namespace {

// M(theta) = diag(M_00, M_11) and dM/dtheta_0 from one pass over the links (M does not depend
// on psi): M_00 = sum m_i |w_i|^2 + I_i Phi_i^2 and M_11 = I_abd + sum m_i y_i^2 + I_i sin^2
// phi_i, with w_i = dp_i/dtheta_0 and Phi_i = dphi_i/dtheta_0.
struct ThumbMass {
  Eigen::Vector2d diagonal, derivative;
};

ThumbMass ThumbMassOf(const ThumbModel& model,
                      const std::array<CoupledLinkMotion, kMaxLinks>& links) {
  const PlanarChain& chain = model.chain;
  ThumbMass out{Eigen::Vector2d(0, model.abduction_inertia), Eigen::Vector2d::Zero()};
  for (int i = 0; i < chain.num_links(); ++i) {
    const CoupledLinkMotion& l = links[i];
    const double m = chain.masses[i], I = RodInertia(chain, i);
    const double y = l.position.y(), s = l.direction.y(), c = l.direction.x();
    out.diagonal[0] += m * l.tangent.squaredNorm() + I * l.angle_rate * l.angle_rate;
    out.diagonal[1] += m * y * y + I * s * s;
    out.derivative[0] += 2 * m * l.tangent.dot(l.curvature);
    out.derivative[1] += 2 * m * y * l.tangent.y() + 2 * I * s * c * l.angle_rate;
  }
  return out;
}

}  // namespace

Eigen::Matrix2d ThumbMassMatrixDerivative(const ThumbModel& model, const Eigen::Vector2d& theta) {
  const ThumbMass mass = ThumbMassOf(
      model, CoupledChainMotion(model.chain, LinkAngles(model, theta[0]), model.coupling));
  return mass.derivative.asDiagonal();
}

ThumbDynamics ComputeThumbDynamics(const ThumbModel& model, const Eigen::Vector2d& theta,
                                   const Eigen::Vector2d& theta_dot) {
  const PlanarChain& chain = model.chain;
  const std::array<CoupledLinkMotion, kMaxLinks> links =
      CoupledChainMotion(chain, LinkAngles(model, theta[0]), model.coupling);
  const ThumbMass mass = ThumbMassOf(model, links);
  const double psi = theta[1], cos_psi = std::cos(psi), sin_psi = std::sin(psi);
  ThumbDynamics out;
  out.mass = mass.diagonal.asDiagonal();
  out.gravity.setZero();
  for (int i = 0; i < chain.num_links(); ++i) {
    const Eigen::Vector2d& p = links[i].position;
    const Eigen::Vector2d& w = links[i].tangent;  // dp_i / dtheta_0
    // U = -sum m_i g . P_i, P_i = (x, y cos psi, y sin psi): G = dU/dtheta.
    out.gravity[0] -= chain.masses[i] *
                      model.gravity.dot(Eigen::Vector3d(w.x(), w.y() * cos_psi, w.y() * sin_psi));
    out.gravity[1] -=
        chain.masses[i] * model.gravity.dot(Eigen::Vector3d(0, -p.y() * sin_psi, p.y() * cos_psi));
  }
  // Christoffel symbols of a diagonal M that depends on theta_0 only:
  // V theta' = (M_00'/2 theta_0'^2 - M_11'/2 psi'^2, M_11' theta_0' psi').
  const double d00 = mass.derivative[0], d11 = mass.derivative[1];
  const double t0 = theta_dot[0], t1 = theta_dot[1];
  out.coriolis = Eigen::Vector2d(0.5 * d00 * t0 * t0 - 0.5 * d11 * t1 * t1, d11 * t0 * t1);
  return out;
}

double ThumbPotentialEnergy(const ThumbModel& model, const Eigen::Vector2d& theta) {
  double U = 0;
  for (int i = 0; i < model.chain.num_links(); ++i)
    U -= model.chain.masses[i] * model.gravity.dot(ThumbLinkCenter(model, theta, i));
  return U;
}

double ThumbKineticEnergy(const ThumbModel& model, const Eigen::Vector2d& theta,
                          const Eigen::Vector2d& theta_dot) {
  return 0.5 * theta_dot.dot(ComputeThumbDynamics(model, theta, theta_dot).mass * theta_dot);
}

Eigen::Vector3d ThumbLinkCenter(const ThumbModel& model, const Eigen::Vector2d& theta, int i) {
  return Turn(LinkCenter(model.chain, LinkAngles(model, theta[0]), i), theta[1]);
}

Eigen::Vector3d ThumbTipPosition(const ThumbModel& model, const Eigen::Vector2d& theta) {
  return Turn(FingertipPosition(model.chain, LinkAngles(model, theta[0])), theta[1]);
}

SpatialJacobian ThumbTipJacobian(const ThumbModel& model, const Eigen::Vector2d& theta) {
  return ThumbTipKinematics(model, theta).jacobian;
}

ThumbTip ThumbTipKinematics(const ThumbModel& model, const Eigen::Vector2d& theta) {
  const PlanarFingertip tip = Fingertip(model.chain, LinkAngles(model, theta[0]));
  const Eigen::Vector2d& p = tip.position;
  const Eigen::Vector2d w = tip.jacobian * model.coupling;
  const double c = std::cos(theta[1]), s = std::sin(theta[1]);
  ThumbTip out{Eigen::Vector3d(p.x(), p.y() * c, p.y() * s), SpatialJacobian(3, 2), tip};
  out.jacobian.col(0) = Eigen::Vector3d(w.x(), w.y() * c, w.y() * s);
  out.jacobian.col(1) = Eigen::Vector3d(0, -p.y() * s, p.y() * c);
  return out;
}

}  // namespace berul

namespace {

constexpr double kPi = std::numbers::pi;

[[noreturn]] void Fail(const std::string& what) { throw DiagramError("BerulThumb: " + what); }

}  // namespace

BerulThumb::BerulThumb(const BerulThumbParameters& p) {
  num_links_ = static_cast<int>(p.link_lengths.size());
  const int n = num_links_;
  if (n < 1 || n > berul::kMaxLinks)
    Fail("link_lengths must have 1 to " + std::to_string(berul::kMaxLinks) + " entries, got " +
         std::to_string(n));
  if (p.link_masses.size() != n || p.coupling.size() != n)
    Fail("link_masses and coupling must have one entry per link (" + std::to_string(n) + ")");
  if (p.coupling.cwiseAbs().maxCoeff() == 0) Fail("coupling must not be all zero");
  const Vector offset = p.link_angle_offset.size() == 0 ? Vector::Zero(n) : p.link_angle_offset;
  if (offset.size() != n) Fail("link_angle_offset must have one entry per link");
  for (int i = 0; i < 2; ++i)
    if (p.stiction[i] < p.coulomb[i]) Fail("stiction must be >= coulomb friction");

  lengths_ = DeclareNumericParameter(MakeParameterSpec(
      "link_lengths", p.link_lengths, "m", 0, 1, "length of each link (joint to joint)", true));
  masses_ = DeclareNumericParameter(MakeParameterSpec("link_masses", p.link_masses, "kg", 0, 10,
                                                      "mass of each link, a uniform rod", true));
  coupling_ = DeclareNumericParameter(MakeParameterSpec(
      "coupling", p.coupling, "1", -10, 10, "push-rod ratios d(link angle)/d(theta_0)"));
  offset_ = DeclareNumericParameter(
      MakeParameterSpec("link_angle_offset", offset, "rad", -2 * kPi, 2 * kPi,
                        "link angles when the push-rod coordinate is zero"));
  gravity_ = DeclareNumericParameter(MakeParameterSpec("gravity", Vector(p.gravity), "m/s^2", -100,
                                                       100, "gravity in the thumb base frame"));
  center_ = DeclareNumericParameter(
      MakeParameterSpec("object_center", Vector(p.object_center), "m", -1, 1,
                        "object centre: origin of the spherical frame of r"));
  viscous_ = DeclareNumericParameter(MakeParameterSpec("viscous_friction", Vector(p.viscous),
                                                       "N*m*s/rad", 0, kInfinity, "viscous b"));
  coulomb_ = DeclareNumericParameter(MakeParameterSpec("coulomb_friction", Vector(p.coulomb), "N*m",
                                                       0, kInfinity, "Coulomb level Fc"));
  stiction_ =
      DeclareNumericParameter(MakeParameterSpec("stiction_friction", Vector(p.stiction), "N*m", 0,
                                                kInfinity, "breakaway (stiction) level Fs, >= Fc"));
  stribeck_ = DeclarePositiveParameter("stribeck_velocity", p.stribeck_velocity, "rad/s",
                                       "speed over which stiction decays to Coulomb friction");
  smoothing_ = DeclarePositiveParameter("smoothing_velocity", p.smoothing_velocity, "rad/s",
                                        "width of the tanh that smooths sign(speed)");
  abduction_inertia_ =
      DeclarePositiveParameter("abduction_inertia", p.abduction_inertia, "kg*m^2",
                               "inertia of the base and rotor turning with the abduction angle");

  actuator_inertia_ = DeclareNumericParameter(
      MakeParameterSpec("actuator_inertia", Vector(p.actuator_inertia), "kg*m^2", 0, 1,
                        "reflected motor and lead-screw inertia on (push-rod, abduction)"));

  DeclareVectorInputPort("torque", 2);
  contact_force_input_ = p.contact_force_input;
  if (contact_force_input_) DeclareVectorInputPort("contact_force", 1);
  Vector x0(4);
  x0 << p.theta0, p.theta_dot0;
  DeclareContinuousState(x0);
  DeclareVectorOutputPort("q", 2, &BerulThumb::CalcQ, DependsOn::NoInputs());
  DeclareVectorOutputPort("qd", 2, &BerulThumb::CalcQd, DependsOn::NoInputs());
  DeclareVectorOutputPort("link_angles", n, &BerulThumb::CalcLinkAngles, DependsOn::NoInputs());
  DeclareVectorOutputPort("fingertip", 3, &BerulThumb::CalcFingertip, DependsOn::NoInputs());
  DeclareVectorOutputPort("r", 1, &BerulThumb::CalcRadius, DependsOn::NoInputs());
  DeclareVectorOutputPort("r_dot", 1, &BerulThumb::CalcRadiusRate, DependsOn::NoInputs());
  task_coordinate_port_ =
      DeclareVectorOutputPort("task_coordinate", 3, &BerulThumb::CalcTaskCoordinate,
                              DependsOn::NoInputs())
          .index();
}

berul::ThumbModel BerulThumb::GetModel(const Context& context) const {
  berul::ThumbModel m;
  m.chain.lengths = context.get_numeric_parameter(lengths_);
  m.chain.masses = context.get_numeric_parameter(masses_);
  m.coupling = context.get_numeric_parameter(coupling_);
  m.offset = context.get_numeric_parameter(offset_);
  m.gravity = context.get_numeric_parameter(gravity_);
  m.abduction_inertia = context.get_numeric_parameter_scalar(abduction_inertia_);
  return m;
}

berul::FrictionParameters BerulThumb::GetFriction(const Context& context, int dof) const {
  berul::FrictionParameters f;
  f.viscous = context.get_numeric_parameter(viscous_)[dof];
  f.coulomb = context.get_numeric_parameter(coulomb_)[dof];
  f.stiction = context.get_numeric_parameter(stiction_)[dof];
  f.stribeck_velocity = context.get_numeric_parameter_scalar(stribeck_);
  f.smoothing_velocity = context.get_numeric_parameter_scalar(smoothing_);
  return f;
}

void BerulThumb::DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const {
  const ConstVectorView x = context.get_continuous_state();
  const Eigen::Vector2d theta = x.head<2>(), theta_dot = x.tail<2>();
  const berul::ThumbDynamics dyn = berul::ComputeThumbDynamics(GetModel(context), theta, theta_dot);
  Eigen::Vector2d rhs = EvalVectorInput(context, 0);
  rhs -= dyn.coriolis + dyn.gravity;
  for (int i = 0; i < 2; ++i)
    rhs[i] -= berul::FrictionTorque(GetFriction(context, i), theta_dot[i]);
  // A force f along +r does virtual work f dr = f J dtheta: generalised force J^T f.
  if (contact_force_input_)
    rhs +=
        context.EvalVectorOutput(task_coordinate_port_).tail<2>() * EvalVectorInput(context, 1)[0];
  derivatives.head<2>() = theta_dot;
  // M is diagonal (see the header).
  const ConstVectorView actuator = context.get_numeric_parameter(actuator_inertia_);
  derivatives[2] = rhs[0] / (dyn.mass(0, 0) + actuator[0]);
  derivatives[3] = rhs[1] / (dyn.mass(1, 1) + actuator[1]);
}

void BerulThumb::CalcQ(const Context& context, VectorView y) const {
  y = context.get_continuous_state().head<2>();
}

void BerulThumb::CalcQd(const Context& context, VectorView y) const {
  y = context.get_continuous_state().tail<2>();
}

void BerulThumb::CalcLinkAngles(const Context& context, VectorView y) const {
  const berul::ThumbModel m = GetModel(context);
  y = m.offset + m.coupling * context.get_continuous_state()[0];
}

void BerulThumb::CalcFingertip(const Context& context, VectorView y) const {
  y = berul::ThumbTipPosition(GetModel(context), context.get_continuous_state().head<2>());
}

void BerulThumb::CalcRadius(const Context& context, VectorView y) const {
  y[0] = context.EvalVectorOutput(task_coordinate_port_)[0];
}

void BerulThumb::CalcTaskCoordinate(const Context& context, VectorView y) const {
  const berul::TaskRadius task = TaskCoordinate(context);
  y[0] = task.r;
  y.tail<2>() = task.jacobian.head<2>();
}

berul::TaskRadius BerulThumb::TaskCoordinate(const Context& context) const {
  const berul::ThumbModel model = GetModel(context);
  const Eigen::Vector2d theta = context.get_continuous_state().head<2>();
  const berul::ThumbTip tip = berul::ThumbTipKinematics(model, theta);
  return berul::SphericalRadius(tip.position, tip.jacobian, context.get_numeric_parameter(center_));
}

void BerulThumb::CalcRadiusRate(const Context& context, VectorView y) const {
  y[0] = context.EvalVectorOutput(task_coordinate_port_)
             .tail<2>()
             .dot(context.get_continuous_state().tail<2>());
}

// Human-scale, chosen (the paper gives no dimensions or masses for the thumb).
BerulThumbParameters ThumbParameters() {
  BerulThumbParameters p;
  p.link_lengths = Eigen::Vector3d(0.045, 0.035, 0.028);
  p.link_masses = Eigen::Vector3d(0.030, 0.020, 0.012);
  p.coupling = Eigen::Vector3d(1.0, 0.9, 0.7);
  p.viscous = Eigen::Vector2d(3e-4, 3e-4);
  p.coulomb = Eigen::Vector2d(4e-3, 3e-3);
  p.stiction = Eigen::Vector2d(6e-3, 4e-3);
  // The thumb rests turned 0.5 rad away from its abduction axis (x), as a human thumb does.
  p.link_angle_offset = Eigen::Vector3d(0.5, 0.0, 0.0);
  return p;
}

}  // namespace handsim
