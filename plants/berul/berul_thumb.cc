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

// A point (x, y) of the chain plane, turned by psi about the base x axis.
Eigen::Vector3d Turn(const Eigen::Vector2d& p, double psi) {
  return Eigen::Vector3d(p.x(), p.y() * std::cos(psi), p.y() * std::sin(psi));
}

}  // namespace

ThumbView ViewOf(const ThumbModel& model) {
  ThumbView v;
  v.chain.num_links = model.chain.num_links();
  v.chain.num_dofs = 1;
  v.chain.lengths = model.chain.lengths.data();
  v.chain.masses = model.chain.masses.data();
  v.chain.coupling = model.coupling.data();
  v.chain.offset =
      model.offset.size() == model.chain.lengths.size() ? model.offset.data() : nullptr;
  v.gravity = model.gravity;
  v.abduction_inertia = model.abduction_inertia;
  return v;
}

namespace {

// EvaluateThumb for N links known at compile time (the loops unroll; see EvaluateCoupledChain).
template <int N, bool kDynamics>
void EvaluateThumbFixed(const ThumbView& thumb, const Eigen::Vector2d& theta,
                        const Eigen::Vector2d& theta_dot, ThumbState* out) {
  const CoupledChainView& chain = thumb.chain;
  const double cp = std::cos(theta[1]), sp = std::sin(theta[1]);
  out->cos_psi = cp;
  out->sin_psi = sp;
  // Link angles q = offset + c theta_0, absolute phi_j, Phi_j = d phi_j / d theta_0.
  double cos_phi[N], sin_phi[N], Phi[N];
  double phi = 0, Phi_sum = 0;
  for (int j = 0; j < N; ++j) {
    double q = chain.coupling[j] * theta[0];
    if (chain.offset != nullptr) q = chain.offset[j] + q;
    phi += q;
    Phi[j] = (Phi_sum += chain.coupling[j]);
    const double c = std::cos(phi), s = std::sin(phi);
    cos_phi[j] = c;
    sin_phi[j] = s;
  }
  // From the base, with the sums over the links before link i (as EvaluateCoupledChain): the
  // joint point P, dP/dtheta_0 and d^2P/dtheta_0^2; the centre of link i adds half of link i.
  // M = diag(M_00, M_11) (see the header): M_00 = sum m_i |w_i|^2 + I_i Phi_i^2 and
  // M_11 = I_abd + sum m_i y_i^2 + I_i sin^2 phi_i, w_i = dp_i/dtheta_0, y_i the centre's height.
  Eigen::Vector2d joint = Eigen::Vector2d::Zero(), tangent = Eigen::Vector2d::Zero();
  Eigen::Vector2d curvature = Eigen::Vector2d::Zero();
  double M00 = 0, M11 = thumb.abduction_inertia, dM00 = 0, dM11 = 0, G0 = 0, G1 = 0;
  const Eigen::Vector3d& g = thumb.gravity;
  for (int i = 0; i < N; ++i) {
    const double c = cos_phi[i], s = sin_phi[i], l = chain.lengths[i];
    const Eigen::Vector2d u(c, s), du(-s, c);
    if constexpr (kDynamics) {
      const double h = 0.5 * l, m = chain.masses[i], inertia = m * l * l / 12.0;
      const Eigen::Vector2d w = tangent + (h * Phi[i]) * du;
      const Eigen::Vector2d k = curvature - (h * Phi[i] * Phi[i]) * u;
      const double y = joint.y() + h * s;
      M00 += m * w.squaredNorm() + inertia * Phi[i] * Phi[i];
      M11 += m * y * y + inertia * s * s;
      dM00 += 2 * m * w.dot(k);
      dM11 += 2 * m * y * w.y() + 2 * inertia * s * c * Phi[i];
      // U = -sum m_i g . P_i, P_i = (x, y cos psi, y sin psi): G = dU/dtheta.
      G0 -= m * (g.x() * w.x() + g.y() * (w.y() * cp) + g.z() * (w.y() * sp));
      G1 -= m * (g.y() * (-y * sp) + g.z() * (y * cp));
    }
    joint += l * u;
    tangent += (l * Phi[i]) * du;
    curvature -= (l * Phi[i] * Phi[i]) * u;
  }
  out->planar_tip = joint;
  out->planar_tip_tangent = tangent;
  out->planar_tip_curvature = curvature;
  out->tip = Eigen::Vector3d(joint.x(), joint.y() * cp, joint.y() * sp);
  out->tip_jacobian.col(0) = Eigen::Vector3d(tangent.x(), tangent.y() * cp, tangent.y() * sp);
  out->tip_jacobian.col(1) = Eigen::Vector3d(0, -joint.y() * sp, joint.y() * cp);
  if constexpr (kDynamics) {
    out->dynamics.mass << M00, 0, 0, M11;
    out->dynamics.gravity = Eigen::Vector2d(G0, G1);
    // Christoffel symbols of a diagonal M that depends on theta_0 only:
    // V theta' = (M_00'/2 theta_0'^2 - M_11'/2 psi'^2, M_11' theta_0' psi').
    const double t0 = theta_dot[0], t1 = theta_dot[1];
    out->dynamics.coriolis =
        Eigen::Vector2d(0.5 * dM00 * t0 * t0 - 0.5 * dM11 * t1 * t1, dM11 * t0 * t1);
    out->mass_derivative = Eigen::Vector2d(dM00, dM11);
  }
}

template <bool kDynamics>
void EvaluateThumbAny(const ThumbView& thumb, const Eigen::Vector2d& theta,
                      const Eigen::Vector2d& theta_dot, ThumbState* out) {
  static_assert(kMaxLinks == 4, "one instantiation per link count below");
  switch (thumb.chain.num_links) {
    case 1:
      return EvaluateThumbFixed<1, kDynamics>(thumb, theta, theta_dot, out);
    case 2:
      return EvaluateThumbFixed<2, kDynamics>(thumb, theta, theta_dot, out);
    case 3:
      return EvaluateThumbFixed<3, kDynamics>(thumb, theta, theta_dot, out);
    case 4:
      return EvaluateThumbFixed<4, kDynamics>(thumb, theta, theta_dot, out);
    default:
      throw DiagramError("EvaluateThumb: the thumb needs 1 to " + std::to_string(kMaxLinks) +
                         " links, got " + std::to_string(thumb.chain.num_links));
  }
}

}  // namespace

void EvaluateThumb(const ThumbView& thumb, const Eigen::Vector2d& theta,
                   const Eigen::Vector2d& theta_dot, bool with_dynamics, ThumbState* out) {
  if (with_dynamics)
    EvaluateThumbAny<true>(thumb, theta, theta_dot, out);
  else
    EvaluateThumbAny<false>(thumb, theta, theta_dot, out);
}

ThumbState EvaluateThumb(const ThumbView& thumb, const Eigen::Vector2d& theta,
                         const Eigen::Vector2d& theta_dot, bool with_dynamics) {
  ThumbState out;
  EvaluateThumb(thumb, theta, theta_dot, with_dynamics, &out);
  return out;
}

Eigen::Matrix2d ThumbMassMatrixDerivative(const ThumbModel& model, const Eigen::Vector2d& theta) {
  return EvaluateThumb(ViewOf(model), theta, Eigen::Vector2d::Zero(), true)
      .mass_derivative.asDiagonal();
}

ThumbDynamics ComputeThumbDynamics(const ThumbModel& model, const Eigen::Vector2d& theta,
                                   const Eigen::Vector2d& theta_dot) {
  return EvaluateThumb(ViewOf(model), theta, theta_dot, true).dynamics;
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
  const OutputPort& task_coordinate = DeclareVectorOutputPort(
      "task_coordinate", 4, &BerulThumb::CalcTaskCoordinate, DependsOn::NoInputs());
  task_coordinate_port_ = task_coordinate.index();
  // r and r_dot are task_coordinate's first and last elements: slices, so that the contact
  // force's reads of them are one cached computation, not copies of it.
  DeclareVectorOutputSlice("r", task_coordinate, 0, 1);
  DeclareVectorOutputSlice("r_dot", task_coordinate, 3, 1);
  rigid_body_terms_port_ =
      DeclareAbstractOutputPort("rigid_body_terms", berul::ThumbState{},
                                &BerulThumb::CalcRigidBodyTerms, DependsOn::NoInputs())
          .index();
}

void BerulThumb::CalcRigidBodyTerms(const Context& context, berul::ThumbState* terms) const {
  const ConstVectorView x = context.get_continuous_state();
  berul::EvaluateThumb(GetModelView(context), x.head<2>(), x.tail<2>(), true, terms);
}

const berul::ThumbState& BerulThumb::RigidBodyTerms(const Context& context) const {
  return context.EvalAbstractOutput(rigid_body_terms_port_).get<berul::ThumbState>();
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

berul::ThumbView BerulThumb::GetModelView(const Context& context) const {
  berul::ThumbView v;
  v.chain.num_links = num_links_;
  v.chain.num_dofs = 1;
  v.chain.lengths = context.get_numeric_parameter(lengths_).data();
  v.chain.masses = context.get_numeric_parameter(masses_).data();
  v.chain.coupling = context.get_numeric_parameter(coupling_).data();
  v.chain.offset = context.get_numeric_parameter(offset_).data();
  v.gravity = context.get_numeric_parameter(gravity_);
  v.abduction_inertia = context.get_numeric_parameter_scalar(abduction_inertia_);
  return v;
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
  const Eigen::Vector2d theta_dot = x.tail<2>();
  // Computed once per state, with task_coordinate (which the contact force needs) from the same
  // sin/cos.
  const berul::ThumbDynamics& dyn = RigidBodyTerms(context).dynamics;
  Eigen::Vector2d rhs = EvalVectorInput(context, InputPortIndex{0});
  rhs -= dyn.coriolis + dyn.gravity;
  for (int i = 0; i < 2; ++i)
    rhs[i] -= berul::FrictionTorque(GetFriction(context, i), theta_dot[i]);
  // A force f along +r does virtual work f dr = f J dtheta: generalised force J^T f.
  if (contact_force_input_)
    rhs += context.EvalVectorOutput(task_coordinate_port_).segment<2>(1) *
           EvalVectorInput(context, InputPortIndex{1})[0];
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
  const ConstVectorView offset = context.get_numeric_parameter(offset_);
  const ConstVectorView coupling = context.get_numeric_parameter(coupling_);
  const double theta0 = context.get_continuous_state()[0];
  for (int j = 0; j < num_links_; ++j) y[j] = offset[j] + coupling[j] * theta0;
}

void BerulThumb::CalcFingertip(const Context& context, VectorView y) const {
  y = RigidBodyTerms(context).tip;
}

void BerulThumb::CalcTaskCoordinate(const Context& context, VectorView y) const {
  const berul::TaskRadius task = TaskCoordinate(context);
  y[0] = task.r;
  y.segment<2>(1) = task.jacobian.head<2>();
  y[3] = y.segment<2>(1).dot(context.get_continuous_state().tail<2>());  // r_dot = J theta'
}

berul::TaskRadius BerulThumb::TaskCoordinate(const Context& context) const {
  const berul::ThumbState& tip = RigidBodyTerms(context);
  const ConstVectorView center = context.get_numeric_parameter(center_);
  berul::TaskRadius out;
  const Eigen::Vector3d e = tip.tip - Eigen::Vector3d(center[0], center[1], center[2]);
  out.r = e.norm();
  out.jacobian = berul::JointVector::Zero(2);
  if (out.r > 0) out.jacobian.noalias() = tip.tip_jacobian.transpose() * (e / out.r);
  return out;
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
