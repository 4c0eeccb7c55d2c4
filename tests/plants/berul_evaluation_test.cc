// The one-pass evaluations of the BERUL fingers (EvaluateCoupledChain, EvaluateThumb) and the
// closed-form Cholesky solve the controllers use, against the general Jacobian-based model of
// finger_model.h, finite differences of energies and positions, and Eigen's LLT; and the plants'
// shared per-state terms against a parameter changed in the context. (No heap allocation in a
// closed BERUL loop: allocation/berul_allocation_test.cc.)
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "blocks/compliance/task_space_model.h"
#include "plants/berul/berul_finger.h"
#include "plants/berul/berul_thumb.h"
#include "plants/berul/finger_model.h"
#include "plants/berul/grasped_object.h"
#include "plants/berul/task_space_models.h"

using namespace handsim;
using namespace handsim::berul;

namespace {

struct RandomChain {
  PlanarChain chain;
  CouplingMatrix coupling;
  JointVector offset, theta, theta_dot;
};

// A chain of n links, d dofs with a random (full-rank with probability 1) coupling, offset and
// state; lengths and masses of finger scale.
RandomChain MakeRandomChain(int n, int d, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  RandomChain c;
  c.chain.lengths.resize(n);
  c.chain.masses.resize(n);
  for (int i = 0; i < n; ++i) {
    c.chain.lengths[i] = 0.03 + 0.02 * unit(rng);
    c.chain.masses[i] = 0.02 + 0.01 * unit(rng);
  }
  c.chain.gravity = GravityVector(9.81, 3.0 * unit(rng));
  c.coupling.resize(n, d);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < d; ++k) c.coupling(i, k) = (i == k ? 1.0 : 0.0) + 0.6 * unit(rng);
  c.offset.resize(n);
  for (int i = 0; i < n; ++i) c.offset[i] = 0.5 * unit(rng);
  c.theta.resize(d);
  c.theta_dot.resize(d);
  for (int k = 0; k < d; ++k) {
    c.theta[k] = 1.2 * unit(rng);
    c.theta_dot[k] = 3.0 * unit(rng);
  }
  return c;
}

JointVector LinksOf(const RandomChain& c, const JointVector& theta) {
  return c.offset + c.coupling * theta;
}

// The reduced mass matrix from the general model (Jacobians of the link centres in q).
JointMatrix GeneralReducedMass(const RandomChain& c, const JointVector& theta) {
  return c.coupling.transpose() * MassMatrix(c.chain, LinksOf(c, theta)) * c.coupling;
}

}  // namespace

TEST_CASE("one-pass chain terms match the general model and finite differences, 1-4 links") {
  std::mt19937 rng(20250);
  const double h = 1e-6;
  for (int n = 1; n <= kMaxLinks; ++n)
    for (int d = 1; d <= n; ++d)
      for (int trial = 0; trial < 4; ++trial) {
        const RandomChain c = MakeRandomChain(n, d, rng);
        INFO("n = " << n << ", d = " << d << ", trial " << trial);
        const CoupledChainView view = ViewOf(c.chain, c.coupling, c.offset);
        const CoupledChainState s =
            EvaluateCoupledChain(view, c.chain.gravity, c.theta.data(), c.theta_dot.data(), true);
        const JointVector q = LinksOf(c, c.theta);
        const JointVector qd = c.coupling * c.theta_dot;

        // Mass: C^T M(q) C of the general (per-link Jacobian) model.
        const JointMatrix mass = GeneralReducedMass(c, c.theta);
        CHECK((s.mass.topLeftCorner(d, d) - mass).norm() <= 1e-12 * mass.norm());

        // Coriolis: C^T V(q, qd) qd with V from Christoffel symbols of the analytic dM/dq, and
        // Lagrange's equation on finite differences of the reduced mass matrix:
        // bias_k = sum_s,j dM_kj/dtheta_s thd_s thd_j - 1/2 thd^T dM/dtheta_k thd.
        const JointVector christoffel =
            c.coupling.transpose() * (CoriolisMatrix(c.chain, q, qd) * qd);
        std::array<JointMatrix, kMaxLinks> dM;
        for (int k = 0; k < d; ++k) {
          JointVector plus = c.theta, minus = c.theta;
          plus[k] += h;
          minus[k] -= h;
          dM[k] = (GeneralReducedMass(c, plus) - GeneralReducedMass(c, minus)) / (2 * h);
        }
        JointVector lagrange(d);
        for (int k = 0; k < d; ++k) {
          lagrange[k] = -0.5 * c.theta_dot.dot(dM[k] * c.theta_dot);
          for (int s2 = 0; s2 < d; ++s2)
            lagrange[k] += c.theta_dot[s2] * dM[s2].row(k).dot(c.theta_dot);
        }
        const double scale = christoffel.norm() + 1e-9;
        CHECK((s.coriolis.head(d) - christoffel).norm() <= 1e-10 * scale);
        CHECK((s.coriolis.head(d) - lagrange).norm() <= 1e-6 * scale);

        // Gravity: the gradient of the potential energy along theta.
        for (int k = 0; k < d; ++k) {
          JointVector plus = c.theta, minus = c.theta;
          plus[k] += h;
          minus[k] -= h;
          const double fd = (PotentialEnergy(c.chain, LinksOf(c, plus)) -
                             PotentialEnergy(c.chain, LinksOf(c, minus))) /
                            (2 * h);
          CHECK(s.gravity[k] == Approx(fd).epsilon(1e-6).margin(1e-12));
        }

        // Tip: position, d tip/dtheta, tip velocity and the velocity-product acceleration
        // d^2/dt^2 tip(theta + theta_dot t) at t = 0, by finite differences of FingertipPosition.
        const Eigen::Vector2d tip = FingertipPosition(c.chain, q);
        CHECK((s.tip - tip).norm() <= 1e-15);
        for (int k = 0; k < d; ++k) {
          JointVector plus = c.theta, minus = c.theta;
          plus[k] += h;
          minus[k] -= h;
          const Eigen::Vector2d fd = (FingertipPosition(c.chain, LinksOf(c, plus)) -
                                      FingertipPosition(c.chain, LinksOf(c, minus))) /
                                     (2 * h);
          CHECK((s.tip_jacobian.col(k) - fd).norm() <= 1e-8);
        }
        const double dt = 1e-4;
        const Eigen::Vector2d ahead =
            FingertipPosition(c.chain, LinksOf(c, c.theta + dt * c.theta_dot));
        const Eigen::Vector2d behind =
            FingertipPosition(c.chain, LinksOf(c, c.theta - dt * c.theta_dot));
        CHECK((s.tip_velocity - (ahead - behind) / (2 * dt)).norm() <= 1e-7);
        CHECK((s.tip_velocity_product - (ahead - 2 * tip + behind) / (dt * dt)).norm() <= 1e-5);

        // The kinematics-only evaluation gives the same tip, and the radius matches
        // CylindricalRadius of the general tip Jacobian.
        const CoupledChainState k =
            EvaluateCoupledChain(view, Eigen::Vector2d::Zero(), c.theta.data(), nullptr, false);
        CHECK(k.tip == s.tip);
        CHECK(k.tip_jacobian.leftCols(d) == s.tip_jacobian.leftCols(d));
        const Eigen::Vector2d center(0.01, 0.02);
        const TaskRadius fast = CylindricalRadius(k, center);
        const PlanarJacobian tip_jacobian = FingertipJacobian(c.chain, q) * c.coupling;
        const TaskRadius general = CylindricalRadius(tip, tip_jacobian, center);
        CHECK(fast.r == Approx(general.r).epsilon(1e-14));
        CHECK((fast.jacobian - general.jacobian).norm() <= 1e-13);
      }
}

TEST_CASE("one-pass thumb terms: tip and its derivatives match finite differences") {
  ThumbModel m;
  m.chain.lengths = Eigen::Vector3d(0.045, 0.035, 0.028);
  m.chain.masses = Eigen::Vector3d(0.030, 0.020, 0.012);
  m.coupling = Eigen::Vector3d(1.0, 0.9, 0.7);
  m.offset = Eigen::Vector3d(0.5, -0.1, 0.2);
  m.gravity = Eigen::Vector3d(1.0, -3.0, -9.0);
  m.abduction_inertia = 2e-6;
  const ThumbView view = ViewOf(m);
  const double h = 1e-6;
  for (const auto& [theta, theta_dot] :
       {std::pair{Eigen::Vector2d(0.3, 0.4), Eigen::Vector2d(2.0, -1.5)},
        std::pair{Eigen::Vector2d(1.1, -0.7), Eigen::Vector2d(-1.0, 3.0)}}) {
    INFO("theta = " << theta.transpose());
    const ThumbState s = EvaluateThumb(view, theta, theta_dot, true);
    CHECK((s.tip - ThumbTipPosition(m, theta)).norm() <= 1e-15);
    for (int k = 0; k < 2; ++k) {
      Eigen::Vector2d plus = theta, minus = theta;
      plus[k] += h;
      minus[k] -= h;
      const Eigen::Vector3d fd = (ThumbTipPosition(m, plus) - ThumbTipPosition(m, minus)) / (2 * h);
      CHECK((s.tip_jacobian.col(k) - fd).norm() <= 1e-8);
    }
    // The chain-plane tip (psi = 0) and its first two derivatives along theta_0.
    auto planar = [&](double theta0) {
      return ThumbTipPosition(m, Eigen::Vector2d(theta0, 0.0)).head<2>().eval();
    };
    const double dt = 1e-4;
    CHECK((s.planar_tip - planar(theta[0])).norm() <= 1e-15);
    CHECK((s.planar_tip_tangent - (planar(theta[0] + h) - planar(theta[0] - h)) / (2 * h)).norm() <=
          1e-8);
    CHECK((s.planar_tip_curvature -
           (planar(theta[0] + dt) - 2 * planar(theta[0]) + planar(theta[0] - dt)) / (dt * dt))
              .norm() <= 1e-5);
    CHECK(s.cos_psi == Approx(std::cos(theta[1])).epsilon(1e-15));
    CHECK(s.sin_psi == Approx(std::sin(theta[1])).epsilon(1e-15));
    // Kinematics only: the same tip, the dynamics left alone.
    ThumbState k;
    EvaluateThumb(view, theta, theta_dot, false, &k);
    CHECK(k.tip == s.tip);
    CHECK(k.dynamics.mass.isZero());
  }
}

TEST_CASE("the closed-form Cholesky solve matches Eigen's LLT and refuses indefinite matrices") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int n = 1; n <= kMaxTaskDofs; ++n)
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::MatrixXd A(n, n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) A(i, j) = unit(rng);
      const Eigen::MatrixXd M = A * A.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
      Eigen::VectorXd b(n);
      for (int i = 0; i < n; ++i) b[i] = unit(rng);
      const double scale = 0.5 + std::abs(unit(rng));
      const Eigen::VectorXd expected = (scale * M).llt().solve(b);
      Eigen::VectorXd x(n);
      REQUIRE(SolvePositiveDefinite(n, M.data(), n, scale, b.data(), x.data()));
      CHECK((x - expected).norm() <= 1e-12 * expected.norm());
      CHECK((scale * M * x - b).norm() <= 1e-12 * b.norm() * M.norm() * x.norm() + 1e-14);
      // An indefinite matrix (a negative eigenvalue) is refused, as LLT reports it.
      const Eigen::MatrixXd indefinite = M - 2.0 * M.norm() * Eigen::MatrixXd::Identity(n, n);
      CHECK_FALSE(SolvePositiveDefinite(n, indefinite.data(), n, 1.0, b.data(), x.data()));
      CHECK(indefinite.llt().info() != Eigen::Success);
    }
  // The leading dimension: a 2x2 system inside a 4x4 array.
  Eigen::Matrix4d big = Eigen::Matrix4d::Constant(99.0);
  big.topLeftCorner<2, 2>() << 4, 1, 1, 3;
  const double b[2] = {1, 2};
  double x[2];
  REQUIRE(SolvePositiveDefinite(2, big.data(), 4, 1.0, b, x));
  CHECK(x[0] == Approx(1.0 / 11.0));
  CHECK(x[1] == Approx(7.0 / 11.0));
}

TEST_CASE("the contact law's shortcuts for n = 1, 1.5, 2 agree with pow to rounding") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (double n : {1.0, 1.5, 2.0, 2.5}) {
    GraspedObjectParameters p = RubberBallParameters();
    p.exponent = n;
    for (int i = 0; i < 50; ++i) {
      const double delta = 0.004 * unit(rng), rate = 0.1 * (unit(rng) - 0.5);
      const double law = p.stiffness * p.reference_penetration *
                         std::pow(delta / p.reference_penetration, n) * (1 + p.damping * rate);
      CHECK(ContactForce(p, delta, rate) == Approx(law).epsilon(1e-15).margin(1e-300));
    }
  }
}

TEST_CASE("the finger's derivatives follow a gravity changed in the context") {
  // The block skips the trigonometry of gravity for the constructor's values; a changed angle
  // must still act. Unforced, frictionless, at rest: theta'' = -M^-1 C^T G with G from the
  // general model at the new gravity direction.
  BerulFingerParameters p = IndexFingerParameters();
  p.viscous = Vector();
  p.coulomb = Vector();
  p.stiction = Vector();
  p.theta0 = Eigen::Vector2d(0.3, 0.5);
  const BerulFinger finger(p);
  auto context = finger.CreateDefaultContext();
  context->FixInputPort(0, Vector::Zero(2));
  for (double angle : {p.gravity_angle, 0.4, -2.0}) {
    INFO("gravity angle " << angle);
    context->SetNumericParameter(finger.GetParameterIndex("gravity_angle"), angle);
    PlanarChain chain = finger.GetKinematicChain(*context);
    chain.gravity = GravityVector(p.gravity, angle);
    const JointVector q = finger.GetLinkAngles(*context);
    const JointVector expected =
        -JointVector(MassMatrix(chain, q).llt().solve(GravityTorque(chain, q)));
    Vector xdot(4);
    finger.CalcTimeDerivatives(*context, VectorView(xdot.data(), 4));
    CHECK(xdot[0] == 0.0);
    CHECK(xdot[1] == 0.0);
    CHECK((xdot.tail<2>() - expected).norm() <= 1e-12 * expected.norm());
  }
}
