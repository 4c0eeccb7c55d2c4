#include "plants/assembly/bolt_on_surface.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace handsim::assembly {

BoltOnSurface::BoltOnSurface(const BoltOnSurfaceOptions& o)
    : grasp_input_(o.grasp_stiffness_input),
      hole_input_(o.hole_position_input),
      environment_input_(o.environment_force_input),
      tilt_(o.tilt) {
  CheckHoleContactParameters(o.contact, *this);
  if (tilt_ && !grasp_input_)
    throw DiagramError("BoltOnSurface: tilt needs grasp_stiffness_input (the 6 x 6 K drives it)");
  if (tilt_ && environment_input_)
    throw DiagramError("BoltOnSurface: tilt is not available with environment_force_input");
  const HoleContactParameters& c = o.contact;
  // A value taken from an input, or a term the mode does not have, is not also a parameter
  // (it would do nothing): "stiffness" and "rotational_stiffness" only without the
  // grasp_stiffness input, "hole_position" only without the hole_position input, and the
  // eq 20 surface's "edge_depth", "hole_radius", "friction_coefficient", "centring_tolerance",
  // "alignment_tolerance" and "slip_velocity" only without the environment's inputs.
  const bool eq20 = !environment_input_;
  mass_ = DeclarePositiveParameter("mass", 0.1, "kg", "bolt and fingertips moving with it");
  damping_ratio_ = DeclareNumericParameter("damping_ratio", 0.7, "1", 0, kInfinity,
                                           "zeta of the grasp: D_i = 2 zeta sqrt(K_i m)");
  if (!grasp_input_) {
    stiffness_ = DeclareNumericParameter(ParameterSpec{
        "stiffness", Eigen::Vector2d(2000, 2000), "N/m", 0, kInfinity, "grasp stiffness K_x, K_y"});
    rotational_stiffness_ = DeclareNumericParameter("rotational_stiffness", 0.05, "N*m/rad", 0,
                                                    kInfinity, "K_psi about the bolt axis");
  }
  rotational_damping_ = DeclarePositiveParameter("rotational_damping", 5e-4, "N*m*s/rad",
                                                 "viscous resistance to turning the bolt");
  insertion_damping_ = DeclarePositiveParameter("insertion_damping", 200, "N*s/m",
                                                "viscous resistance to sliding into the hole");
  if (!hole_input_)
    hole_position_ = DeclareNumericParameter(
        ParameterSpec{"hole_position", Vector(o.hole_position), "m", -kInfinity, kInfinity,
                      "hole centre in the surface frame (origin: the bolt's start)"});
  hole_depth_ = DeclarePositiveParameter("hole_depth", 0.02, "m", "depth of the hole");
  if (eq20)
    edge_depth_ = DeclareNumericParameter(
        "edge_depth", kDefaultEdgeDepth, "m", 0, kInfinity,
        "h: axial semi-axis of the edge's elliptic profile (eq 17); 0 is a sharp edge");
  wall_stiffness_ = DeclareNumericParameter("wall_stiffness", 1e4, "N/m", 0, kInfinity,
                                            "lateral stiffness of the hole's wall once in");
  groove_lock_stiffness_ =
      DeclareNumericParameter("groove_lock_stiffness", 1.0, "N*m/rad", 0, kInfinity,
                              "torsional stiffness of the keys in the grooves once in");
  engagement_depth_ = DeclarePositiveParameter(
      "engagement_depth", 1e-3, "m", "depth over which the bolt becomes held by the hole");
  if (eq20) {
    hole_radius_ = DeclarePositiveParameter("hole_radius", c.hole_radius, "m",
                                            "a: radius over which the force drops to 0 (eq 17-20)");
    friction_coefficient_ = DeclareNumericParameter("friction_coefficient", c.friction_coefficient,
                                                    "1", 0, kInfinity, "mu bolt/surface");
    centring_tolerance_ = DeclarePositiveParameter("centring_tolerance", c.centring_tolerance, "m",
                                                   "the bolt is centred for r below this");
  }
  groove_count_ = DeclareNumericParameter("groove_count", c.groove_count, "1", 1, 1e6,
                                          "grooves around the bolt; the fraction is ignored");
  groove_angle_ = DeclareNumericParameter("groove_angle", c.groove_angle, "rad", -kInfinity,
                                          kInfinity, "bolt rotation at which the grooves match");
  if (eq20) {
    alignment_tolerance_ = DeclarePositiveParameter(
        "alignment_tolerance", c.alignment_tolerance, "rad",
        "misalignment over which the groove force ramps", std::numbers::pi);
    slip_velocity_ = DeclarePositiveParameter("slip_velocity", c.slip_velocity, "m/s",
                                              "friction regularisation speed");
  }
  if (environment_input_)
    drop_force_ratio_ = DeclarePositiveParameter(
        "drop_force_ratio", 0.5, "1",
        "the bolt drops in when the environment force falls below this fraction of F_cmd", 1.0);

  if (tilt_) {
    tip_offset_ = DeclarePositiveParameter(
        "tip_offset", 0.04, "m",
        "L: the bolt tip (the contact) below the grasp centre along the bolt axis");
    tilt_inertia_ = DeclarePositiveParameter("tilt_inertia", 5e-5, "kg*m^2",
                                             "I: moment of inertia of the bolt's tilts about the "
                                             "grasp centre");
    tilt_tolerance_ = DeclarePositiveParameter("tilt_tolerance", 0.1, "rad",
                                               "tilt at which the bolt wedges: the insertion stops",
                                               std::numbers::pi / 2);
  }

  DeclareVectorInputPort("position_command", 2);
  DeclareVectorInputPort("rotation_command", 1);
  DeclareVectorInputPort("force_command", 1);
  if (grasp_input_) DeclareVectorInputPort("grasp_stiffness", 36);
  if (hole_input_) hole_port_ = DeclareVectorInputPort("hole_position", 2).index();
  if (environment_input_) {
    environment_force_port_ = DeclareVectorInputPort("environment_force", 1).index();
    environment_wrench_port_ = DeclareVectorInputPort("environment_wrench", 6).index();
  }
  DeclareContinuousState(tilt_ ? 10 : 6);
  DeclareVectorOutputPort("position", 2, &BoltOnSurface::CalcPosition, DependsOn::NoInputs());
  DeclareVectorOutputPort("velocity", 2, &BoltOnSurface::CalcVelocity, DependsOn::NoInputs());
  DeclareVectorOutputPort("rotation", 1, &BoltOnSurface::CalcRotation, DependsOn::NoInputs());
  DeclareVectorOutputPort("depth", 1, &BoltOnSurface::CalcDepth, DependsOn::NoInputs());
  if (environment_input_)
    DeclareVectorOutputPort("force", 1, &BoltOnSurface::CalcForce,
                            DependsOn::Inputs({"environment_force"}));
  else
    DeclareVectorOutputPort("force", 1, &BoltOnSurface::CalcForce,
                            hole_input_ ? DependsOn::Inputs({"force_command", "hole_position"})
                                        : DependsOn::Inputs({"force_command"}));
  if (tilt_) {
    DeclareVectorOutputPort("tilt", 2, &BoltOnSurface::CalcTilt, DependsOn::NoInputs());
    DeclareVectorOutputPort("tip_position", 2, &BoltOnSurface::CalcTipPosition,
                            DependsOn::NoInputs());
  }
}

Eigen::Vector2d BoltOnSurface::ContactPoint(const Context& context) const {
  const ConstVectorView s = context.get_continuous_state();
  if (!tilt_) return Eigen::Vector2d(s[kX], s[kY]);
  const double l = context.get_numeric_parameter_scalar(tip_offset_);
  // R_x(theta_x) R_y(theta_y) (0, 0, L): the tip's lateral displacement by the tilt (see the
  // header); (L theta_y, -L theta_x) for small angles, theta x (0, 0, L).
  return Eigen::Vector2d(s[kX] + l * std::sin(s[kTiltY]),
                         s[kY] - l * std::cos(s[kTiltY]) * std::sin(s[kTiltX]));
}

Eigen::Vector2d BoltOnSurface::Hole(const Context& context) const {
  const ConstVectorView hole = hole_input_ ? EvalVectorInput(context, hole_port_)
                                           : context.get_numeric_parameter(hole_position_);
  return Eigen::Vector2d(hole[0], hole[1]);
}

HoleContactParameters BoltOnSurface::Contact(const Context& context, double pressing_force) const {
  const auto param = [&context](ParameterIndex index) {
    return context.get_numeric_parameter_scalar(index);
  };
  HoleContactParameters p;
  p.pressing_force = pressing_force;
  p.groove_count = static_cast<int>(param(groove_count_));
  p.groove_angle = param(groove_angle_);
  if (environment_input_) return p;  // the environment's inputs replace eq 20 (the rest unused)
  p.hole_radius = param(hole_radius_);
  p.friction_coefficient = param(friction_coefficient_);
  p.centring_tolerance = param(centring_tolerance_);
  p.alignment_tolerance = param(alignment_tolerance_);
  p.slip_velocity = param(slip_velocity_);
  return p;
}

double BoltOnSurface::SurfaceForce(const Context& context) const {
  const ConstVectorView s = context.get_continuous_state();
  if (environment_input_)
    return std::max(0.0, EvalVectorInput(context, environment_force_port_)[0]) *
           (1 - SmoothStep(s[kDepth] / context.get_numeric_parameter_scalar(engagement_depth_)));
  const Eigen::Vector2d hole = Hole(context);
  const double f_cmd = std::max(0.0, EvalVectorInput(context, InputPortIndex{2})[0]);
  const double engaged =
      SmoothStep(s[kDepth] / context.get_numeric_parameter_scalar(engagement_depth_));
  const Eigen::Vector2d contact = ContactPoint(context);
  return NormalContactForce(Contact(context, f_cmd), contact.x() - hole[0], contact.y() - hole[1],
                            s[kRotation]) *
         (1 - engaged);
}

BoltOnSurface::SurfaceAction BoltOnSurface::HoleSurface(const Context& context,
                                                        const HoleContactParameters& p,
                                                        const Eigen::Vector2d& rel,
                                                        const Eigen::Vector2d& velocity,
                                                        double rotation, double delta, double f_cmd,
                                                        double engaged) const {
  const double r = rel.norm();
  const double normal = NormalContactForce(p, rel.x(), rel.y(), rotation);
  const Wrench friction =
      ContactWrench(normal * (1 - engaged), p.friction_coefficient, velocity, p.slip_velocity);
  // The axial load that eq 20's support does not carry, F_cmd - F_N, rests on the edge, whose
  // normal turns it into a push towards the centre: the normal's radial over axial component
  // (EdgeSlope, eq 17's ellipse read as the edge's geometry, semi-axes a and h = edge_depth;
  // the printed eq 17 has b = F_C, a force, as its axial semi-axis, which gives no slope).
  // The slope grows as 1/sqrt(r) at the centre: both it and the direction are taken at
  // max(r, centring_tolerance / 2), so the push falls linearly to 0 inside that radius.
  const double r_edge = std::max(r, 0.5 * p.centring_tolerance);
  const Eigen::Vector2d edge =
      -EdgeSlope(p.hole_radius, context.get_numeric_parameter_scalar(edge_depth_), r_edge) *
      (f_cmd - normal) * (1 - engaged) * rel / r_edge;
  const double centred = 1 - SmoothStep(r / p.centring_tolerance);
  const double aligned = 1 - SmoothStep(std::abs(delta) / p.alignment_tolerance);
  return {friction.head<2>() + edge, std::max(centred * aligned, engaged)};
}

void BoltOnSurface::DoCalcTimeDerivatives(const Context& context, VectorView xdot) const {
  if (tilt_) {
    TiltDerivatives(context, xdot);
    return;
  }
  const auto param = [&context](ParameterIndex index) {
    return context.get_numeric_parameter_scalar(index);
  };
  const ConstVectorView s = context.get_continuous_state();
  const ConstVectorView cmd = EvalVectorInput(context, InputPortIndex{0});
  const double psi_cmd = EvalVectorInput(context, InputPortIndex{1})[0];
  const double f_cmd = std::max(0.0, EvalVectorInput(context, InputPortIndex{2})[0]);
  double kx, ky, kpsi;
  if (grasp_input_) {
    const ConstVectorView g = EvalVectorInput(context, InputPortIndex{3});
    kx = std::max(0.0, g[0]);
    ky = std::max(0.0, g[7]);
    kpsi = std::max(0.0, g[35]);
  } else {
    const ConstVectorView k = context.get_numeric_parameter(stiffness_);
    kx = k[0];
    ky = k[1];
    kpsi = param(rotational_stiffness_);
  }
  const double m = param(mass_), zeta = param(damping_ratio_);
  const Eigen::Vector2d hole = Hole(context);
  const HoleContactParameters p = Contact(context, f_cmd);
  const Eigen::Vector2d rel(s[kX] - hole[0], s[kY] - hole[1]);
  const Eigen::Vector2d v(s[kVx], s[kVy]);
  const double engaged = SmoothStep(s[kDepth] / param(engagement_depth_));
  const double delta = GrooveMisalignment(s[kRotation], p.groove_angle, p.groove_count);
  // The surface's planar action on the bolt (friction and the edge's push) and the drop gate:
  // eq 20 with the groove, or the environment's inputs (see the header).
  Eigen::Vector2d surface;
  double gate;
  if (environment_input_) {
    const double normal = std::max(0.0, EvalVectorInput(context, environment_force_port_)[0]);
    const ConstVectorView w = EvalVectorInput(context, environment_wrench_port_);
    surface = Eigen::Vector2d(w[0], w[1]) * (1 - engaged);
    const double unsupported =
        f_cmd > 0 ? 1 - SmoothStep(normal / (param(drop_force_ratio_) * f_cmd)) : 0.0;
    gate = std::max(unsupported, engaged);
  } else {
    const SurfaceAction action =
        HoleSurface(context, p, rel, v, s[kRotation], delta, f_cmd, engaged);
    surface = action.force;
    gate = action.gate;
  }
  const Eigen::Vector2d wall = -param(wall_stiffness_) * engaged * rel;
  const Eigen::Vector2d spring(kx * (cmd[0] - s[kX]), ky * (cmd[1] - s[kY]));
  const Eigen::Vector2d damper(2 * zeta * std::sqrt(kx * m) * v.x(),
                               2 * zeta * std::sqrt(ky * m) * v.y());
  const Eigen::Vector2d a = (spring - damper + surface + wall) / m;

  const double z_rate =
      s[kDepth] < param(hole_depth_) ? gate * f_cmd / param(insertion_damping_) : 0.0;

  xdot[kX] = v.x();
  xdot[kY] = v.y();
  xdot[kVx] = a.x();
  xdot[kVy] = a.y();
  xdot[kDepth] = z_rate;
  xdot[kRotation] =
      (kpsi * (psi_cmd - s[kRotation]) - param(groove_lock_stiffness_) * engaged * delta) /
      param(rotational_damping_);
}

void BoltOnSurface::TiltDerivatives(const Context& context, VectorView xdot) const {
  const auto param = [&context](ParameterIndex index) {
    return context.get_numeric_parameter_scalar(index);
  };
  const ConstVectorView s = context.get_continuous_state();
  const ConstVectorView cmd = EvalVectorInput(context, InputPortIndex{0});
  const double psi_cmd = EvalVectorInput(context, InputPortIndex{1})[0];
  const double f_cmd = std::max(0.0, EvalVectorInput(context, InputPortIndex{2})[0]);
  const ConstVectorView g = EvalVectorInput(context, InputPortIndex{3});
  const Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>> k(g.data());
  const double m = param(mass_), zeta = param(damping_ratio_), l = param(tip_offset_);
  const double inertia = param(tilt_inertia_);
  // The grasp centre's displacement from its commanded pose; z is not a state (see the header).
  Eigen::Matrix<double, 6, 1> dx;
  dx << s[kX] - cmd[0], s[kY] - cmd[1], 0, s[kTiltX], s[kTiltY], s[kRotation] - psi_cmd;
  const Eigen::Matrix<double, 6, 1> restoring = -k * dx;

  // The contact is at the tip: its position relative to the hole and its velocity.
  const Eigen::Vector2d hole = Hole(context);
  const HoleContactParameters p = Contact(context, f_cmd);
  const Eigen::Vector2d rel = ContactPoint(context) - hole;
  const Eigen::Vector2d v(s[kVx], s[kVy]);
  const Eigen::Vector2d omega(s[kTiltRateX], s[kTiltRateY]);
  // The tip's displacement's Jacobian in (theta_x, theta_y): its velocity J omega, and the
  // generalised moments J' F of a tip force F (r x F = (-L F_y, L F_x) for small angles).
  const double cx = std::cos(s[kTiltX]), sx = std::sin(s[kTiltX]);
  const double cy = std::cos(s[kTiltY]), sy = std::sin(s[kTiltY]);
  Eigen::Matrix2d jacobian;
  jacobian << 0, l * cy, -l * cy * cx, l * sy * sx;
  const Eigen::Vector2d v_tip = v + jacobian * omega;
  const double engaged = SmoothStep(s[kDepth] / param(engagement_depth_));
  const double delta = GrooveMisalignment(s[kRotation], p.groove_angle, p.groove_count);
  const SurfaceAction action =
      HoleSurface(context, p, rel, v_tip, s[kRotation], delta, f_cmd, engaged);
  const Eigen::Vector2d wall = -param(wall_stiffness_) * engaged * rel;
  const Eigen::Vector2d tip_force = action.force + wall;
  const double tilt = std::hypot(s[kTiltX], s[kTiltY]);
  const double upright = 1 - SmoothStep(tilt / param(tilt_tolerance_));
  const double gate = upright * action.gate;

  const auto damping = [zeta](double stiffness, double inertia_or_mass) {
    return 2 * zeta * std::sqrt(std::max(0.0, stiffness) * inertia_or_mass);
  };
  xdot[kX] = v.x();
  xdot[kY] = v.y();
  xdot[kVx] = (restoring[0] - damping(k(0, 0), m) * v.x() + tip_force.x()) / m;
  xdot[kVy] = (restoring[1] - damping(k(1, 1), m) * v.y() + tip_force.y()) / m;
  xdot[kDepth] = s[kDepth] < param(hole_depth_) ? gate * f_cmd / param(insertion_damping_) : 0.0;
  xdot[kRotation] =
      (restoring[5] - param(groove_lock_stiffness_) * engaged * delta) / param(rotational_damping_);
  const Eigen::Vector2d moment = jacobian.transpose() * tip_force;
  xdot[kTiltX] = omega.x();
  xdot[kTiltY] = omega.y();
  xdot[kTiltRateX] = (restoring[3] - damping(k(3, 3), inertia) * omega.x() + moment.x()) / inertia;
  xdot[kTiltRateY] = (restoring[4] - damping(k(4, 4), inertia) * omega.y() + moment.y()) / inertia;
}

void BoltOnSurface::CalcTilt(const Context& context, VectorView y) const {
  const ConstVectorView s = context.get_continuous_state();
  y[0] = s[kTiltX];
  y[1] = s[kTiltY];
}

void BoltOnSurface::CalcTipPosition(const Context& context, VectorView y) const {
  const Eigen::Vector2d tip = ContactPoint(context);
  y[0] = tip.x();
  y[1] = tip.y();
}

void BoltOnSurface::CalcPosition(const Context& context, VectorView y) const {
  const ConstVectorView s = context.get_continuous_state();
  y[0] = s[kX];
  y[1] = s[kY];
}

void BoltOnSurface::CalcVelocity(const Context& context, VectorView y) const {
  const ConstVectorView s = context.get_continuous_state();
  y[0] = s[kVx];
  y[1] = s[kVy];
}

void BoltOnSurface::CalcRotation(const Context& context, VectorView y) const {
  y[0] = context.get_continuous_state()[kRotation];
}

void BoltOnSurface::CalcDepth(const Context& context, VectorView y) const {
  y[0] = context.get_continuous_state()[kDepth];
}

void BoltOnSurface::CalcForce(const Context& context, VectorView y) const {
  y[0] = SurfaceForce(context);
}

}  // namespace handsim::assembly
