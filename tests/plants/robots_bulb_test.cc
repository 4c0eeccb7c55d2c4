// Paper 002's bulb in its socket (BulbInSocket) against closed forms: spun and let go it stops
// where the run torque has taken its kinetic energy (work-energy); under a steady torque below
// the resistance it creeps at omega_s atanh(tau / tau_r), before and past the break point; pushed
// past the seat it rests where the stop spring holds the torque; its velocity output is the
// derivative of its pose output (finite differences).
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>

#include "framework/simulator.h"
#include "plants/robots/bulb_in_socket.h"

using namespace handsim;

namespace {

struct Bulb {
  BulbInSocketOptions options;
  std::unique_ptr<BulbInSocket> bulb;
  std::unique_ptr<Context> context;
  explicit Bulb(double axial_torque, double theta = 0, double omega = 0) {
    options.axis = Eigen::Vector3d(0, 0.6, 0.8);
    options.centre = Eigen::Vector3d(0.1, 0.2, 0.3);
    bulb = std::make_unique<BulbInSocket>(options);
    context = bulb->CreateDefaultContext();
    Vector wrench = Vector::Zero(6);
    wrench.tail<3>() = axial_torque * options.axis;
    // The socket carries forces and the moments about other axes: (0.56, 0, 0) is
    // perpendicular to the axis (0, 0.6, 0.8).
    wrench.head<3>() = Eigen::Vector3d(1, -2, 3);
    wrench[3] += 0.56;
    context->FixInputPort(0, wrench);
    context->FixInputPort(1, Vector::Zero(6));
    context->get_mutable_continuous_state()[0] = theta;
    context->get_mutable_continuous_state()[1] = omega;
  }
  double Run(double t, double* omega = nullptr) {
    SimulatorConfig config;  // cvode-bdf: the regularised Coulomb torque is stiff near rest
    config.rtol = 1e-9;
    config.atol = 1e-12;
    Simulator sim(*bulb, std::move(context), config);
    sim.AdvanceTo(t);
    if (omega) *omega = sim.get_context().get_continuous_state()[1];
    return sim.get_context().get_continuous_state()[0];
  }
};

}  // namespace

TEST_CASE("a spun bulb stops where the run torque has taken its kinetic energy") {
  Bulb b(0, 0, 20.0);
  const double theta = b.Run(0.5);
  // I w0^2 / 2 = tau_run theta: 1.8e-5 * 400 / 2 / 5e-3 = 0.72 rad (the tanh region near rest
  // adds about I omega_s^2 / tau_run, negligible).
  CHECK(theta == Approx(1.8e-5 * 400 / 2 / 5e-3).epsilon(1e-3));
}

TEST_CASE("under a torque below the resistance the bulb creeps at omega_s atanh(tau / tau_r)") {
  const double omega_s = 0.01;
  SECTION("while the thread runs (phi < 0.8): tau_r = tau_run") {
    Bulb b(0.5 * 5e-3, 1.0);
    double omega = 0;
    b.Run(0.05, &omega);
    CHECK(omega == Approx(omega_s * std::atanh(0.5)).epsilon(1e-6));
  }
  SECTION("past the break point: tau_r rises as ((phi - 0.8) / 0.2)^2 towards the seat") {
    const double theta_max = 4 * M_PI;
    Bulb b(0.01, 0.9 * theta_max);
    double omega = 0;
    const double theta = b.Run(0.05, &omega);
    const double s = (theta / theta_max - 0.8) / 0.2;
    const double tau_r = 5e-3 + (0.06 - 5e-3) * s * s;  // 0.0188 N*m near phi = 0.9
    CHECK(tau_r > 3 * 5e-3);
    CHECK(omega == Approx(omega_s * std::atanh(0.01 / tau_r)).epsilon(1e-5));
  }
}

TEST_CASE("pushed past its seat the bulb rests where the stop spring holds the torque") {
  const double theta_max = 4 * M_PI;
  Bulb b(0.2, theta_max - 0.05);
  double omega = 1;
  const double theta = b.Run(2.0, &omega);
  CHECK(std::abs(omega) < 1e-6);
  CHECK(theta == Approx(theta_max + 0.2 / 50).epsilon(1e-7));  // at rest the Coulomb term is 0
}

TEST_CASE("the bulb's velocity output is the derivative of its pose output") {
  Bulb b(0, 2.0, 3.0);
  const ConstVectorView pose = b.bulb->get_output_port("pose").Eval(*b.context);
  const Vector p0 = pose;
  const Vector v = b.bulb->get_output_port("velocity").Eval(*b.context);
  const double h = 1e-6;
  b.context->get_mutable_continuous_state()[0] += 3.0 * h;
  const Vector p1 = b.bulb->get_output_port("pose").Eval(*b.context);
  for (int i = 0; i < 3; ++i) CHECK((p1[i] - p0[i]) / h == Approx(v[i]).margin(1e-9));
  // The rotation's rate: q1 q0^-1 turns by |w| h about w / |w|.
  const Eigen::Quaterniond q0(p0[3], p0[4], p0[5], p0[6]), q1(p1[3], p1[4], p1[5], p1[6]);
  const Eigen::AngleAxisd turn(q1 * q0.inverse());
  const Eigen::Vector3d w = turn.angle() / h * turn.axis();
  CHECK((w - v.tail<3>()).norm() < 1e-6);
  // The thread: 3.6 mm per turn, into the socket.
  CHECK(v.head<3>().norm() == Approx(3.0 * 3.6e-3 / (2 * M_PI)));
  CHECK(v.head<3>().dot(b.options.axis) < 0);
}
