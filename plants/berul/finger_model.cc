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
  const JointVector q = offset + coupling * theta;
  const JointVector qd = coupling * theta_dot;
  const LinkDirections d = Directions(q);
  const int n = chain.num_links();
  // Absolute angular rates phi_j' = sum_{k <= j} qd_k.
  std::array<double, kMaxLinks> phi_rate{};
  double rate = 0;
  for (int j = 0; j < n; ++j) phi_rate[j] = (rate += qd[j]);
  JointMatrix mass = JointMatrix::Zero(n, n);
  JointVector bias = JointVector::Zero(n), gravity = JointVector::Zero(n);
  for (int i = 0; i < n; ++i) {
    const PlanarJacobian Jv = CenterJacobian(chain, d, i);
    mass.noalias() += chain.masses[i] * Jv.transpose() * Jv;
    mass.topLeftCorner(i + 1, i + 1).array() += RodInertia(chain, i);
    // V(q, qd) qd = sum_i m_i Jv_i^T (dJv_i/dt qd): the centre's acceleration at zero joint
    // acceleration, -sum_{j <= i} a_ij u_j phi_j'^2 (the links' rotational inertia adds no
    // velocity terms in the plane). Equal to the Christoffel form of CoriolisMatrix (tested),
    // without its n derivatives of M.
    Eigen::Vector2d centripetal = Eigen::Vector2d::Zero();
    for (int j = 0; j <= i; ++j)
      centripetal -= Lever(chain, i, j) * phi_rate[j] * phi_rate[j] * d.u[j];
    bias.noalias() += chain.masses[i] * Jv.transpose() * centripetal;
    gravity.noalias() -= chain.masses[i] * Jv.transpose() * chain.gravity;
  }
  ReducedDynamics out;
  out.mass = coupling.transpose() * mass * coupling;
  out.coriolis = coupling.transpose() * bias;
  out.gravity = coupling.transpose() * gravity;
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
