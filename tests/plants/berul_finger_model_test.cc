// The planar finger model against hand-derived two-link formulas, finite differences (in the test
// only) and the defining properties of the Christoffel-symbol Coriolis matrix.
#include <catch2/catch.hpp>
#include <cmath>

#include "plants/berul/finger_model.h"

using namespace handsim::berul;

namespace {

PlanarChain Chain(int n) {
  PlanarChain c;
  const double lengths[] = {0.045, 0.03, 0.022, 0.04};
  const double masses[] = {0.025, 0.015, 0.01, 0.02};
  c.lengths = JointVector::Map(lengths, n);
  c.masses = JointVector::Map(masses, n);
  c.gravity = GravityVector(9.81, -1.2);
  return c;
}

JointVector Config(int n, double seed) {
  JointVector q(n);
  for (int i = 0; i < n; ++i) q[i] = std::sin(seed * (i + 1) + 0.3 * i) * 1.4;
  return q;
}

// Written out here, independently of the model: the centre of link i from plain trigonometry.
Eigen::Vector2d CenterByHand(const PlanarChain& c, const JointVector& q, int i) {
  Eigen::Vector2d p(0, 0);
  double phi = 0;
  for (int j = 0; j <= i; ++j) {
    phi += q[j];
    const double lever = j < i ? c.lengths[j] : c.lengths[i] / 2;
    p += lever * Eigen::Vector2d(std::cos(phi), std::sin(phi));
  }
  return p;
}

double PotentialByHand(const PlanarChain& c, const JointVector& q) {
  double U = 0;
  for (int i = 0; i < c.num_links(); ++i) U -= c.masses[i] * c.gravity.dot(CenterByHand(c, q, i));
  return U;
}

JointMatrix FiniteDifferenceDM(const PlanarChain& c, const JointVector& q, int s) {
  const double h = 1e-6;
  JointVector qp = q, qm = q;
  qp[s] += h;
  qm[s] -= h;
  return (MassMatrix(c, qp) - MassMatrix(c, qm)) / (2 * h);
}

}  // namespace

TEST_CASE("the two-link mass matrix and gravity match the textbook closed form") {
  const PlanarChain c = Chain(2);
  const double l1 = c.lengths[0], l2 = c.lengths[1], m1 = c.masses[0], m2 = c.masses[1];
  const double lc1 = l1 / 2, lc2 = l2 / 2, I1 = m1 * l1 * l1 / 12, I2 = m2 * l2 * l2 / 12;
  for (double seed : {0.1, 0.7, 2.3}) {
    const JointVector q = Config(2, seed);
    const double c2 = std::cos(q[1]);
    const JointMatrix M = MassMatrix(c, q);
    CHECK(M(0, 0) ==
          Approx(I1 + I2 + m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2)));
    CHECK(M(0, 1) == Approx(I2 + m2 * (lc2 * lc2 + l1 * lc2 * c2)));
    CHECK(M(1, 0) == Approx(M(0, 1)));
    CHECK(M(1, 1) == Approx(I2 + m2 * lc2 * lc2));
    // Gravity (0, -g): G1 = (m1 lc1 + m2 l1) g cos q1 + m2 lc2 g cos(q1 + q2), G2 = m2 lc2 g
    // cos(q1+q2).
    PlanarChain down = c;
    down.gravity = Eigen::Vector2d(0, -9.81);
    const JointVector G = GravityTorque(down, q);
    const double g = 9.81, c1 = std::cos(q[0]), c12 = std::cos(q[0] + q[1]);
    CHECK(G[0] == Approx((m1 * lc1 + m2 * l1) * g * c1 + m2 * lc2 * g * c12));
    CHECK(G[1] == Approx(m2 * lc2 * g * c12));
  }
}

TEST_CASE("the mass matrix is symmetric positive definite for one to four links") {
  for (int n = 1; n <= kMaxLinks; ++n) {
    for (double seed : {0.2, 1.1, 3.7}) {
      const JointMatrix M = MassMatrix(Chain(n), Config(n, seed));
      CHECK((M - M.transpose()).norm() == Approx(0).margin(1e-15));
      Eigen::SelfAdjointEigenSolver<JointMatrix> eig(M);
      CHECK(eig.eigenvalues().minCoeff() > 0);
    }
  }
}

TEST_CASE("the analytic dM/dq matches central differences of M") {
  for (int n = 1; n <= kMaxLinks; ++n) {
    const PlanarChain c = Chain(n);
    const JointVector q = Config(n, 0.9);
    for (int s = 0; s < n; ++s) {
      const JointMatrix fd = FiniteDifferenceDM(c, q, s);
      CHECK((MassMatrixDerivative(c, q, s) - fd).norm() <= 1e-8 * (1e-6 + fd.norm()) + 1e-12);
    }
  }
}

TEST_CASE("V is built from Christoffel symbols of M and makes M_dot - 2V skew-symmetric") {
  for (int n = 2; n <= kMaxLinks; ++n) {
    const PlanarChain c = Chain(n);
    const JointVector q = Config(n, 1.7), qd = Config(n, 0.4) * 3.0;
    // Christoffel symbols from finite differences of M only.
    JointMatrix dM[kMaxLinks];
    for (int s = 0; s < n; ++s) dM[s] = FiniteDifferenceDM(c, q, s);
    JointMatrix V_fd = JointMatrix::Zero(n, n), M_dot = JointMatrix::Zero(n, n);
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int s = 0; s < n; ++s)
          V_fd(k, j) += 0.5 * (dM[s](k, j) + dM[j](k, s) - dM[k](j, s)) * qd[s];
    for (int s = 0; s < n; ++s) M_dot += dM[s] * qd[s];
    const JointMatrix V = CoriolisMatrix(c, q, qd);
    CHECK((V - V_fd).norm() <= 1e-7 * V_fd.norm());
    const JointMatrix N = M_dot - 2 * V;
    CHECK((N + N.transpose()).norm() <= 1e-7 * M_dot.norm());
  }
}

TEST_CASE("the two-link Coriolis torque matches the textbook h = m2 l1 lc2 sin q2 form") {
  const PlanarChain c = Chain(2);
  const JointVector q = Config(2, 0.5), qd = Config(2, 1.3) * 2.0;
  const double h = c.masses[1] * c.lengths[0] * c.lengths[1] / 2 * std::sin(q[1]);
  const JointVector tau = CoriolisMatrix(c, q, qd) * qd;
  CHECK(tau[0] == Approx(-h * (2 * qd[0] * qd[1] + qd[1] * qd[1])));
  CHECK(tau[1] == Approx(h * qd[0] * qd[0]));
}

TEST_CASE("gravity torque is the gradient of a hand-written potential energy") {
  for (int n = 1; n <= kMaxLinks; ++n) {
    const PlanarChain c = Chain(n);
    const JointVector q = Config(n, 2.1);
    const JointVector G = GravityTorque(c, q);
    CHECK(PotentialEnergy(c, q) == Approx(PotentialByHand(c, q)));
    for (int s = 0; s < n; ++s) {
      const double h = 1e-6;
      JointVector qp = q, qm = q;
      qp[s] += h;
      qm[s] -= h;
      CHECK(G[s] ==
            Approx((PotentialByHand(c, qp) - PotentialByHand(c, qm)) / (2 * h)).margin(1e-9));
    }
  }
}

TEST_CASE("fingertip position and Jacobian match trigonometry and central differences") {
  const PlanarChain c2 = Chain(2);
  const JointVector q2 = Config(2, 0.8);
  const Eigen::Vector2d tip = FingertipPosition(c2, q2);
  CHECK(tip.x() ==
        Approx(c2.lengths[0] * std::cos(q2[0]) + c2.lengths[1] * std::cos(q2[0] + q2[1])));
  CHECK(tip.y() ==
        Approx(c2.lengths[0] * std::sin(q2[0]) + c2.lengths[1] * std::sin(q2[0] + q2[1])));
  for (int n = 1; n <= kMaxLinks; ++n) {
    const PlanarChain c = Chain(n);
    const JointVector q = Config(n, 1.3);
    const PlanarJacobian J = FingertipJacobian(c, q);
    for (int s = 0; s < n; ++s) {
      const double h = 1e-6;
      JointVector qp = q, qm = q;
      qp[s] += h;
      qm[s] -= h;
      const Eigen::Vector2d fd = (FingertipPosition(c, qp) - FingertipPosition(c, qm)) / (2 * h);
      CHECK((J.col(s) - fd).norm() <= 1e-9);
    }
    // Link-centre Jacobians too: M is built from them.
    for (int i = 0; i < n; ++i) {
      const PlanarJacobian Jc = LinkCenterJacobian(c, q, i);
      for (int s = 0; s < n; ++s) {
        const double h = 1e-6;
        JointVector qp = q, qm = q;
        qp[s] += h;
        qm[s] -= h;
        const Eigen::Vector2d fd = (CenterByHand(c, qp, i) - CenterByHand(c, qm, i)) / (2 * h);
        CHECK((Jc.col(s) - fd).norm() <= 1e-9);
      }
    }
  }
}

TEST_CASE("the cylindrical radius r is the planar distance to the centre and dr/dq matches FD") {
  const PlanarChain c = Chain(3);
  const Eigen::Vector2d center(0.04, 0.035);
  const JointVector q = Config(3, 0.6);
  const TaskRadius tr = CylindricalRadius(FingertipPosition(c, q), FingertipJacobian(c, q), center);
  CHECK(tr.r == Approx((FingertipPosition(c, q) - center).norm()));
  // Straight finger along x: tip (l1 + l2 + l3, 0), so r is the distance from there to the centre.
  const double L = c.lengths.sum();
  const JointVector zero = JointVector::Zero(3);
  CHECK(CylindricalRadius(FingertipPosition(c, zero), FingertipJacobian(c, zero), center).r ==
        Approx(std::hypot(L - 0.04, 0.035)));
  for (int s = 0; s < 3; ++s) {
    const double h = 1e-6;
    JointVector qp = q, qm = q;
    qp[s] += h;
    qm[s] -= h;
    const double fd =
        ((FingertipPosition(c, qp) - center).norm() - (FingertipPosition(c, qm) - center).norm()) /
        (2 * h);
    CHECK(tr.jacobian[s] == Approx(fd).margin(1e-9));
  }
}

TEST_CASE("the spherical radius r is the 3D distance to the centre and dr/dq matches FD") {
  // A made-up spatial finger: a planar two-link chain whose plane turns by q2 about the base x axis
  // (a thumb-like abduction); tip = (x, y cos q2, y sin q2).
  const PlanarChain c = Chain(2);
  auto tip3 = [&](const JointVector& q) {
    const Eigen::Vector2d p = FingertipPosition(c, q.head(2));
    return Eigen::Vector3d(p.x(), p.y() * std::cos(q[2]), p.y() * std::sin(q[2]));
  };
  JointVector q(3);
  q << 0.4, 0.7, 0.3;
  const Eigen::Vector2d p = FingertipPosition(c, q.head(2));
  const PlanarJacobian Jp = FingertipJacobian(c, q.head(2));
  SpatialJacobian J(3, 3);
  J.col(0) << Jp(0, 0), Jp(1, 0) * std::cos(q[2]), Jp(1, 0) * std::sin(q[2]);
  J.col(1) << Jp(0, 1), Jp(1, 1) * std::cos(q[2]), Jp(1, 1) * std::sin(q[2]);
  J.col(2) << 0, -p.y() * std::sin(q[2]), p.y() * std::cos(q[2]);
  const Eigen::Vector3d center(0.03, 0.01, 0.02);
  const TaskRadius tr = SphericalRadius(tip3(q), J, center);
  CHECK(tr.r == Approx((tip3(q) - center).norm()));
  for (int s = 0; s < 3; ++s) {
    const double h = 1e-6;
    JointVector qp = q, qm = q;
    qp[s] += h;
    qm[s] -= h;
    const double fd = ((tip3(qp) - center).norm() - (tip3(qm) - center).norm()) / (2 * h);
    CHECK(tr.jacobian[s] == Approx(fd).margin(1e-9));
  }
}

TEST_CASE("smooth friction is odd, tends to b v + Fc, and peaks near Fs at small speed") {
  FrictionParameters f;
  f.viscous = 2e-4;
  f.coulomb = 3e-3;
  f.stiction = 4e-3;
  f.stribeck_velocity = 0.1;
  f.smoothing_velocity = 0.002;
  CHECK(FrictionTorque(f, 0.0) == 0.0);
  for (double v : {1e-4, 3e-3, 0.05, 0.7, 5.0})
    CHECK(FrictionTorque(f, -v) == -FrictionTorque(f, v));
  // Far above the Stribeck speed: viscous plus Coulomb.
  CHECK(FrictionTorque(f, 2.0) == Approx(f.viscous * 2.0 + f.coulomb).epsilon(1e-9));
  // Near zero: a steep linear ramp of slope Fs / eps (+ b).
  CHECK(FrictionTorque(f, 1e-6) / 1e-6 ==
        Approx(f.stiction / f.smoothing_velocity + f.viscous).epsilon(1e-4));
  // The peak: scan the speed.
  double best_v = 0, best = 0;
  for (double v = 1e-5; v < 1.0; v *= 1.01) {
    const double t = FrictionTorque(f, v);
    if (t > best) best = t, best_v = v;
  }
  CHECK(best > f.coulomb + 0.8 * (f.stiction - f.coulomb));
  CHECK(best <= f.stiction + f.viscous * best_v);
  CHECK(best_v > f.smoothing_velocity);
  CHECK(best_v < f.stribeck_velocity);
  // Beyond the peak friction falls (the Stribeck dip) before viscous friction takes over.
  CHECK(FrictionTorque(f, 0.2) < best);
}

TEST_CASE(
    "push-rod reduction: M_red = c^T M c and the reduced Coriolis term is 1/2 dM_red/dtheta") {
  const PlanarChain c = Chain(3);
  CouplingMatrix C(3, 1);
  C << 1.0, 1.1, 0.8;
  JointVector offset(3);
  offset << 0.1, 0.0, -0.05;
  JointVector theta(1), theta_dot(1);
  theta << 0.6;
  theta_dot << 2.5;
  const ReducedDynamics red = ReduceDynamics(c, C, offset, theta, theta_dot);
  const JointVector q = offset + C * theta;
  CHECK(red.mass(0, 0) == Approx((C.transpose() * MassMatrix(c, q) * C)(0, 0)));
  CHECK(red.gravity[0] == Approx(C.col(0).dot(GravityTorque(c, q))));
  // For one degree of freedom, Lagrange gives m(theta) theta'' + 1/2 m'(theta) theta'^2 + ...
  auto m_red = [&](double th) {
    const JointVector qq = offset + C.col(0) * th;
    return C.col(0).dot(MassMatrix(c, qq) * C.col(0));
  };
  const double h = 1e-6;
  const double dm = (m_red(theta[0] + h) - m_red(theta[0] - h)) / (2 * h);
  CHECK(red.coriolis[0] == Approx(0.5 * dm * theta_dot[0] * theta_dot[0]).epsilon(1e-6));
}

TEST_CASE("the reduced Coriolis vector equals V qd from Christoffel symbols of FD mass matrices") {
  // ReduceDynamics sums m_i Jv_i^T (Jv_i' qd) over the links; Lagrange's V qd, built here from
  // finite differences of M alone, must agree for every chain length.
  for (int n = 1; n <= kMaxLinks; ++n) {
    const PlanarChain c = Chain(n);
    const JointVector q = Config(n, 0.9), qd = Config(n, 2.3) * 4.0;
    JointMatrix dM[kMaxLinks];
    for (int s = 0; s < n; ++s) dM[s] = FiniteDifferenceDM(c, q, s);
    JointVector bias_fd = JointVector::Zero(n);
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int s = 0; s < n; ++s)
          bias_fd[k] += 0.5 * (dM[s](k, j) + dM[j](k, s) - dM[k](j, s)) * qd[s] * qd[j];
    const CouplingMatrix identity = CouplingMatrix::Identity(n, n);
    const ReducedDynamics red = ReduceDynamics(c, identity, JointVector::Zero(n), q, qd);
    CHECK((red.coriolis - bias_fd).norm() <= 1e-7 * (bias_fd.norm() + 1e-9));
    CHECK((red.mass - MassMatrix(c, q)).norm() <= 1e-14);
  }
}
