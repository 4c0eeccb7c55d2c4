#include "plants/berul/finger_model.h"

#include <array>
#include <cmath>
#include <string>

#include "framework/types.h"

namespace handsim::berul {
namespace {

// Absolute link directions u_j = (cos phi_j, sin phi_j) and their derivatives u'_j = d u_j/d phi_j.
struct LinkDirections {
  std::array<Eigen::Vector2d, kMaxLinks> u;
  std::array<Eigen::Vector2d, kMaxLinks> du;
};

LinkDirections Directions(const JointVector& q) {
  LinkDirections d;
  double phi = 0;
  for (int j = 0; j < q.size(); ++j) {
    phi += q[j];
    const double c = std::cos(phi), s = std::sin(phi);
    d.u[j] = Eigen::Vector2d(c, s);
    d.du[j] = Eigen::Vector2d(-s, c);
  }
  return d;
}

// The lever of link j in the position of the centre of link i: a whole link before it, half of
// link i itself.
double Lever(const PlanarChain& chain, int i, int j) {
  return j < i ? chain.lengths[j] : 0.5 * chain.lengths[i];
}

double RodInertia(const PlanarChain& chain, int i) {
  return chain.masses[i] * chain.lengths[i] * chain.lengths[i] / 12.0;
}

// Column k of Jv_i: d p_ci / d q_k = sum_{j=k..i} a_ij u'_j (phi_j depends on q_k iff k <= j).
PlanarJacobian CenterJacobian(const PlanarChain& chain, const LinkDirections& d, int i) {
  const int n = chain.num_links();
  PlanarJacobian J = PlanarJacobian::Zero(2, n);
  for (int k = 0; k <= i; ++k)
    for (int j = k; j <= i; ++j) J.col(k) += Lever(chain, i, j) * d.du[j];
  return J;
}

// d Jv_i / d q_s: since d u'_j / d q_s = -u_j [s <= j], column k is -sum_{j=max(k,s)..i} a_ij u_j.
PlanarJacobian CenterJacobianDerivative(const PlanarChain& chain, const LinkDirections& d, int i,
                                        int s) {
  const int n = chain.num_links();
  PlanarJacobian dJ = PlanarJacobian::Zero(2, n);
  for (int k = 0; k <= i; ++k)
    for (int j = std::max(k, s); j <= i; ++j) dJ.col(k) -= Lever(chain, i, j) * d.u[j];
  return dJ;
}

// The dynamics terms from precomputed directions: one set of sin/cos per evaluation instead of
// one per term (the trigonometry was a third of bench/ismc_grasp's time).
JointMatrix MassMatrixOf(const PlanarChain& chain, const LinkDirections& d) {
  const int n = chain.num_links();
  JointMatrix M = JointMatrix::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    const PlanarJacobian Jv = CenterJacobian(chain, d, i);
    M.noalias() += chain.masses[i] * Jv.transpose() * Jv;
    // Jw_i is 1 for joints 0..i: the rotational term fills the leading (i+1) x (i+1) block.
    M.topLeftCorner(i + 1, i + 1).array() += RodInertia(chain, i);
  }
  return M;
}

JointMatrix MassMatrixDerivativeOf(const PlanarChain& chain, const LinkDirections& d, int s) {
  const int n = chain.num_links();
  JointMatrix dM = JointMatrix::Zero(n, n);
  // The rotational terms are constant; only the translational ones depend on q.
  for (int i = s; i < n; ++i) {  // link i does not depend on q_s for s > i
    const PlanarJacobian Jv = CenterJacobian(chain, d, i);
    const PlanarJacobian dJv = CenterJacobianDerivative(chain, d, i, s);
    const JointMatrix product = dJv.transpose() * Jv;
    dM += chain.masses[i] * (product + product.transpose());
  }
  return dM;
}

JointMatrix CoriolisMatrixOf(const PlanarChain& chain, const LinkDirections& d,
                             const JointVector& qd) {
  const int n = chain.num_links();
  std::array<JointMatrix, kMaxLinks> dM;
  for (int s = 0; s < n; ++s) dM[s] = MassMatrixDerivativeOf(chain, d, s);
  JointMatrix V = JointMatrix::Zero(n, n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int s = 0; s < n; ++s)
        V(k, j) += 0.5 * (dM[s](k, j) + dM[j](k, s) - dM[k](j, s)) * qd[s];
  return V;
}

JointVector GravityTorqueOf(const PlanarChain& chain, const LinkDirections& d) {
  const int n = chain.num_links();
  JointVector G = JointVector::Zero(n);
  for (int i = 0; i < n; ++i)
    G.noalias() -= chain.masses[i] * CenterJacobian(chain, d, i).transpose() * chain.gravity;
  return G;
}

}  // namespace

Eigen::Vector2d GravityVector(double g, double angle) {
  return g * Eigen::Vector2d(std::cos(angle), std::sin(angle));
}

void CheckChain(const PlanarChain& chain, const char* who) {
  const int n = chain.num_links();
  if (n < 1 || n > kMaxLinks)
    throw DiagramError(std::string(who) + ": the finger must have 1 to " +
                       std::to_string(kMaxLinks) + " links, got " + std::to_string(n));
  if (chain.masses.size() != n)
    throw DiagramError(std::string(who) + ": link_masses must have one entry per link (" +
                       std::to_string(n) + "), got " + std::to_string(chain.masses.size()));
  for (int i = 0; i < n; ++i) {
    if (!(chain.lengths[i] > 0))
      throw DiagramError(std::string(who) + ": link_lengths must be > 0 m");
    if (!(chain.masses[i] > 0))
      throw DiagramError(std::string(who) + ": link_masses must be > 0 kg");
  }
}

Eigen::Vector2d LinkCenter(const PlanarChain& chain, const JointVector& q, int i) {
  const LinkDirections d = Directions(q);
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  for (int j = 0; j <= i; ++j) p += Lever(chain, i, j) * d.u[j];
  return p;
}

PlanarJacobian LinkCenterJacobian(const PlanarChain& chain, const JointVector& q, int i) {
  return CenterJacobian(chain, Directions(q), i);
}

JointMatrix MassMatrix(const PlanarChain& chain, const JointVector& q) {
  return MassMatrixOf(chain, Directions(q));
}

JointMatrix MassMatrixDerivative(const PlanarChain& chain, const JointVector& q, int s) {
  return MassMatrixDerivativeOf(chain, Directions(q), s);
}

JointMatrix CoriolisMatrix(const PlanarChain& chain, const JointVector& q, const JointVector& qd) {
  return CoriolisMatrixOf(chain, Directions(q), qd);
}

JointVector GravityTorque(const PlanarChain& chain, const JointVector& q) {
  return GravityTorqueOf(chain, Directions(q));
}

double PotentialEnergy(const PlanarChain& chain, const JointVector& q) {
  double U = 0;
  for (int i = 0; i < chain.num_links(); ++i)
    U -= chain.masses[i] * chain.gravity.dot(LinkCenter(chain, q, i));
  return U;
}

double KineticEnergy(const PlanarChain& chain, const JointVector& q, const JointVector& qd) {
  return 0.5 * qd.dot(MassMatrix(chain, q) * qd);
}

Eigen::Vector2d FingertipPosition(const PlanarChain& chain, const JointVector& q) {
  const LinkDirections d = Directions(q);
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  for (int j = 0; j < chain.num_links(); ++j) p += chain.lengths[j] * d.u[j];
  return p;
}

PlanarJacobian FingertipJacobian(const PlanarChain& chain, const JointVector& q) {
  const int n = chain.num_links();
  const LinkDirections d = Directions(q);
  PlanarJacobian J = PlanarJacobian::Zero(2, n);
  for (int k = 0; k < n; ++k)
    for (int j = k; j < n; ++j) J.col(k) += chain.lengths[j] * d.du[j];
  return J;
}

PlanarFingertip Fingertip(const PlanarChain& chain, const JointVector& q) {
  const int n = chain.num_links();
  const LinkDirections d = Directions(q);
  PlanarFingertip out{Eigen::Vector2d::Zero(), PlanarJacobian::Zero(2, n)};
  // Column k sums the links from k to the tip: accumulate from the tip backwards.
  Eigen::Vector2d tail = Eigen::Vector2d::Zero();
  for (int j = n - 1; j >= 0; --j) {
    out.position += chain.lengths[j] * d.u[j];
    tail += chain.lengths[j] * d.du[j];
    out.jacobian.col(j) = tail;
  }
  return out;
}

TaskRadius CylindricalRadius(const Eigen::Vector2d& tip, const PlanarJacobian& tip_jacobian,
                             const Eigen::Vector2d& center) {
  TaskRadius out;
  const Eigen::Vector2d e = tip - center;
  out.r = e.norm();
  out.jacobian = JointVector::Zero(tip_jacobian.cols());
  if (out.r > 0) out.jacobian.noalias() = tip_jacobian.transpose() * (e / out.r);
  return out;
}

TaskRadius SphericalRadius(const Eigen::Vector3d& tip, const SpatialJacobian& tip_jacobian,
                           const Eigen::Vector3d& center) {
  TaskRadius out;
  const Eigen::Vector3d e = tip - center;
  out.r = e.norm();
  out.jacobian = JointVector::Zero(tip_jacobian.cols());
  if (out.r > 0) out.jacobian.noalias() = tip_jacobian.transpose() * (e / out.r);
  return out;
}

double FrictionTorque(const FrictionParameters& p, double velocity) {
  const double x = velocity / p.stribeck_velocity;
  const double level = p.coulomb + (p.stiction - p.coulomb) * std::exp(-x * x);
  return p.viscous * velocity + level * std::tanh(velocity / p.smoothing_velocity);
}

ReducedDynamics ReduceDynamics(const PlanarChain& chain, const CouplingMatrix& coupling,
                               const JointVector& offset, const JointVector& theta,
                               const JointVector& theta_dot) {
  const CoupledChainView view = ViewOf(chain, coupling, offset);
  const CoupledChainState s =
      EvaluateCoupledChain(view, chain.gravity, theta.data(), theta_dot.data(), true);
  const int d = view.num_dofs;
  ReducedDynamics out;
  out.mass = s.mass.topLeftCorner(d, d);
  out.coriolis = s.coriolis.head(d);
  out.gravity = s.gravity.head(d);
  return out;
}

CoupledChainView ViewOf(const PlanarChain& chain, const CouplingMatrix& coupling,
                        const JointVector& offset) {
  CoupledChainView v;
  v.num_links = chain.num_links();
  v.num_dofs = static_cast<int>(coupling.cols());
  v.lengths = chain.lengths.data();
  v.masses = chain.masses.size() == chain.lengths.size() ? chain.masses.data() : nullptr;
  v.coupling = coupling.data();  // a plain matrix: column-major, leading dimension rows()
  v.offset = offset.size() == chain.lengths.size() ? offset.data() : nullptr;
  return v;
}

namespace {

// EvaluateCoupledChain for N links and D dofs known at compile time: the loops unroll and the
// 2-vectors stay in registers (the dynamic-size version spent most of its time on bookkeeping).
template <int N, int D, bool kDynamics>
void EvaluateFixed(const CoupledChainView& chain, const Eigen::Vector2d& gravity,
                   const double* theta, const double* theta_dot, CoupledChainState* out) {
  // Link angles q = offset + C theta, absolute angles phi_j = q_0 + ... + q_j, their rates and
  // Phi_jc = d phi_j / d theta_c (the running sums of C's rows). One sin/cos per link, shared by
  // everything below.
  double cos_phi[N], sin_phi[N], rate[N], Phi[N][D];
  double phi = 0, phi_rate = 0;
  for (int j = 0; j < N; ++j) {
    double q = 0, qd = 0;
    for (int c = 0; c < D; ++c) {
      const double C = chain.coupling[j + c * N];
      q += C * theta[c];
      if (theta_dot != nullptr) qd += C * theta_dot[c];
      Phi[j][c] = (j > 0 ? Phi[j - 1][c] : 0.0) + C;
    }
    if (chain.offset != nullptr) q = chain.offset[j] + q;
    phi += q;
    phi_rate += qd;
    const double c = std::cos(phi), s = std::sin(phi);
    cos_phi[j] = c;
    sin_phi[j] = s;
    rate[j] = phi_rate;
  }
  // Walk from the base with the sums over the links before link i: the joint point
  // P = sum l_j u_j, its tangents dP/dtheta_c = sum l_j Phi_jc u'_j and the velocity-product sum
  // sum l_j phi_j'^2 u_j (u_j = (cos, sin) phi_j, u'_j = (-sin, cos) phi_j). The centre of link i
  // adds half of link i to each.
  Eigen::Vector2d joint = Eigen::Vector2d::Zero(), centripetal = Eigen::Vector2d::Zero();
  Eigen::Vector2d tangent[D];
  for (int c = 0; c < D; ++c) tangent[c].setZero();
  double mass[D][D] = {}, coriolis[D] = {}, gravity_torque[D] = {};
  for (int i = 0; i < N; ++i) {
    const Eigen::Vector2d u(cos_phi[i], sin_phi[i]), du(-sin_phi[i], cos_phi[i]);
    const double l = chain.lengths[i], w2 = rate[i] * rate[i];
    if constexpr (kDynamics) {
      const double h = 0.5 * l, m = chain.masses[i], inertia = m * l * l / 12.0;
      Eigen::Vector2d center_tangent[D];
      for (int c = 0; c < D; ++c) center_tangent[c] = tangent[c] + (h * Phi[i][c]) * du;
      // The centre's acceleration at theta'' = 0; the rods' spin adds no velocity terms in the
      // plane. Its virtual work along T_ic is the reduced V qd (Coriolis/centrifugal).
      const Eigen::Vector2d center_acceleration = -(centripetal + (h * w2) * u);
      for (int a = 0; a < D; ++a) {
        coriolis[a] += m * center_tangent[a].dot(center_acceleration);
        gravity_torque[a] -= m * center_tangent[a].dot(gravity);
        for (int b = 0; b <= a; ++b)
          mass[a][b] +=
              m * center_tangent[a].dot(center_tangent[b]) + inertia * Phi[i][a] * Phi[i][b];
      }
    }
    joint += l * u;
    for (int c = 0; c < D; ++c) tangent[c] += (l * Phi[i][c]) * du;
    centripetal += (l * w2) * u;
  }
  out->num_dofs = D;
  if constexpr (kDynamics) {
    for (int a = 0; a < D; ++a) {
      out->coriolis[a] = coriolis[a];
      out->gravity[a] = gravity_torque[a];
      for (int b = 0; b <= a; ++b) out->mass(a, b) = out->mass(b, a) = mass[a][b];
    }
  }
  out->tip = joint;
  out->tip_velocity.setZero();
  for (int c = 0; c < D; ++c) {
    out->tip_jacobian.col(c) = tangent[c];
    if (theta_dot != nullptr) out->tip_velocity += theta_dot[c] * tangent[c];
  }
  out->tip_velocity_product = -centripetal;
}

template <bool kDynamics>
void Evaluate(const CoupledChainView& chain, const Eigen::Vector2d& gravity, const double* theta,
              const double* theta_dot, CoupledChainState* out) {
  static_assert(kMaxLinks == 4, "one instantiation per (links, dofs) below");
  const int n = chain.num_links, d = chain.num_dofs;
  const auto fixed = [&](auto f) { f(chain, gravity, theta, theta_dot, out); };
  switch (n * 8 + d) {
    case 1 * 8 + 1:
      return fixed(EvaluateFixed<1, 1, kDynamics>);
    case 2 * 8 + 1:
      return fixed(EvaluateFixed<2, 1, kDynamics>);
    case 2 * 8 + 2:
      return fixed(EvaluateFixed<2, 2, kDynamics>);
    case 3 * 8 + 1:
      return fixed(EvaluateFixed<3, 1, kDynamics>);
    case 3 * 8 + 2:
      return fixed(EvaluateFixed<3, 2, kDynamics>);
    case 3 * 8 + 3:
      return fixed(EvaluateFixed<3, 3, kDynamics>);
    case 4 * 8 + 1:
      return fixed(EvaluateFixed<4, 1, kDynamics>);
    case 4 * 8 + 2:
      return fixed(EvaluateFixed<4, 2, kDynamics>);
    case 4 * 8 + 3:
      return fixed(EvaluateFixed<4, 3, kDynamics>);
    case 4 * 8 + 4:
      return fixed(EvaluateFixed<4, 4, kDynamics>);
    default:
      throw DiagramError("EvaluateCoupledChain: a chain needs 1 to " + std::to_string(kMaxLinks) +
                         " links and 1 to n_links dofs, got " + std::to_string(n) + " and " +
                         std::to_string(d));
  }
}

}  // namespace

void EvaluateCoupledChain(const CoupledChainView& chain, const Eigen::Vector2d& gravity,
                          const double* theta, const double* theta_dot, bool with_dynamics,
                          CoupledChainState* out) {
  if (with_dynamics)
    Evaluate<true>(chain, gravity, theta, theta_dot, out);
  else
    Evaluate<false>(chain, gravity, theta, theta_dot, out);
}

CoupledChainState EvaluateCoupledChain(const CoupledChainView& chain,
                                       const Eigen::Vector2d& gravity, const double* theta,
                                       const double* theta_dot, bool with_dynamics) {
  CoupledChainState out;
  EvaluateCoupledChain(chain, gravity, theta, theta_dot, with_dynamics, &out);
  return out;
}

TaskRadius CylindricalRadius(const CoupledChainState& state, const Eigen::Vector2d& center) {
  TaskRadius out;
  const int d = state.num_dofs;
  const Eigen::Vector2d e = state.tip - center;
  out.r = e.norm();
  out.jacobian.resize(d);
  if (!(out.r > 0)) {
    out.jacobian.setZero();
    return out;
  }
  const Eigen::Vector2d u = e / out.r;
  for (int c = 0; c < d; ++c) out.jacobian[c] = state.tip_jacobian.col(c).dot(u);
  return out;
}

std::array<CoupledLinkMotion, kMaxLinks> CoupledChainMotion(const PlanarChain& chain,
                                                            const JointVector& q,
                                                            const JointVector& coupling) {
  const LinkDirections d = Directions(q);
  const int n = chain.num_links();
  std::array<double, kMaxLinks> angle{}, angle_rate{};
  double phi = 0, rate = 0;
  for (int j = 0; j < n; ++j) {
    angle[j] = (phi += q[j]);
    angle_rate[j] = (rate += coupling[j]);
  }
  std::array<CoupledLinkMotion, kMaxLinks> out{};
  for (int i = 0; i < n; ++i) {
    CoupledLinkMotion& m = out[i];
    m.position.setZero();
    m.tangent.setZero();
    m.curvature.setZero();
    for (int j = 0; j <= i; ++j) {
      const double a = Lever(chain, i, j);
      m.position += a * d.u[j];
      m.tangent += a * angle_rate[j] * d.du[j];
      m.curvature -= a * angle_rate[j] * angle_rate[j] * d.u[j];
    }
    m.direction = d.u[i];
    m.angle = angle[i];
    m.angle_rate = angle_rate[i];
  }
  return out;
}

}  // namespace handsim::berul
