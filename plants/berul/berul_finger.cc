#include "plants/berul/berul_finger.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "blocks/compliance/task_space_model.h"
#include "framework/check.h"

namespace handsim {
namespace {

constexpr double kPi = std::numbers::pi;

// An empty vector means "all `fill`"; otherwise it must have `n` entries.
Vector SizedOrFilled(const System& who, const Vector& v, int n, double fill, const char* name) {
  if (v.size() == 0) return Vector::Constant(n, fill);
  HANDSIM_THROW_UNLESS(v.size() == n, who,
                       std::string(name) + " must have " + std::to_string(n) + " entries, got " +
                           std::to_string(v.size()));
  return v;
}

}  // namespace

BerulFinger::BerulFinger(const BerulFingerParameters& p) {
  num_links_ = static_cast<int>(p.link_lengths.size());
  HANDSIM_THROW_UNLESS(num_links_ >= 1 && num_links_ <= berul::kMaxLinks, *this,
                       "link_lengths must have 1 to " + std::to_string(berul::kMaxLinks) +
                           " entries, got " + std::to_string(num_links_));
  HANDSIM_THROW_UNLESS(p.link_masses.size() == num_links_, *this,
                       "link_masses must have one entry per link (" + std::to_string(num_links_) +
                           "), got " + std::to_string(p.link_masses.size()));
  HANDSIM_THROW_UNLESS(
      p.coupling.rows() == num_links_ && p.coupling.cols() >= 1 && p.coupling.cols() <= num_links_,
      *this,
      "coupling must be n_links x n_dof with 1 <= n_dof <= n_links (" + std::to_string(num_links_) +
          " rows), got " + std::to_string(p.coupling.rows()) + " x " +
          std::to_string(p.coupling.cols()));
  num_dofs_ = static_cast<int>(p.coupling.cols());
  // The reduced mass matrix C^T M C is positive definite only if C has full column rank.
  HANDSIM_THROW_UNLESS(p.coupling.fullPivLu().rank() >= num_dofs_, *this,
                       "coupling must have full column rank (each actuator must move the finger)");
  const int n = num_links_, d = num_dofs_;
  const Vector offset = SizedOrFilled(*this, p.link_angle_offset, n, 0.0, "link_angle_offset");
  const Vector viscous = SizedOrFilled(*this, p.viscous, d, 0.0, "viscous");
  const Vector coulomb = SizedOrFilled(*this, p.coulomb, d, 0.0, "coulomb");
  const Vector stiction =
      p.stiction.size() == 0 ? coulomb : SizedOrFilled(*this, p.stiction, d, 0.0, "stiction");
  for (int i = 0; i < d; ++i)
    HANDSIM_THROW_UNLESS(
        stiction[i] >= coulomb[i], *this,
        "stiction must be >= coulomb friction (the breakaway torque is the larger), got " +
            FormatNumber(stiction[i]) + " < " + FormatNumber(coulomb[i]) + " N*m");
  const Vector theta0 = SizedOrFilled(*this, p.theta0, d, 0.0, "theta0");
  const Vector actuator_inertia =
      SizedOrFilled(*this, p.actuator_inertia, d, 0.0, "actuator_inertia");
  const Vector theta_dot0 = SizedOrFilled(*this, p.theta_dot0, d, 0.0, "theta_dot0");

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
  const OutputPort& task_coordinate = DeclareVectorOutputPort(
      "task_coordinate", 2 + num_dofs_, &BerulFinger::CalcTaskCoordinate, DependsOn::NoInputs());
  task_coordinate_port_ = task_coordinate.index();
  // r and r_dot are task_coordinate's first and last elements: slices, so that the contact
  // force's reads of them are one cached computation, not copies of it.
  DeclareVectorOutputSlice("r", task_coordinate, 0, 1);
  DeclareVectorOutputSlice("r_dot", task_coordinate, 1 + num_dofs_, 1);
  rigid_body_terms_port_ =
      DeclareAbstractOutputPort("rigid_body_terms", berul::CoupledChainState{},
                                &BerulFinger::CalcRigidBodyTerms, DependsOn::NoInputs())
          .index();
  default_gravity_ = p.gravity;
  default_gravity_angle_ = p.gravity_angle;
  default_gravity_vector_ = berul::GravityVector(p.gravity, p.gravity_angle);
}

Eigen::Vector2d BerulFinger::Gravity(const Context& context) const {
  const double g = context.get_numeric_parameter_scalar(gravity_);
  const double angle = context.get_numeric_parameter_scalar(gravity_angle_);
  if (g == default_gravity_ && angle == default_gravity_angle_) return default_gravity_vector_;
  return berul::GravityVector(g, angle);
}

void BerulFinger::CalcRigidBodyTerms(const Context& context,
                                     berul::CoupledChainState* terms) const {
  const double* x = context.get_continuous_state().data();
  berul::EvaluateCoupledChain(GetChainView(context), Gravity(context), x, x + num_dofs_, true,
                              terms);
}

const berul::CoupledChainState& BerulFinger::RigidBodyTerms(const Context& context) const {
  return context.EvalAbstractOutput(rigid_body_terms_port_).get<berul::CoupledChainState>();
}

berul::PlanarChain BerulFinger::GetChain(const Context& context) const {
  berul::PlanarChain chain = GetKinematicChain(context);
  chain.gravity = Gravity(context);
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
  const double* theta = context.get_continuous_state().data();
  const ConstVectorView offset = context.get_numeric_parameter(offset_);
  const double* coupling = context.get_numeric_parameter(coupling_).data();
  berul::JointVector q(num_links_);
  for (int j = 0; j < num_links_; ++j) {
    double sum = 0;
    for (int c = 0; c < num_dofs_; ++c) sum += coupling[j + c * num_links_] * theta[c];
    q[j] = offset[j] + sum;
  }
  return q;
}

berul::CoupledChainView BerulFinger::GetChainView(const Context& context) const {
  berul::CoupledChainView v;
  v.num_links = num_links_;
  v.num_dofs = num_dofs_;
  v.lengths = context.get_numeric_parameter(lengths_).data();
  v.masses = context.get_numeric_parameter(masses_).data();
  v.coupling = context.get_numeric_parameter(coupling_).data();  // column-major n_links x n_dof
  v.offset = context.get_numeric_parameter(offset_).data();
  return v;
}

void BerulFinger::DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const {
  const int d = num_dofs_;
  const ConstVectorView x = context.get_continuous_state();
  const double* theta_dot = x.data() + d;
  // Computed once per state, with task_coordinate (which the contact force needs) from the same
  // sin/cos.
  const berul::CoupledChainState& s = RigidBodyTerms(context);
  const ConstVectorView torque = EvalVectorInput(context, InputPortIndex{0});
  double rhs[berul::kMaxLinks];
  for (int i = 0; i < d; ++i) rhs[i] = torque[i] - (s.coriolis[i] + s.gravity[i]);
  const ConstVectorView viscous = context.get_numeric_parameter(viscous_);
  const ConstVectorView coulomb = context.get_numeric_parameter(coulomb_);
  const ConstVectorView stiction = context.get_numeric_parameter(stiction_);
  berul::FrictionParameters friction;
  friction.stribeck_velocity = context.get_numeric_parameter_scalar(stribeck_);
  friction.smoothing_velocity = context.get_numeric_parameter_scalar(smoothing_);
  for (int i = 0; i < d; ++i) {
    friction.viscous = viscous[i];
    friction.coulomb = coulomb[i];
    friction.stiction = stiction[i];
    rhs[i] -= berul::FrictionTorque(friction, theta_dot[i]);
  }
  // A force f along +r does virtual work f dr = f J dtheta: generalised force J^T f.
  if (contact_force_input_) {
    const ConstVectorView task = context.EvalVectorOutput(task_coordinate_port_);
    const double force = EvalVectorInput(context, InputPortIndex{1})[0];
    for (int i = 0; i < d; ++i) rhs[i] += task[1 + i] * force;
  }
  Eigen::Matrix<double, berul::kMaxLinks, berul::kMaxLinks> mass = s.mass;
  const ConstVectorView actuator_inertia = context.get_numeric_parameter(actuator_inertia_);
  for (int i = 0; i < d; ++i) mass(i, i) += actuator_inertia[i];
  for (int i = 0; i < d; ++i) derivatives[i] = theta_dot[i];
  // C^T M C + actuator inertia is positive definite (C has full column rank, checked); were it
  // not, NaN makes the integrator stop with the state.
  static_assert(kMaxTaskDofs >= berul::kMaxLinks);
  if (!SolvePositiveDefinite(d, mass.data(), berul::kMaxLinks, 1.0, rhs, derivatives.data() + d))
    derivatives.tail(d).setConstant(std::numeric_limits<double>::quiet_NaN());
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
  y = RigidBodyTerms(context).tip;
}

void BerulFinger::CalcTaskCoordinate(const Context& context, VectorView y) const {
  const berul::TaskRadius task = TaskCoordinate(context);
  const int d = num_dofs_;
  y[0] = task.r;
  y.segment(1, d) = task.jacobian;
  y[1 + d] = y.segment(1, d).dot(context.get_continuous_state().tail(d));  // r_dot = J qd
}

berul::TaskRadius BerulFinger::TaskCoordinate(const Context& context) const {
  const ConstVectorView center = context.get_numeric_parameter(center_);
  // dr/dtheta = (d tip/dtheta)^T (tip - center) / r.
  return berul::CylindricalRadius(RigidBodyTerms(context), Eigen::Vector2d(center[0], center[1]));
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
