// Paper 003's finger controllers at block level, on small analytic models written here: the ISMC
// task controller (eq 3-8) against hand computations and against the task acceleration it
// produces on a two-link arm, s(0) = 0, a sampled point mass that follows the closed-form
// reference model; the posture controller (eq 10-13) and its projections' identities; ports,
// parameters and refused settings.
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <random>

#include "blocks/compliance/ismc_task_controller.h"
#include "blocks/compliance/posture_controller.h"
#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"
#include "point_mass_models.h"

using namespace handsim;

namespace {

using handsim_test::PointMassModel;

// A point mass in the plane, q = (x, y), task r = x: J = (1, 0), M = m I, no gravity.
class PlanarPointModel final : public TaskSpaceModel {
 public:
  explicit PlanarPointModel(double m) : m_(m) {}
  int num_dofs() const override { return 2; }
  void Compute(const DofVector& q, const DofVector&, TaskSpaceTerms* t) const override {
    t->mass = m_ * DofMatrix::Identity(2, 2);
    t->coriolis = DofVector::Zero(2);
    t->gravity = DofVector::Zero(2);
    t->r = q[0];
    t->jacobian = Eigen::Vector2d(1, 0);
    t->jacobian_dot_qd = 0;
  }

 private:
  double m_;
};

// The textbook two-link planar arm with point masses m1, m2 at the link ends, gravity g along -y;
// task r = distance of the tip from `center`.
class TwoLinkArmModel final : public TaskSpaceModel {
 public:
  double m1 = 0.03, m2 = 0.02, l1 = 0.05, l2 = 0.03, g = 9.81;
  Eigen::Vector2d center{0.04, 0.05};

  int num_dofs() const override { return 2; }
  Eigen::Vector2d Tip(const DofVector& q) const {
    return {l1 * std::cos(q[0]) + l2 * std::cos(q[0] + q[1]),
            l1 * std::sin(q[0]) + l2 * std::sin(q[0] + q[1])};
  }
  Eigen::Matrix2d TipJacobian(const DofVector& q) const {
    const double s1 = std::sin(q[0]), c1 = std::cos(q[0]);
    const double s12 = std::sin(q[0] + q[1]), c12 = std::cos(q[0] + q[1]);
    Eigen::Matrix2d J;
    J << -l1 * s1 - l2 * s12, -l2 * s12, l1 * c1 + l2 * c12, l2 * c12;
    return J;
  }
  void Compute(const DofVector& q, const DofVector& qd, TaskSpaceTerms* t) const override {
    const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    const double c1 = std::cos(q[0]), c12 = std::cos(q[0] + q[1]), s1 = std::sin(q[0]),
                 s12 = std::sin(q[0] + q[1]);
    Eigen::Matrix2d M;
    M << (m1 + m2) * l1 * l1 + m2 * l2 * l2 + 2 * m2 * l1 * l2 * c2,
        m2 * l2 * l2 + m2 * l1 * l2 * c2, m2 * l2 * l2 + m2 * l1 * l2 * c2, m2 * l2 * l2;
    t->mass = M;
    const double h = m2 * l1 * l2 * s2;
    t->coriolis = Eigen::Vector2d(-h * (2 * qd[0] * qd[1] + qd[1] * qd[1]), h * qd[0] * qd[0]);
    t->gravity = Eigen::Vector2d((m1 + m2) * g * l1 * c1 + m2 * g * l2 * c12, m2 * g * l2 * c12);
    const Eigen::Vector2d e = Tip(q) - center;
    t->r = e.norm();
    const Eigen::Vector2d u = e / t->r;
    const Eigen::Matrix2d Jp = TipJacobian(q);
    t->jacobian = Jp.transpose() * u;
    // p'' = Jp q'' + a; r'' = u.p'' + (|p'|^2 - (u.p')^2) / r.
    const double w1 = qd[0], w12 = qd[0] + qd[1];
    const Eigen::Vector2d a(-l1 * c1 * w1 * w1 - l2 * c12 * w12 * w12,
                            -l1 * s1 * w1 * w1 - l2 * s12 * w12 * w12);
    const Eigen::Vector2d pd = Jp * Eigen::Vector2d(qd[0], qd[1]);
    t->jacobian_dot_qd = u.dot(a) + (pd.squaredNorm() - std::pow(u.dot(pd), 2)) / t->r;
  }
  // The true joint acceleration under `tau`.
  Eigen::Vector2d Acceleration(const DofVector& q, const DofVector& qd,
                               const Eigen::Vector2d& tau) const {
    TaskSpaceTerms t;
    Compute(q, qd, &t);
    return Eigen::Matrix2d(t.mass).ldlt().solve(tau - Eigen::Vector2d(t.coriolis) -
                                                Eigen::Vector2d(t.gravity));
  }
};

// A model with too many dofs, to be refused.
class FiveDofModel final : public TaskSpaceModel {
 public:
  int num_dofs() const override { return 5; }
  void Compute(const DofVector&, const DofVector&, TaskSpaceTerms*) const override {}
};

// Runs `system` (a lone controller block, inputs fixed by `fix`) over `samples` samples and
// returns the context, with the outputs of the last sample held.
template <class Fix>
std::unique_ptr<Simulator> RunSamples(const LeafSystem& system, int samples, double period,
                                      Fix fix) {
  auto context = system.CreateDefaultContext();
  fix(context.get());
  auto sim = std::make_unique<Simulator>(system, std::move(context));
  // The update at t = (samples - 1) T runs at the start of the advance past it.
  sim->AdvanceTo((samples - 0.5) * period);
  return sim;
}

double Out(const System& system, const Simulator& sim, const char* port, int i = 0) {
  return system.get_output_port(port).Eval(sim.get_context())[i];
}

// The inputs of the hand-computed example with a moving demand and a G_f input: q 0.2 rad,
// qd 0.3 rad/s, r_d 0.18 m, r_d_dot 0.05 m/s, r_d_ddot 2 m/s^2, f_s 0.2 N, G_f 2 m/(N*s^2).
void FixMovingDemandInputs(const IsmcTaskController& ismc, Context* c) {
  c->FixInputPort(ismc.get_input_port("q").index(), Vector::Constant(1, 0.2));
  c->FixInputPort(ismc.get_input_port("qd").index(), Vector::Constant(1, 0.3));
  c->FixInputPort(ismc.get_input_port("r_d").index(), Vector::Constant(1, 0.18));
  c->FixInputPort(ismc.get_input_port("r_d_dot").index(), Vector::Constant(1, 0.05));
  c->FixInputPort(ismc.get_input_port("r_d_ddot").index(), Vector::Constant(1, 2.0));
  c->FixInputPort(ismc.get_input_port("f_s").index(), Vector::Constant(1, 0.2));
  c->FixInputPort(ismc.get_input_port("G_f").index(), Vector::Constant(1, 2.0));
}

}  // namespace

TEST_CASE("ISMC: the torque of the first two samples on a point mass matches hand computation") {
  const double m = 0.05, g = 9.81, a = 0.5, T = 1e-3;
  IsmcSettings s;
  s.gains = {8, 18, 0.5};
  s.Gamma_0 = 1.0;
  s.delta = 0.01;
  const IsmcTaskController ismc(std::make_shared<PointMassModel>(m, g, 0.1, a), s);
  // q = 0.2, qd = 0.3: r = 0.2, r_dot = 0.15; r_d = 0.18: e = 0.02, e_dot = 0.15; f_s = 0.2 N.
  auto fix = [](Context* c) {
    c->FixInputPort(0, Vector::Constant(1, 0.2));
    c->FixInputPort(1, Vector::Constant(1, 0.3));
    c->FixInputPort(2, Vector::Constant(1, 0.18));
    c->FixInputPort(3, Vector::Constant(1, 0.2));
  };
  // f* = -8 * 0.15 - 18 * 0.02 = -1.56; M_bar = m / a^2 = 0.2; G_bar = m g / a = 0.981;
  // F_0 = 0.2 * -1.56 + 0.981 = 0.669; torque = a F_0 = 0.3345 (= (m / a) f* + m g).
  auto sim = RunSamples(ismc, 1, T, fix);
  CHECK(Out(ismc, *sim, "s") == 0.0);
  CHECK(Out(ismc, *sim, "F_0") == Approx(0.669).epsilon(1e-12));
  CHECK(Out(ismc, *sim, "F_1") == 0.0);
  CHECK(Out(ismc, *sim, "torque") == Approx(0.3345).epsilon(1e-12));
  CHECK(Out(ismc, *sim, "r") == Approx(0.2).epsilon(1e-14));
  CHECK(Out(ismc, *sim, "r_dot") == Approx(0.15).epsilon(1e-14));
  // Second sample: s = T (K_i e - G_f f_s) = 1e-3 (0.36 - 0.1) = 2.6e-4;
  // F_1 = -2.6e-4 / (2.6e-4 + 0.01) = -0.0253411...
  sim->AdvanceTo(1.5 * T);
  const double s1 = 2.6e-4, f1 = -s1 / (s1 + 0.01);
  CHECK(Out(ismc, *sim, "s") == Approx(s1).epsilon(1e-9));
  CHECK(Out(ismc, *sim, "F_1") == Approx(f1).epsilon(1e-9));
  CHECK(Out(ismc, *sim, "torque") == Approx(a * (0.669 + f1)).epsilon(1e-9));
  // The integrals keep growing while the inputs are held: s at sample k is k s1.
  sim->AdvanceTo(4.5 * T);
  CHECK(Out(ismc, *sim, "s") == Approx(4 * s1).epsilon(1e-9));
}

TEST_CASE("ISMC: the demand's derivatives and a G_f input enter as eq 5 and 8 say") {
  const double m = 0.05, g = 9.81, a = 0.5, T = 1e-3;
  IsmcSettings s;
  s.gains = {8, 18, 123.0};  // the parameter G_f is not used with G_f_input
  s.demand_derivative_inputs = true;
  s.G_f_input = true;
  const IsmcTaskController ismc(std::make_shared<PointMassModel>(m, g, 0.1, a), s);
  REQUIRE(ismc.num_input_ports() == 7);
  auto fix = [&](Context* c) { FixMovingDemandInputs(ismc, c); };
  // e_dot = 0.15 - 0.05 = 0.1; f* = 2 - 8 * 0.1 - 18 * 0.02 = 0.84; F_0 = 0.2 * 0.84 + 0.981.
  auto sim = RunSamples(ismc, 1, T, fix);
  CHECK(Out(ismc, *sim, "F_0") == Approx(0.2 * 0.84 + 0.981).epsilon(1e-12));
  CHECK(Out(ismc, *sim, "torque") == Approx(a * (0.2 * 0.84 + 0.981)).epsilon(1e-12));
  // s at the second sample: T (K_i e - G_f f_s) = 1e-3 (0.36 - 2 * 0.2).
  sim->AdvanceTo(1.5 * T);
  CHECK(Out(ismc, *sim, "s") == Approx(1e-3 * (0.36 - 0.4)).epsilon(1e-9));
}

TEST_CASE("ISMC: with gains_input K_s and K_i come from inputs and are not parameters") {
  const double m = 0.05, g = 9.81, a = 0.5, T = 1e-3;
  IsmcSettings s;
  s.gains = {1, 2, 123.0};  // K_s, K_i from the inputs (8, 18), G_f from its input (2)
  s.demand_derivative_inputs = true;
  s.G_f_input = true;
  s.gains_input = true;
  const IsmcTaskController ismc(std::make_shared<PointMassModel>(m, g, 0.1, a), s);
  CHECK(ismc.has_gains_input());
  CHECK(ismc.num_parameters() == 3);  // Gamma_0, delta, mass_estimate_scale
  CHECK_THROWS_AS(ismc.GetParameterIndex("K_s"), DiagramError);
  CHECK_THROWS_AS(ismc.GetParameterIndex("K_i"), DiagramError);
  auto fix = [&](Context* c) {
    FixMovingDemandInputs(ismc, c);
    c->FixInputPort(ismc.get_input_port("K_s").index(), Vector::Constant(1, 8.0));
    c->FixInputPort(ismc.get_input_port("K_i").index(), Vector::Constant(1, 18.0));
  };
  // As with the parameters 8 and 18 above: f* = 2 - 8 * 0.1 - 18 * 0.02 = 0.84.
  auto sim = RunSamples(ismc, 1, T, fix);
  CHECK(Out(ismc, *sim, "F_0") == Approx(0.2 * 0.84 + 0.981).epsilon(1e-12));
  sim->AdvanceTo(1.5 * T);
  CHECK(Out(ismc, *sim, "s") == Approx(1e-3 * (0.36 - 0.4)).epsilon(1e-9));

  // A gain input that is not > 0 is refused at the sample, naming the block.
  auto context = ismc.CreateDefaultContext();
  fix(context.get());
  context->FixInputPort(ismc.get_input_port("K_i").index(), Vector::Constant(1, 0.0));
  Simulator bad(ismc, std::move(context));
  CHECK_THROWS_WITH(bad.AdvanceTo(0.5 * T), Catch::Contains("K_s and K_i must be > 0"));
}

TEST_CASE("ISMC: s is exactly 0 at the first sample whatever the initial error") {
  const auto arm = std::make_shared<TwoLinkArmModel>();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 5; ++trial) {
    const IsmcTaskController ismc(arm);
    auto sim = RunSamples(ismc, 1, 1e-3, [&](Context* c) {
      c->FixInputPort(0, Eigen::Vector2d(0.6 + 0.3 * u(rng), 0.9 + 0.3 * u(rng)));
      c->FixInputPort(1, Eigen::Vector2d(2 * u(rng), 2 * u(rng)));
      c->FixInputPort(2, Vector::Constant(1, 0.03 + 0.02 * u(rng)));
      c->FixInputPort(3, Vector::Constant(1, 0.1 * (1 + u(rng))));
    });
    CHECK(Out(ismc, *sim, "s") == 0.0);
    CHECK(Out(ismc, *sim, "F_1") == 0.0);
    CHECK(Out(ismc, *sim, "r_dot") != 0.0);
  }
}

TEST_CASE("ISMC: on a two-link arm the first sample's torque gives the task acceleration f*") {
  // At s = 0, F_1 = 0 and an exact model makes r'' = J^T q'' + Jdot qd equal to
  // f* = r_d_ddot - K_s e_dot - K_i e: the operational-space decoupling of eq 3-6, checked on the
  // arm's own dynamics. A uniformly scaled estimate scales the whole torque.
  TwoLinkArmModel truth;
  const auto arm = std::make_shared<TwoLinkArmModel>();
  const Eigen::Vector2d q(0.7, 1.1), qd(-1.5, 2.5);
  const double r_d = 0.02, r_d_dot = -0.1, r_d_ddot = 3.0, K_s = 8, K_i = 18;
  TaskSpaceTerms t;
  truth.Compute(q, qd, &t);
  const double e = t.r - r_d, e_dot = t.jacobian.dot(qd) - r_d_dot;
  const double f_star = r_d_ddot - K_s * e_dot - K_i * e;
  Eigen::Vector2d tau_exact = Eigen::Vector2d::Zero();
  for (double scale : {1.0, 0.6}) {
    IsmcSettings s;
    s.demand_derivative_inputs = true;
    s.mass_estimate_scale = scale;
    const IsmcTaskController ismc(arm, s);
    auto sim = RunSamples(ismc, 1, 1e-3, [&](Context* c) {
      c->FixInputPort(0, Vector(q));
      c->FixInputPort(1, Vector(qd));
      c->FixInputPort(2, Vector::Constant(1, r_d));
      c->FixInputPort(3, Vector::Constant(1, r_d_dot));
      c->FixInputPort(4, Vector::Constant(1, r_d_ddot));
      c->FixInputPort(5, Vector::Constant(1, 0.5));
    });
    const Eigen::Vector2d tau = ismc.get_output_port("torque").Eval(sim->get_context());
    if (scale == 1.0) {
      tau_exact = tau;
      const Eigen::Vector2d qdd = truth.Acceleration(q, qd, tau);
      const double r_ddot = t.jacobian.dot(qdd) + t.jacobian_dot_qd;
      CHECK(r_ddot == Approx(f_star).epsilon(1e-10));
      CHECK(std::abs(f_star) > 1.0);  // not a trivial case
    } else {
      CHECK((tau - scale * tau_exact).norm() < 1e-12 * tau_exact.norm());
    }
  }
}

TEST_CASE("ISMC: a sampled point mass follows the closed-form reference model") {
  // Point mass m q'' = u - m g with r = q; exact model, f_s = 0, r_d constant: s stays 0 up to
  // the sampling error and r - r_d = e0 exp(-4t) (cos(sqrt2 t) + 2 sqrt2 sin(sqrt2 t)) for
  // K_s = 8, K_i = 18 (roots -4 +- i sqrt 2). The zero-order hold delays the force by T/2 on
  // average: the error stays below one sample of the motion, T max|e'|, with
  // e' = -K_i e0 exp(-4t) sin(sqrt2 t) / sqrt2.
  class PointMass final : public LeafSystem {
   public:
    PointMass(double m, double g, double q0) : m_(m), g_(g) {
      DeclareVectorInputPort("u", 1);
      DeclareContinuousState(Eigen::Vector2d(q0, 0));
      DeclareVectorOutputPort("q", 1, &PointMass::CalcQ, DependsOn::NoInputs());
      DeclareVectorOutputPort("qd", 1, &PointMass::CalcQd, DependsOn::NoInputs());
    }
    void DoCalcTimeDerivatives(const Context& c, VectorView d) const override {
      d[0] = c.get_continuous_state()[1];
      d[1] = EvalVectorInput(c, InputPortIndex{0})[0] / m_ - g_;
    }

   private:
    void CalcQ(const Context& c, VectorView y) const { y[0] = c.get_continuous_state()[0]; }
    void CalcQd(const Context& c, VectorView y) const { y[0] = c.get_continuous_state()[1]; }
    double m_, g_;
  };
  const double m = 0.03, g = 9.81, q0 = 0.05, r_d = 0.04, T = 1e-3;
  DiagramBuilder b;
  auto* plant = b.AddNamedSystem<PointMass>("plant", m, g, q0);
  IsmcSettings s;
  s.Gamma_0 = 0.1;
  s.delta = 0.01;  // lambda T = Gamma_0 T / (m delta) = 0.33
  auto* ismc =
      b.AddNamedSystem<IsmcTaskController>("ismc", std::make_shared<PointMassModel>(m, g, 0, 1), s);
  auto* demand = b.AddNamedSystem<Constant>("r_d", r_d);
  auto* force = b.AddNamedSystem<Constant>("f_s", 0.0);
  b.Connect(*plant, "q", *ismc, "q");
  b.Connect(*plant, "qd", *ismc, "qd");
  b.Connect(*demand, "y", *ismc, "r_d");
  b.Connect(*force, "y", *ismc, "f_s");
  b.Connect(*ismc, "torque", *plant, "u");
  auto d = b.Build();
  SimulatorConfig config;
  config.max_step = T;
  config.rtol = 1e-9;
  config.atol = 1e-12;
  Simulator sim(*d, nullptr, config);
  const double e0 = q0 - r_d, w = std::sqrt(2.0);
  double worst = 0, worst_s = 0, max_rate = 0;
  for (int k = 1; k <= 1000; ++k) {
    const double t = k * T;
    max_rate = std::max(max_rate, 18 * e0 * std::exp(-4 * t) * std::abs(std::sin(w * t)) / w);
    sim.AdvanceTo(t);
    const double r =
        plant->get_output_port("q").Eval(sim.get_context().GetSubsystemContext(*plant))[0];
    const double expected =
        r_d + e0 * std::exp(-4 * t) * (std::cos(w * t) + 4 / w * std::sin(w * t));
    worst = std::max(worst, std::abs(r - expected));
    worst_s = std::max(
        worst_s,
        std::abs(ismc->get_output_port("s").Eval(sim.get_context().GetSubsystemContext(*ismc))[0]));
  }
  CHECK(worst < T * max_rate);
  CHECK(worst_s < 1e-3 * s.delta);
}

TEST_CASE(
    "ISMC: F_1 opposes s so that V_s = s^2/2 decreases, which the printed sign would not do") {
  // M_bar s' = F_1 + d. With e = r - r_d a positive s gives F_1 < 0 (checked on the block). A
  // sampled point mass with a constant unknown force d shows what each sign does: with ours s
  // stays in the boundary layer, with the printed r_e = r_d - r (s -> -s) it runs away.
  const IsmcTaskController ismc(std::make_shared<PointMassModel>(0.03, 0, 0, 1));
  auto sim = RunSamples(ismc, 2, 1e-3, [](Context* c) {
    c->FixInputPort(0, Vector::Constant(1, 0.05));
    c->FixInputPort(1, Vector::Constant(1, 0.0));
    c->FixInputPort(2, Vector::Constant(1, 0.04));  // e = 0.01 > 0: s grows by T K_i e
    c->FixInputPort(3, Vector::Constant(1, 0.0));
  });
  REQUIRE(Out(ismc, *sim, "s") > 0);
  CHECK(Out(ismc, *sim, "F_1") < 0);

  const double m = 0.03, T = 1e-3, K_s = 8, K_i = 18, Gamma_0 = 0.1, delta = 0.01, d = 0.05;
  auto run = [&](double sign) {
    double x = 0.01, v = 0, integral = 0, worst = 0;  // x = e, r_d = 0
    const double offset = v + K_s * x;
    for (int k = 0; k < 1000; ++k) {
      const double s = sign * (v + K_s * x + K_i * integral - offset);
      const double f = m * (-K_s * v - K_i * x) - Gamma_0 * s / (std::abs(s) + delta);
      integral += T * x;
      const double acc = (f + d) / m;  // exact over the held sample
      x += T * v + 0.5 * T * T * acc;
      v += T * acc;
      worst = std::max(worst, std::abs(v + K_s * x + K_i * integral - offset));
    }
    return worst;
  };
  const double ours = run(1), printed = run(-1);
  // Ours: |s| <= delta d / (Gamma_0 - d) = 0.01 in steady sliding.
  CHECK(ours <= 1.01 * delta * d / (Gamma_0 - d));
  CHECK(printed > 100 * ours);
}

TEST_CASE("null-space projections satisfy the identities of eq 10-14") {
  std::mt19937 rng(3);
  std::normal_distribution<double> n01;
  for (int n = 1; n <= kMaxTaskDofs; ++n) {
    for (int trial = 0; trial < 4; ++trial) {
      // Dynamic-size copies for the checks (heap use is fine in a test).
      Matrix A(n, n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) A(i, j) = n01(rng);
      const Matrix M = A * A.transpose() + 0.1 * Matrix::Identity(n, n);
      Vector J(n);
      for (int i = 0; i < n; ++i) J[i] = n01(rng);
      const NullSpaceProjections p = ComputeNullSpaceProjections(DofMatrix(M), DofVector(J));
      const Matrix Nt = p.N_transpose;
      const Matrix B = p.B;
      const Vector m_inv_j = M.ldlt().solve(J);
      const Vector J_bar = m_inv_j / J.dot(m_inv_j);
      const double tol = 1e-10 * (1 + M.norm() * M.inverse().norm());
      INFO("n = " << n);
      CHECK((Nt.transpose() * J_bar).norm() < tol);  // J_bar^T N^T = 0
      CHECK((Nt * Nt - Nt).norm() < tol);            // N^T N^T = N^T
      CHECK((Nt * J).norm() < tol * J.norm());       // the task direction is removed
      CHECK((B * J).norm() < tol * J.norm());        // J B = 0 (paper, J a row; B symmetric)
      CHECK((B * B - B).norm() < tol);
      CHECK((B - B.transpose()).norm() < tol);
      CHECK((Nt * B - Nt).norm() < tol);                       // N^T B = N^T (appendix)
      CHECK((Nt * M * B - M * B).norm() < tol * M.norm());     // N^T M B = M B (appendix)
      CHECK((B * M.inverse() * Nt * M * B - B).norm() < tol);  // B N B = B
      // The ranks: n - 1 each (one task direction).
      CHECK(Eigen::FullPivLU<Matrix>(B).rank() == n - 1);
      CHECK(Eigen::FullPivLU<Matrix>(Nt).rank() == n - 1);
    }
  }
  // Without a task direction both are the identity; one dof with J != 0 leaves nothing.
  const NullSpaceProjections none =
      ComputeNullSpaceProjections(DofMatrix::Identity(2, 2), DofVector::Zero(2));
  CHECK(none.B == DofMatrix::Identity(2, 2));
  CHECK(none.N_transpose == DofMatrix::Identity(2, 2));
  const NullSpaceProjections one =
      ComputeNullSpaceProjections(DofMatrix::Constant(1, 1, 2.0), DofVector::Constant(1, 0.3));
  CHECK(one.B(0, 0) == 0.0);
  CHECK(one.N_transpose(0, 0) == 0.0);
}

TEST_CASE("posture: torque, U and s_hat of a planar point mass match hand computation") {
  // q = (x, y), r = x, M = m I: B = N^T = diag(0, 1), so only y is driven:
  // s_hat_y = y' + K_v 2 w_y (y - phi_y), torque_y = -K_dp y' - K_SL m s_hat_y / (|s_hat_y| + d).
  const double m = 0.02;
  PostureSettings s;
  s.K_dp = 0.01;
  s.K_SL = 50;
  s.K_v = 4;
  s.delta_SL = 0.1;
  s.weights = Eigen::Vector2d(3, 2);
  s.nominal = Eigen::Vector2d(0.45, 1.5);
  const PostureController posture(std::make_shared<PlanarPointModel>(m), s);
  auto sim = RunSamples(posture, 1, 1e-3, [](Context* c) {
    c->FixInputPort(0, Eigen::Vector2d(0.2, 1.1));
    c->FixInputPort(1, Eigen::Vector2d(0.7, -0.3));
  });
  const double s_y = -0.3 + 4 * 2 * 2 * (1.1 - 1.5);  // -6.7
  CHECK(Out(posture, *sim, "s_hat", 0) == Approx(0).margin(1e-15));
  CHECK(Out(posture, *sim, "s_hat", 1) == Approx(s_y).epsilon(1e-12));
  CHECK(Out(posture, *sim, "U") == Approx(3 * 0.25 * 0.25 + 2 * 0.4 * 0.4).epsilon(1e-12));
  CHECK(Out(posture, *sim, "torque", 0) == Approx(0).margin(1e-15));
  CHECK(Out(posture, *sim, "torque", 1) ==
        Approx(-0.01 * -0.3 - 50 * m * s_y / (6.7 + 0.1)).epsilon(1e-12));
}

TEST_CASE("posture: on a two-link arm the torque leaves the task acceleration unchanged") {
  // J^T M^-1 tau_posture = 0 (J_bar^T N^T = 0): the posture torque does not move r, which is
  // Fact 1 at one instant; with M-hat a uniform multiple of M, N-hat = N and this still holds.
  TwoLinkArmModel truth;
  const auto arm = std::make_shared<TwoLinkArmModel>();
  const Eigen::Vector2d q(0.5, 1.2), qd(0.8, -1.7);
  TaskSpaceTerms t;
  truth.Compute(q, qd, &t);
  for (double scale : {1.0, 0.7}) {
    PostureSettings s;
    s.weights = Eigen::Vector2d(3, 3);
    s.nominal = Eigen::Vector2d(0.45, 1.5);
    s.mass_estimate_scale = scale;
    const PostureController posture(arm, s);
    auto sim = RunSamples(posture, 1, 1e-3, [&](Context* c) {
      c->FixInputPort(0, Vector(q));
      c->FixInputPort(1, Vector(qd));
    });
    const Eigen::Vector2d tau = posture.get_output_port("torque").Eval(sim->get_context());
    const Eigen::Vector2d s_hat = posture.get_output_port("s_hat").Eval(sim->get_context());
    REQUIRE(tau.norm() > 1e-3);
    const Eigen::Vector2d m_inv_tau = Eigen::Matrix2d(t.mass).ldlt().solve(tau);
    CHECK(std::abs(t.jacobian.dot(m_inv_tau)) < 1e-12 * m_inv_tau.norm() * t.jacobian.norm());
    CHECK(std::abs(t.jacobian.dot(s_hat)) < 1e-12 * s_hat.norm() * t.jacobian.norm());  // J^T B = 0
  }
}

TEST_CASE("posture: a one-dof finger gets exactly zero torque") {
  PostureSettings s;
  s.weights = Vector::Constant(1, 3);
  s.nominal = Vector::Constant(1, 0.5);
  const PostureController posture(std::make_shared<PointMassModel>(0.05, 9.81, 0.1, 0.5), s);
  auto sim = RunSamples(posture, 3, 1e-3, [](Context* c) {
    c->FixInputPort(0, Vector::Constant(1, 0.2));
    c->FixInputPort(1, Vector::Constant(1, 0.3));
  });
  CHECK(Out(posture, *sim, "torque") == 0.0);
  CHECK(Out(posture, *sim, "U") == Approx(3 * 0.09));
}

TEST_CASE("the controllers declare the documented ports and parameters") {
  const auto arm = std::make_shared<TwoLinkArmModel>();
  const IsmcTaskController ismc(arm);
  CHECK(ismc.num_input_ports() == 4);
  const char* inputs[] = {"q", "qd", "r_d", "f_s"};
  const int input_sizes[] = {2, 2, 1, 1};
  for (int i = 0; i < 4; ++i) {
    CHECK(ismc.get_input_port(i).name() == inputs[i]);
    CHECK(ismc.get_input_port(i).size() == input_sizes[i]);
  }
  const char* outputs[] = {"torque", "s", "F_0", "F_1", "r", "r_dot"};
  for (int i = 0; i < 6; ++i) {
    CHECK(ismc.get_output_port(i).name() == outputs[i]);
    CHECK(ismc.get_output_port(i).size() == (i == 0 ? 2 : 1));
    CHECK_FALSE(ismc.get_output_port(i).depends_on().all());
    CHECK(ismc.get_output_port(i).depends_on().names().empty());
  }
  const char* parameters[][2] = {{"K_s", "1/s"},   {"K_i", "1/s^2"}, {"G_f", "m/(N*s^2)"},
                                 {"Gamma_0", "N"}, {"delta", "m/s"}, {"mass_estimate_scale", "1"}};
  CHECK(ismc.num_parameters() == 6);
  for (const auto& [name, unit] : parameters)
    CHECK(ismc.get_parameter_spec(ismc.GetParameterIndex(name)).unit == unit);
  CHECK(ismc.get_parameter_spec(ismc.GetParameterIndex("Gamma_0")).Contains(0.0));
  CHECK_FALSE(ismc.get_parameter_spec(ismc.GetParameterIndex("delta")).Contains(0.0));

  IsmcSettings with_inputs;
  with_inputs.G_f_input = true;
  const IsmcTaskController tuned(arm, with_inputs);
  CHECK(tuned.has_G_f_input());
  CHECK(tuned.get_input_port(4).name() == "G_f");
  CHECK_FALSE(tuned.has_input_port("r_d_dot"));
  CHECK(tuned.num_parameters() == 5);  // G_f comes from the input

  PostureSettings ps;
  ps.weights = Eigen::Vector2d(3, 3);
  ps.nominal = Eigen::Vector2d(0.45, 1.5);
  const PostureController posture(arm, ps);
  CHECK(posture.get_input_port(0).name() == "q");
  CHECK(posture.get_input_port(1).name() == "qd");
  CHECK(posture.get_output_port("torque").size() == 2);
  CHECK(posture.get_output_port("U").size() == 1);
  CHECK(posture.get_output_port("s_hat").size() == 2);
  const char* posture_parameters[][2] = {{"K_dp", "N*m*s/rad"},       {"K_SL", "1/s^2"},
                                         {"K_v", "rad^2/s"},          {"delta_SL", "rad/s"},
                                         {"weights", "1/rad^2"},      {"nominal", "rad"},
                                         {"mass_estimate_scale", "1"}};
  CHECK(posture.num_parameters() == 7);
  for (const auto& [name, unit] : posture_parameters)
    CHECK(posture.get_parameter_spec(posture.GetParameterIndex(name)).unit == unit);
  // Changing a parameter by name takes effect: weights 0 leave U = 0.
  auto context = posture.CreateDefaultContext();
  context->SetNumericParameter(posture.GetParameterIndex("weights"), Matrix::Zero(2, 1));
  context->FixInputPort(0, Eigen::Vector2d(0.1, 0.2));
  context->FixInputPort(1, Eigen::Vector2d(0, 0));
  Simulator sim(posture, std::move(context));
  sim.AdvanceTo(0.5e-3);
  CHECK(posture.get_output_port("U").Eval(sim.get_context())[0] == 0.0);
}

TEST_CASE("the controllers refuse bad settings with a message naming the block") {
  const auto arm = std::make_shared<TwoLinkArmModel>();
  using Catch::Contains;
  auto ismc_with = [&](auto change) {
    IsmcSettings s;
    change(s);
    return IsmcTaskController(arm, s);
  };
  CHECK_THROWS_WITH(ismc_with([](IsmcSettings& s) { s.Gamma_0 = -0.1; }),
                    Contains("IsmcTaskController") && Contains("Gamma_0"));
  CHECK_THROWS_WITH(ismc_with([](IsmcSettings& s) { s.delta = 0; }), Contains("delta"));
  CHECK_THROWS_WITH(ismc_with([](IsmcSettings& s) { s.gains.K_s = 0; }), Contains("K_s"));
  CHECK_THROWS_WITH(ismc_with([](IsmcSettings& s) { s.gains.K_i = -1; }), Contains("K_i"));
  CHECK_THROWS_WITH(ismc_with([](IsmcSettings& s) { s.gains.G_f = -1; }), Contains("G_f"));
  CHECK_THROWS_WITH(ismc_with([](IsmcSettings& s) { s.mass_estimate_scale = 0; }),
                    Contains("mass_estimate_scale"));
  CHECK_THROWS_WITH(ismc_with([](IsmcSettings& s) { s.period = 0; }), Contains("period"));
  CHECK_THROWS_WITH(ismc_with([](IsmcSettings& s) { s.delta = NAN; }), Contains("delta"));
  CHECK_THROWS_WITH(IsmcTaskController(nullptr), Contains("IsmcTaskController"));
  CHECK_THROWS_WITH(IsmcTaskController(std::make_shared<FiveDofModel>()),
                    Contains("IsmcTaskController") && Contains("dofs"));
  // A parameter set later is range-checked by the framework.
  const IsmcTaskController ismc(arm);
  auto context = ismc.CreateDefaultContext();
  CHECK_THROWS_WITH(context->SetNumericParameter(ismc.GetParameterIndex("Gamma_0"), -1.0),
                    Contains("Gamma_0"));

  auto posture_with = [&](auto change) {
    PostureSettings s;
    s.weights = Eigen::Vector2d(3, 3);
    s.nominal = Eigen::Vector2d(0.45, 1.5);
    change(s);
    return PostureController(arm, s);
  };
  CHECK_THROWS_WITH(posture_with([](PostureSettings& s) { s.weights = Eigen::Vector3d(1, 1, 1); }),
                    Contains("PostureController") && Contains("weights"));
  CHECK_THROWS_WITH(posture_with([](PostureSettings& s) { s.weights = Eigen::Vector2d(1, -1); }),
                    Contains("weights"));
  CHECK_THROWS_WITH(posture_with([](PostureSettings& s) { s.nominal = Vector::Zero(1); }),
                    Contains("nominal"));
  CHECK_THROWS_WITH(posture_with([](PostureSettings& s) { s.K_dp = 0; }), Contains("K_dp"));
  CHECK_THROWS_WITH(posture_with([](PostureSettings& s) { s.K_SL = -1; }), Contains("K_SL"));
  CHECK_THROWS_WITH(posture_with([](PostureSettings& s) { s.K_v = 0; }), Contains("K_v"));
  CHECK_THROWS_WITH(posture_with([](PostureSettings& s) { s.delta_SL = 0; }), Contains("delta_SL"));
  CHECK_THROWS_WITH(PostureController(nullptr, PostureSettings{}), Contains("PostureController"));

  // Wrong sizes are refused where the diagram is wired.
  DiagramBuilder b;
  auto* ismc_block = b.AddNamedSystem<IsmcTaskController>("ismc", arm);
  auto* three = b.AddNamedSystem<Constant>("three", Vector::Zero(3));
  CHECK_THROWS_AS(b.Connect(three->get_output_port(0), ismc_block->get_input_port("q")),
                  DiagramError);
}
