// Paper 002's object-level impedance (blocks/control ObjectImpedanceController), used with the
// URDF hands, against statics and hand computations: the virtual frame of eq 7-8 for three
// given points; the fingertip forces add up to K times the VF's offset, their moments to K_rot
// 2 sin(angle / 2) about the rotation's axis (the quaternion error), also past 90 degrees, to
// -D_rot w for a rigid spin; each stable-grasp spring pulls its fingertip towards the VF's origin
// with K_g (|dp| - L) (eq 5).
#include <catch2/catch.hpp>
#include <cmath>

#include "blocks/control/object_impedance_controller.h"

using namespace handsim;

namespace {

// Nine joints, three per fingertip: finger i's Jacobian maps its joints' rates to its tip's
// linear velocity one to one, so that the torques of finger i are its fingertip force.
struct Rig {
  explicit Rig(ImpedanceAxes axes = ImpedanceAxes::kBase) : controller(9, axes) {}
  ObjectImpedanceController controller;
  std::unique_ptr<Context> context = controller.CreateDefaultContext();
  Eigen::Vector3d p[3], v[3];
  Vector x_r = Vector::Zero(12), xd_r = Vector::Zero(6), K = Vector::Zero(6), D = Vector::Zero(6),
         Kg = Vector::Zero(3), L = Vector::Zero(3);

  std::array<Eigen::Vector3d, 3> Forces() {
    for (int i = 0; i < 3; ++i) {
      Vector frame = Vector::Zero(18 + 54);
      frame.head<3>() = p[i];
      frame.segment<3>(12) = v[i];
      for (int k = 0; k < 3; ++k) frame[18 + 6 * (3 * i + k) + k] = 1;
      context->FixInputPort(2 * i, frame);
      context->FixInputPort(2 * i + 1, Vector(p[i]));
    }
    context->FixInputPort(6, x_r);
    context->FixInputPort(7, xd_r);
    context->FixInputPort(8, K);
    context->FixInputPort(9, D);
    context->FixInputPort(10, Kg);
    context->FixInputPort(11, L);
    context->FixInputPort(12, Vector::Zero(9));
    const Vector tau = controller.get_output_port("torque").Eval(*context);
    return {tau.segment<3>(0), tau.segment<3>(3), tau.segment<3>(6)};
  }
  void HoldAtVirtualFrame() {
    const auto vf = ObjectImpedanceController::ComputeVirtualFrame(p[0], p[1], p[2]);
    x_r.head<3>() = vf.origin;
    for (int c = 0; c < 3; ++c) x_r.segment<3>(3 + 3 * c) = vf.rotation.col(c);
  }
};

}  // namespace

TEST_CASE("the virtual frame of three contact points follows eq 7-8") {
  const auto vf = ObjectImpedanceController::ComputeVirtualFrame(
      Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(2, 0, 0));
  CHECK((vf.origin - Eigen::Vector3d(2.0 / 3, 1.0 / 3, 0)).norm() < 1e-15);
  // r_x along p3 - p1; r_z along (p2 - p1) x r_x = y x x = -z; r_y = r_z x r_x = -y.
  Eigen::Matrix3d expected;
  expected << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  CHECK((vf.rotation - expected).norm() < 1e-15);
}

TEST_CASE("the object impedance's fingertip forces realise K and D on the virtual frame") {
  Rig rig;
  rig.p[0] = Eigen::Vector3d(0.03, 0.01, 0.1);
  rig.p[1] = Eigen::Vector3d(-0.02, 0.03, 0.11);
  rig.p[2] = Eigen::Vector3d(-0.01, -0.03, 0.09);
  for (auto& vi : rig.v) vi.setZero();
  const auto vf = ObjectImpedanceController::ComputeVirtualFrame(rig.p[0], rig.p[1], rig.p[2]);
  auto total = [&](const std::array<Eigen::Vector3d, 3>& f) {
    Eigen::Vector3d F = Eigen::Vector3d::Zero(), M = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i) {
      F += f[i];
      M += (rig.p[i] - vf.origin).cross(f[i]);
    }
    return std::make_pair(F, M);
  };
  SECTION("an offset reference: the forces add up to K times the offset, with no moment") {
    rig.HoldAtVirtualFrame();
    const Eigen::Vector3d d(0.01, -0.02, 0.03);
    rig.x_r.head<3>() += d;
    rig.K << 100, 200, 300, 4, 5, 6;
    const auto [F, M] = total(rig.Forces());
    CHECK((F - Eigen::Vector3d(1.0, -4.0, 9.0)).norm() < 1e-12);
    CHECK(M.norm() < 1e-12);
  }
  SECTION("a turned reference: the moments add up to K_rot 2 sin(angle / 2) about its axis") {
    // The quaternion error of R_r R^T: 2 sin(angle / 2) * axis, growing up to 180 degrees.
    rig.HoldAtVirtualFrame();
    const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, 2).normalized();
    for (const double angle : {0.2, 2.5}) {
      INFO("angle " << angle << " rad");
      const Eigen::Matrix3d Rr = Eigen::AngleAxisd(angle, axis).toRotationMatrix() * vf.rotation;
      for (int c = 0; c < 3; ++c) rig.x_r.segment<3>(3 + 3 * c) = Rr.col(c);
      rig.K << 0, 0, 0, 5, 5, 5;
      const auto [F, M] = total(rig.Forces());
      CHECK(F.norm() < 1e-12);
      CHECK((M - 5 * 2 * std::sin(angle / 2) * axis).norm() < 1e-12);
    }
  }
  SECTION("a rigid spin of the points: the moments add up to -D_rot w") {
    rig.HoldAtVirtualFrame();
    const Eigen::Vector3d w(0.3, -0.2, 1.0);
    for (int i = 0; i < 3; ++i) rig.v[i] = w.cross(rig.p[i] - vf.origin);
    rig.D << 1, 1, 1, 2, 2, 2;
    const auto [F, M] = total(rig.Forces());
    CHECK(F.norm() < 1e-12);
    CHECK((M + 2 * w).norm() < 1e-12);
  }
  SECTION("the stable-grasp springs pull each tip towards the origin by K_g (|dp| - L)") {
    rig.HoldAtVirtualFrame();
    rig.Kg << 10, 20, 30;
    for (int i = 0; i < 3; ++i) rig.L[i] = (vf.origin - rig.p[i]).norm() - 0.005;
    const auto f = rig.Forces();
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d dp = vf.origin - rig.p[i];
      CHECK((f[i] - rig.Kg[i] * 0.005 * dp.normalized()).norm() < 1e-12);
    }
  }
}

TEST_CASE("in the virtual frame's axes, the object impedance's K and D act along r_x, r_y, r_z") {
  // Algorithm 1 (paper 002) sets only k_ry: a turn of the reference about the VF's r_y is
  // resisted by k_ry 2 sin(angle / 2) about r_y; a turn about r_x or r_z, or an offset, by
  // nothing; a spin about r_y by -d_ry w.
  Rig rig{ImpedanceAxes::kVirtualFrame};
  rig.p[0] = Eigen::Vector3d(0.03, 0.01, 0.1);
  rig.p[1] = Eigen::Vector3d(-0.02, 0.03, 0.11);
  rig.p[2] = Eigen::Vector3d(-0.01, -0.03, 0.09);
  for (auto& vi : rig.v) vi.setZero();
  const auto vf = ObjectImpedanceController::ComputeVirtualFrame(rig.p[0], rig.p[1], rig.p[2]);
  auto moment = [&]() {
    const auto f = rig.Forces();
    Eigen::Vector3d F = Eigen::Vector3d::Zero(), M = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i) {
      F += f[i];
      M += (rig.p[i] - vf.origin).cross(f[i]);
    }
    CHECK(F.norm() < 1e-12);
    return M;
  };
  rig.K << 0, 0, 0, 0, 0.06, 0;
  rig.D << 0, 0, 0, 0, 0.003, 0;
  const double angle = 60 * M_PI / 180;
  auto turn_reference = [&](const Eigen::Vector3d& axis) {
    const Eigen::Matrix3d Rr = Eigen::AngleAxisd(angle, axis).toRotationMatrix() * vf.rotation;
    rig.x_r.head<3>() = vf.origin + Eigen::Vector3d(0.01, 0.02, -0.01);  // no k_t: no force
    for (int c = 0; c < 3; ++c) rig.x_r.segment<3>(3 + 3 * c) = Rr.col(c);
  };
  turn_reference(vf.rotation.col(1));
  CHECK((moment() - 0.06 * 2 * std::sin(angle / 2) * vf.rotation.col(1)).norm() < 1e-12);
  turn_reference(vf.rotation.col(0));
  CHECK(moment().norm() < 1e-12);
  turn_reference(vf.rotation.col(2));
  CHECK(moment().norm() < 1e-12);
  // A spin about r_x + 2 r_y: only its r_y part is damped.
  rig.HoldAtVirtualFrame();
  const Eigen::Vector3d w = 0.5 * vf.rotation.col(0) + 2.0 * vf.rotation.col(1);
  for (int i = 0; i < 3; ++i) rig.v[i] = w.cross(rig.p[i] - vf.origin);
  CHECK((moment() + 0.003 * 2.0 * vf.rotation.col(1)).norm() < 1e-12);
}
