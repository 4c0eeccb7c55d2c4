// The thumb model against kinetic and potential energy written out by hand from 3D point motion,
// finite differences (in the test only), and energy conservation in simulation.
#include "plants/berul/berul_thumb.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "framework/simulator.h"

using namespace handsim;

namespace {

berul::ThumbModel Model() {
  berul::ThumbModel m;
  m.chain.lengths = Eigen::Vector3d(0.045, 0.035, 0.028);
  m.chain.masses = Eigen::Vector3d(0.030, 0.020, 0.012);
  m.coupling = Eigen::Vector3d(1.0, 0.9, 0.7);
  m.offset = Eigen::Vector3d(0.5, 0.1, -0.05);
  m.gravity = Eigen::Vector3d(1.0, -3.0, -9.0);
  m.abduction_inertia = 2e-6;
  return m;
}

// Centre of link i and direction of link i in 3D, by plain trigonometry.
void ByHand(const berul::ThumbModel& m, const Eigen::Vector2d& theta, int i,
            Eigen::Vector3d* centre, Eigen::Vector3d* direction) {
  double phi = 0, x = 0, y = 0;
  for (int j = 0; j <= i; ++j) {
    phi += m.offset[j] + m.coupling[j] * theta[0];
    const double lever = j < i ? m.chain.lengths[j] : m.chain.lengths[i] / 2;
    x += lever * std::cos(phi);
    y += lever * std::sin(phi);
  }
  const double psi = theta[1];
  *centre = Eigen::Vector3d(x, y * std::cos(psi), y * std::sin(psi));
  *direction =
      Eigen::Vector3d(std::cos(phi), std::sin(phi) * std::cos(psi), std::sin(phi) * std::sin(psi));
}

// T = sum 1/2 m |P'|^2 + 1/2 I |u'|^2 (a thin rod's spin is |u'|), rates by central differences.
double KineticByHand(const berul::ThumbModel& m, const Eigen::Vector2d& theta,
                     const Eigen::Vector2d& theta_dot) {
  const double h = 1e-6;
  double T = 0.5 * m.abduction_inertia * theta_dot[1] * theta_dot[1];
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d pp, up, pm, um;
    ByHand(m, theta + h * theta_dot, i, &pp, &up);
    ByHand(m, theta - h * theta_dot, i, &pm, &um);
    const double I = m.chain.masses[i] * m.chain.lengths[i] * m.chain.lengths[i] / 12;
    T += 0.5 * m.chain.masses[i] * ((pp - pm) / (2 * h)).squaredNorm() +
         0.5 * I * ((up - um) / (2 * h)).squaredNorm();
  }
  return T;
}

double PotentialByHand(const berul::ThumbModel& m, const Eigen::Vector2d& theta) {
  double U = 0;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d p, u;
    ByHand(m, theta, i, &p, &u);
    U -= m.chain.masses[i] * m.gravity.dot(p);
  }
  return U;
}

}  // namespace

TEST_CASE("thumb kinetic energy matches 3D point and rod-spin energy computed by hand") {
  const berul::ThumbModel m = Model();
  for (const Eigen::Vector2d& theta : {Eigen::Vector2d(0.3, 0.2), Eigen::Vector2d(-0.4, 1.1)}) {
    for (const Eigen::Vector2d& rate :
         {Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1), Eigen::Vector2d(2.0, -1.5)}) {
      CHECK(berul::ThumbKineticEnergy(m, theta, rate) ==
            Approx(KineticByHand(m, theta, rate)).epsilon(1e-6));
    }
  }
}

TEST_CASE("thumb dM/dtheta, Coriolis (Christoffel) and gravity match finite differences") {
  const berul::ThumbModel m = Model();
  const Eigen::Vector2d theta(0.35, 0.6), rate(2.0, -1.3);
  const double h = 1e-6;
  auto mass = [&](const Eigen::Vector2d& th) {
    return berul::ComputeThumbDynamics(m, th, Eigen::Vector2d::Zero()).mass;
  };
  Eigen::Matrix2d dM[2];
  for (int s = 0; s < 2; ++s)
    dM[s] =
        (mass(theta + h * Eigen::Vector2d::Unit(s)) - mass(theta - h * Eigen::Vector2d::Unit(s))) /
        (2 * h);
  CHECK((berul::ThumbMassMatrixDerivative(m, theta) - dM[0]).norm() <= 1e-7 * dM[0].norm());
  CHECK(dM[1].norm() <= 1e-12);
  Eigen::Vector2d coriolis = Eigen::Vector2d::Zero();
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int s = 0; s < 2; ++s)
        coriolis[k] += 0.5 * (dM[s](k, j) + dM[j](k, s) - dM[k](j, s)) * rate[s] * rate[j];
  const berul::ThumbDynamics dyn = berul::ComputeThumbDynamics(m, theta, rate);
  CHECK((dyn.coriolis - coriolis).norm() <= 1e-6 * coriolis.norm());
  for (int s = 0; s < 2; ++s) {
    const Eigen::Vector2d e = h * Eigen::Vector2d::Unit(s);
    CHECK(dyn.gravity[s] ==
          Approx((PotentialByHand(m, theta + e) - PotentialByHand(m, theta - e)) / (2 * h))
              .margin(1e-9));
  }
}

TEST_CASE("thumb tip Jacobian and spherical dr/dtheta match finite differences") {
  const berul::ThumbModel m = Model();
  const Eigen::Vector2d theta(0.5, -0.7);
  const Eigen::Vector3d center(0.04, 0.03, 0.02);
  const berul::SpatialJacobian J = berul::ThumbTipJacobian(m, theta);
  const berul::TaskRadius tr = berul::SphericalRadius(berul::ThumbTipPosition(m, theta), J, center);
  const double h = 1e-6;
  for (int s = 0; s < 2; ++s) {
    const Eigen::Vector2d e = h * Eigen::Vector2d::Unit(s);
    const Eigen::Vector3d fd =
        (berul::ThumbTipPosition(m, theta + e) - berul::ThumbTipPosition(m, theta - e)) / (2 * h);
    CHECK((J.col(s) - fd).norm() <= 1e-9);
    const double fd_r = ((berul::ThumbTipPosition(m, theta + e) - center).norm() -
                         (berul::ThumbTipPosition(m, theta - e) - center).norm()) /
                        (2 * h);
    CHECK(tr.jacobian[s] == Approx(fd_r).margin(1e-9));
  }
}

TEST_CASE("the thumb block's r is the 3D tip distance and it conserves energy unforced") {
  BerulThumbParameters p = ThumbParameters();
  p.viscous.setZero();
  p.coulomb.setZero();
  p.stiction.setZero();
  p.theta0 = Eigen::Vector2d(0.4, 0.3);
  p.theta_dot0 = Eigen::Vector2d(3.0, -4.0);
  const BerulThumb thumb(p);
  auto context = thumb.CreateDefaultContext();
  // Tip by hand: the last link's far end.
  Eigen::Vector3d centre, direction;
  const berul::ThumbModel m = thumb.GetModel(*context);
  ByHand(m, p.theta0, 2, &centre, &direction);
  const Eigen::Vector3d tip = centre + 0.5 * 0.028 * direction;
  CHECK(thumb.get_output_port("r").Eval(*context)[0] == Approx((tip - p.object_center).norm()));
  CHECK((Eigen::Vector3d(thumb.get_output_port("fingertip").Eval(*context)) - tip).norm() <= 1e-12);

  context->FixInputPort(0, Vector::Zero(2));
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator sim(thumb, std::move(context), config);
  auto energy = [&]() {
    const ConstVectorView x = sim.get_context().get_continuous_state();
    const Eigen::Vector2d th = x.head<2>(), rate = x.tail<2>();
    return KineticByHand(m, th, rate) + PotentialByHand(m, th);
  };
  const double e0 = energy();
  for (double t = 0.25; t <= 2.0; t += 0.25) {
    sim.AdvanceTo(t);
    CHECK(energy() == Approx(e0).epsilon(1e-6));
  }
  CHECK(std::abs(sim.get_context().get_continuous_state()[1] - 0.3) > 0.1);  // it really moved
}

TEST_CASE("the thumb's r_dot is dr/dt and a contact force along r does the work f * (r - r0)") {
  BerulThumbParameters p = ThumbParameters();
  p.viscous.setZero();
  p.coulomb.setZero();
  p.stiction.setZero();
  p.theta0 = Eigen::Vector2d(0.4, 0.3);
  p.theta_dot0 = Eigen::Vector2d(1.0, -2.0);
  p.contact_force_input = true;
  const BerulThumb thumb(p);
  const double h = 1e-6;
  auto r_at = [&](double sign) {
    BerulThumbParameters shifted = p;
    shifted.theta0 = p.theta0 + sign * h * p.theta_dot0;
    const BerulThumb t(shifted);
    return t.get_output_port("r").Eval(*t.CreateDefaultContext())[0];
  };
  auto context = thumb.CreateDefaultContext();
  const double fd = (r_at(+1) - r_at(-1)) / (2 * h);
  CHECK(thumb.get_output_port("r_dot").Eval(*context)[0] == Approx(fd).epsilon(1e-7));
  CHECK(std::abs(fd) > 1e-3);

  const double f = 0.2;  // [N]
  context->FixInputPort(0, Vector::Zero(2));
  context->FixInputPort(1, Vector::Constant(1, f));
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator sim(thumb, std::move(context), config);
  const berul::ThumbModel m = thumb.GetModel(sim.get_context());
  auto energy = [&]() {
    const ConstVectorView x = sim.get_context().get_continuous_state();
    const Eigen::Vector2d th = x.head<2>(), rate = x.tail<2>();
    return KineticByHand(m, th, rate) + PotentialByHand(m, th);
  };
  const auto& r_port = thumb.get_output_port("r");
  const double balance0 = energy() - f * r_port.Eval(sim.get_context())[0];
  for (double t = 0.05; t <= 0.5; t += 0.05) {
    sim.AdvanceTo(t);
    CHECK(energy() - f * r_port.Eval(sim.get_context())[0] == Approx(balance0).epsilon(1e-6));
  }
}
