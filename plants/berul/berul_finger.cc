#include "plants/berul/berul_finger.h"

#include <cmath>
#include <numbers>
#include <string>

namespace handsim {
namespace {

constexpr const char* kWho = "BerulFinger";
constexpr double kPi = std::numbers::pi;

[[noreturn]] void Fail(const std::string& what) {
  throw DiagramError(std::string(kWho) + ": " + what);
}

// An empty vector means "all `fill`"; otherwise it must have `n` entries.
Vector SizedOrFilled(const Vector& v, int n, double fill, const char* name) {
  if (v.size() == 0) return Vector::Constant(n, fill);
  if (v.size() != n)
    Fail(std::string(name) + " must have " + std::to_string(n) + " entries, got " +
         std::to_string(v.size()));
  return v;
}

}  // namespace

BerulFinger::BerulFinger(const BerulFingerParameters& p) {
  num_links_ = static_cast<int>(p.link_lengths.size());
  if (num_links_ < 1 || num_links_ > berul::kMaxLinks)
    Fail("link_lengths must have 1 to " + std::to_string(berul::kMaxLinks) + " entries, got " +
         std::to_string(num_links_));
  if (p.link_masses.size() != num_links_)
    Fail("link_masses must have one entry per link (" + std::to_string(num_links_) + "), got " +
         std::to_string(p.link_masses.size()));
  if (p.coupling.rows() != num_links_ || p.coupling.cols() < 1 || p.coupling.cols() > num_links_)
    Fail("coupling must be n_links x n_dof with 1 <= n_dof <= n_links (" +
         std::to_string(num_links_) + " rows), got " + std::to_string(p.coupling.rows()) + " x " +
         std::to_string(p.coupling.cols()));
  num_dofs_ = static_cast<int>(p.coupling.cols());
  // The reduced mass matrix C^T M C is positive definite only if C has full column rank.
  if (p.coupling.fullPivLu().rank() < num_dofs_)
    Fail("coupling must have full column rank (each actuator must move the finger)");
  const int n = num_links_, d = num_dofs_;
  const Vector offset = SizedOrFilled(p.link_angle_offset, n, 0.0, "link_angle_offset");
  const Vector viscous = SizedOrFilled(p.viscous, d, 0.0, "viscous");
  const Vector coulomb = SizedOrFilled(p.coulomb, d, 0.0, "coulomb");
  const Vector stiction =
      p.stiction.size() == 0 ? coulomb : SizedOrFilled(p.stiction, d, 0.0, "stiction");
  for (int i = 0; i < d; ++i)
    if (stiction[i] < coulomb[i])
      Fail("stiction must be >= coulomb friction (the breakaway torque is the larger), got " +
           std::to_string(stiction[i]) + " < " + std::to_string(coulomb[i]) + " N*m");
  const Vector theta0 = SizedOrFilled(p.theta0, d, 0.0, "theta0");
  const Vector actuator_inertia = SizedOrFilled(p.actuator_inertia, d, 0.0, "actuator_inertia");
  const Vector theta_dot0 = SizedOrFilled(p.theta_dot0, d, 0.0, "theta_dot0");

  // Ranges are bounds for a robot finger: links up to 1 m and 10 kg.
  lengths_ = DeclareNumericParameter(MakeParameterSpec(
      "link_lengths", p.link_lengths, "m", 0, 1, "length of each link (joint to joint)", true));
  masses_ = DeclareNumericParameter(MakeParameterSpec("link_masses", p.link_masses, "kg", 0, 10,
                                                      "mass of each link, a uniform rod", true));
  coupling_ = DeclareNumericParameter(
      MakeParameterSpec("coupling", p.coupling, "1", -10, 10,
                        "push-rod ratios d(link angle)/d(actuated coordinate)"));
  offset_ = DeclareNumericParameter(
      MakeParameterSpec("link_angle_offset", offset, "rad", -2 * kPi, 2 * kPi,
                        "link angles when the actuated coordinates are zero"));
  gravity_ = DeclareNumericParameter("gravity", p.gravity, "m/s^2", 0, 100,
                                     "magnitude of gravity in the finger plane");
  gravity_angle_ = DeclareNumericParameter("gravity_angle", p.gravity_angle, "rad", -2 * kPi,
                                           2 * kPi, "direction of gravity from the base x axis");
  center_ = DeclareNumericParameter(
      MakeParameterSpec("object_center", Vector(p.object_center), "m", -1, 1,
                        "object centre: axis of the cylindrical frame of r"));
  viscous_ = DeclareNumericParameter(MakeParameterSpec("viscous_friction", viscous, "N*m*s/rad", 0,
                                                       kInfinity, "viscous friction b"));
  coulomb_ = DeclareNumericParameter(MakeParameterSpec("coulomb_friction", coulomb, "N*m", 0,
                                                       kInfinity, "Coulomb friction level Fc"));
  stiction_ = DeclareNumericParameter(MakeParameterSpec(
      "stiction_friction", stiction, "N*m", 0, kInfinity, "breakaway (stiction) level Fs, >= Fc"));
  stribeck_ = DeclarePositiveParameter("stribeck_velocity", p.stribeck_velocity, "rad/s",
                                       "speed over which stiction decays to Coulomb friction");
  smoothing_ = DeclarePositiveParameter("smoothing_velocity", p.smoothing_velocity, "rad/s",
                                        "width of the tanh that smooths sign(speed)");

  actuator_inertia_ = DeclareNumericParameter(
      MakeParameterSpec("actuator_inertia", actuator_inertia, "kg*m^2", 0, 1,
                        "reflected motor and lead-screw inertia on each actuated coordinate"));

  DeclareVectorInputPort("torque", d);
  contact_force_input_ = p.contact_force_input;
  if (contact_force_input_) DeclareVectorInputPort("contact_force", 1);
  Vector x0(2 * d);
  x0 << theta0, theta_dot0;
  DeclareContinuousState(x0);
  DeclareVectorOutputPort("q", d, &BerulFinger::CalcQ, DependsOn::NoInputs());
  DeclareVectorOutputPort("qd", d, &BerulFinger::CalcQd, DependsOn::NoInputs());
  DeclareVectorOutputPort("link_angles", n, &BerulFinger::CalcLinkAngles, DependsOn::NoInputs());
  DeclareVectorOutputPort("fingertip", 2, &BerulFinger::CalcFingertip, DependsOn::NoInputs());
  DeclareVectorOutputPort("r", 1, &BerulFinger::CalcRadius, DependsOn::NoInputs());
  DeclareVectorOutputPort("r_dot", 1, &BerulFinger::CalcRadiusRate, DependsOn::NoInputs());
  task_coordinate_port_ =
      DeclareVectorOutputPort("task_coordinate", 1 + num_dofs_, &BerulFinger::CalcTaskCoordinate,
                              DependsOn::NoInputs())
          .index();
}

berul::PlanarChain BerulFinger::GetChain(const Context& context) const {
  berul::PlanarChain chain = GetKinematicChain(context);
  chain.gravity = berul::GravityVector(context.get_numeric_parameter_scalar(gravity_),
                                       context.get_numeric_parameter_scalar(gravity_angle_));
  return chain;
}

berul::PlanarChain BerulFinger::GetKinematicChain(const Context& context) const {
  berul::PlanarChain chain;
  chain.lengths = context.get_numeric_parameter(lengths_);
  chain.masses = context.get_numeric_parameter(masses_);
  return chain;
}

berul::CouplingMatrix BerulFinger::GetCoupling(const Context& context) const {
  return context.get_numeric_parameter_matrix(coupling_);
}

berul::JointVector BerulFinger::GetLinkAngleOffset(const Context& context) const {
  return context.get_numeric_parameter(offset_);
}

berul::FrictionParameters BerulFinger::GetFriction(const Context& context, int dof) const {
  berul::FrictionParameters f;
  f.viscous = context.get_numeric_parameter(viscous_)[dof];
  f.coulomb = context.get_numeric_parameter(coulomb_)[dof];
  f.stiction = context.get_numeric_parameter(stiction_)[dof];
  f.stribeck_velocity = context.get_numeric_parameter_scalar(stribeck_);
  f.smoothing_velocity = context.get_numeric_parameter_scalar(smoothing_);
  return f;
}

berul::JointVector BerulFinger::GetLinkAngles(const Context& context) const {
  const berul::JointVector theta = context.get_continuous_state().head(num_dofs_);
  return GetLinkAngleOffset(context) + GetCoupling(context) * theta;
}

void BerulFinger::DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const {
  const int d = num_dofs_;
  const ConstVectorView x = context.get_continuous_state();
  const berul::JointVector theta = x.head(d);
  const berul::JointVector theta_dot = x.tail(d);
  const berul::ReducedDynamics dyn = berul::ReduceDynamics(
      GetChain(context), GetCoupling(context), GetLinkAngleOffset(context), theta, theta_dot);
  berul::JointVector rhs = EvalVectorInput(context, 0);
  rhs -= dyn.coriolis + dyn.gravity;
  for (int i = 0; i < d; ++i)
    rhs[i] -= berul::FrictionTorque(GetFriction(context, i), theta_dot[i]);
  // A force f along +r does virtual work f dr = f J dtheta: generalised force J^T f.
  if (contact_force_input_)
    rhs += context.EvalVectorOutput(task_coordinate_port_).tail(d) * EvalVectorInput(context, 1)[0];
  derivatives.head(d) = theta_dot;
  berul::JointMatrix mass = dyn.mass;
  mass.diagonal() += context.get_numeric_parameter(actuator_inertia_);
  derivatives.tail(d) = mass.llt().solve(rhs);
}

void BerulFinger::CalcQ(const Context& context, VectorView y) const {
  y = context.get_continuous_state().head(num_dofs_);
}

void BerulFinger::CalcQd(const Context& context, VectorView y) const {
  y = context.get_continuous_state().tail(num_dofs_);
}

void BerulFinger::CalcLinkAngles(const Context& context, VectorView y) const {
  y = GetLinkAngles(context);
}

void BerulFinger::CalcFingertip(const Context& context, VectorView y) const {
  y = berul::FingertipPosition(GetKinematicChain(context), GetLinkAngles(context));
}

void BerulFinger::CalcRadius(const Context& context, VectorView y) const {
  y[0] = context.EvalVectorOutput(task_coordinate_port_)[0];
}

void BerulFinger::CalcTaskCoordinate(const Context& context, VectorView y) const {
  const berul::TaskRadius task = TaskCoordinate(context);
  y[0] = task.r;
  y.tail(num_dofs_) = task.jacobian;
}

berul::TaskRadius BerulFinger::TaskCoordinate(const Context& context) const {
  const berul::PlanarChain chain = GetKinematicChain(context);
  const berul::JointVector q = GetLinkAngles(context);
  const Eigen::Vector2d center = context.get_numeric_parameter(center_);
  const berul::PlanarFingertip tip = berul::Fingertip(chain, q);
  berul::TaskRadius task = berul::CylindricalRadius(tip.position, tip.jacobian, center);
  // dr/dtheta = dr/dq * C.
  task.jacobian = GetCoupling(context).transpose() * task.jacobian;
  return task;
}

void BerulFinger::CalcRadiusRate(const Context& context, VectorView y) const {
  y[0] = context.EvalVectorOutput(task_coordinate_port_)
             .tail(num_dofs_)
             .dot(context.get_continuous_state().tail(num_dofs_));
}

// Human-scale values. The paper gives neither link masses nor friction: these are chosen. Link
// lengths follow an adult index finger (proximal ~45 mm, middle + distal ~25 mm). Friction: the
// push-rod and leadscrew make friction "significant" (paper section 3); the breakaway torque
// Fs = 4 mN*m is about a quarter of the gravity torque of the extended index finger (~17 mN*m),
// so the finger still sags under gravity when unpowered.
BerulFingerParameters IndexFingerParameters() {
  BerulFingerParameters p;
  p.link_lengths = Eigen::Vector2d(0.045, 0.025);
  p.link_masses = Eigen::Vector2d(0.025, 0.020);
  p.coupling = Matrix::Identity(2, 2);
  p.viscous = Vector::Constant(2, 2e-4);
  p.coulomb = Vector::Constant(2, 3e-3);
  p.stiction = Vector::Constant(2, 4e-3);
  p.object_center = Eigen::Vector2d(0.035, 0.03);
  return p;
}

// Ring finger: proximal 45 mm, middle 30 mm, distal 22 mm; one motor on the push-rod. The
// coupling ratios (1, 1.1, 0.8) are chosen to resemble human flexion synergy (PIP turning a little
// more than MCP, DIP less); the paper says only that the relation is "sufficiently linear".
BerulFingerParameters RingFingerParameters() {
  BerulFingerParameters p;
  p.link_lengths = Eigen::Vector3d(0.045, 0.030, 0.022);
  p.link_masses = Eigen::Vector3d(0.025, 0.015, 0.010);
  p.coupling = Eigen::Vector3d(1.0, 1.1, 0.8);
  p.viscous = Vector::Constant(1, 3e-4);
  p.coulomb = Vector::Constant(1, 4e-3);
  p.stiction = Vector::Constant(1, 6e-3);
  p.object_center = Eigen::Vector2d(0.04, 0.035);
  return p;
}

}  // namespace handsim
