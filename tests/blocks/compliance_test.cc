// Paper 003's compliance blocks: the virtual reference model (eq 19) against closed-form
// second-order step and pulse responses, its (K_s, K_i, G_f) <-> (m_v, c_v, k_v, zeta, omega_n)
// views against the paper's cases 1 and 3, the G_f tuner (Fig 5) on hand-made force sequences,
// and the TaskSpaceModelEvaluator shared by a finger's two controllers: model evaluations counted
// by hand, outputs equal to the last bit to the controllers' own evaluation.
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <vector>

#include "blocks/compliance/gf_tuner.h"
#include "blocks/compliance/ismc_task_controller.h"
#include "blocks/compliance/posture_controller.h"
#include "blocks/compliance/task_space_model_evaluator.h"
#include "blocks/compliance/virtual_reference_model.h"
#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"
#include "point_mass_models.h"
#include "time_signal.h"

using namespace handsim;

namespace {

using Vrm = VirtualReferenceModel;

// Holds values[k] from t = k T (a discrete state changed by a periodic event, so the integrator
// stops exactly at the jumps) and the last value after the table ends.
class PiecewiseConstant final : public LeafSystem {
 public:
  PiecewiseConstant(double period, std::vector<double> values)
      : period_(period), values_(std::move(values)) {
    DeclareDiscreteState(Vector::Constant(1, values_.front()));
    DeclareVectorOutputPort("y", 1, &PiecewiseConstant::CalcOutput, DependsOn::NoInputs());
    DeclarePeriodicDiscreteUpdateEvent(period, 0.0, &PiecewiseConstant::Update);
  }

 private:
  void Update(const Context& c, DiscreteValues* next) const {
    const auto k = static_cast<std::size_t>(std::llround(c.get_time() / period_));
    next->get_mutable_vector()[0] = values_[std::min(k, values_.size() - 1)];
  }
  void CalcOutput(const Context& c, VectorView y) const { y[0] = c.get_discrete_state()[0]; }
  double period_;
  std::vector<double> values_;
};

double UnitStepResponse(double K_s, double K_i, double t) {
  return Vrm::UnitStepResponse(K_s, K_i, t);
}

SimulatorConfig TightConfig() {
  SimulatorConfig config;
  config.rtol = 1e-11;
  config.atol = 1e-15;
  return config;
}

}  // namespace

TEST_CASE(
    "the reference model's closed-form step response solves x'' + K_s x' + K_i x = K_i from rest") {
  // Checked by central differences of the formula itself, for an under-, a critically and an
  // over-damped model: the ODE's residual, x(0) = 0 and x'(0) = 0, and the final value 1.
  const double h = 1e-4;
  for (const auto& [K_s, K_i] : {std::pair{4.0, 5.0}, std::pair{4.0, 4.0}, std::pair{25.0, 5.0}}) {
    auto x = [&](double t) { return Vrm::UnitStepResponse(K_s, K_i, t); };
    for (double t : {0.05, 0.3, 1.0, 2.5}) {
      const double xd = (x(t + h) - x(t - h)) / (2 * h);
      const double xdd = (x(t + h) - 2 * x(t) + x(t - h)) / (h * h);
      CHECK(std::abs(xdd + K_s * xd + K_i * x(t) - K_i) < 1e-5 * K_i);
    }
    CHECK(x(0) == 0);
    CHECK(std::abs(x(h)) < 1e-6);                 // x(0) = 0 and x'(0) = 0: x(h) = O(h^2)
    CHECK(x(200.0) == Approx(1.0).margin(1e-9));  // settles at the step's value
  }
}

TEST_CASE("case 3's gains K_s = 8, K_i = 18 give omega_n = 4.24 rad/s and zeta = 0.94") {
  CHECK(Vrm::NaturalFrequency(18) == Approx(4.2426406871).epsilon(1e-9));
  CHECK(Vrm::DampingRatio(8, 18) == Approx(0.9428090416).epsilon(1e-9));
  CHECK(std::round(Vrm::NaturalFrequency(18) * 100) / 100 == 4.24);
  CHECK(std::round(Vrm::DampingRatio(8, 18) * 100) / 100 == 0.94);
  const ReferenceModelGains back =
      Vrm::FromDampingRatio(Vrm::DampingRatio(8, 18), Vrm::NaturalFrequency(18), 1.0);
  CHECK(back.K_s == Approx(8).epsilon(1e-12));
  CHECK(back.K_i == Approx(18).epsilon(1e-12));
}

TEST_CASE("case 1's zeta = 5.59 is K_s = 25, K_i = 5, the figure's other sets give 0.894 and 0.4") {
  // Fig 8 caption: (K_i, K_s) = (5, 4): omega 2.23, zeta 0.894; (5, 25): zeta 5.59; (25, 4):
  // omega 5, zeta 0.4. zeta = K_s / (2 sqrt(K_i)) by hand.
  CHECK(Vrm::NaturalFrequency(5) == Approx(2.2360679775).epsilon(1e-9));
  CHECK(Vrm::DampingRatio(4, 5) == Approx(0.8944271910).epsilon(1e-9));
  CHECK(Vrm::DampingRatio(25, 5) == Approx(5.5901699437).epsilon(1e-9));
  CHECK(Vrm::NaturalFrequency(25) == Approx(5.0).epsilon(1e-12));
  CHECK(Vrm::DampingRatio(4, 25) == Approx(0.4).epsilon(1e-12));
  // The swapped reading (K_s, K_i) = (5, 4), (5, 25), (25, 4) cannot give 5.59.
  CHECK(Vrm::DampingRatio(5, 4) == Approx(1.25).epsilon(1e-12));
  CHECK(Vrm::DampingRatio(5, 25) == Approx(0.5).epsilon(1e-12));
  CHECK(Vrm::DampingRatio(25, 4) == Approx(6.25).epsilon(1e-12));
}

TEST_CASE("the mass-spring-damper view is m_v = 1/G_f, c_v = K_s m_v, k_v = K_i m_v and back") {
  const VirtualMassSpringDamper msd = Vrm::ToMassSpringDamper({4, 25, 2.28});
  CHECK(msd.m_v == Approx(1 / 2.28).epsilon(1e-12));
  CHECK(msd.c_v == Approx(4 / 2.28).epsilon(1e-12));
  CHECK(msd.k_v == Approx(25 / 2.28).epsilon(1e-12));
  const ReferenceModelGains g = Vrm::FromMassSpringDamper({0.5, 3.0, 20.0});
  CHECK(g.K_s == Approx(6).epsilon(1e-12));
  CHECK(g.K_i == Approx(40).epsilon(1e-12));
  CHECK(g.G_f == Approx(2).epsilon(1e-12));
  // The paper's G_f multiplies volts: per newton it is G_f / 4.33 (4.33 N/V, errata).
  const ReferenceModelGains si = Vrm::FromPaperGains(8, 18, 2.28);
  CHECK(si.G_f == Approx(2.28 / 4.33).epsilon(1e-12));
  CHECK(Vrm::FromPaperGains(8, 18, 2.28, 0.01).G_f == Approx(0.0228 / 4.33).epsilon(1e-12));
  CHECK_THROWS_AS(Vrm::ToMassSpringDamper({4, 25, 0}), DiagramError);
  CHECK_THROWS_AS(Vrm::FromMassSpringDamper({0, 1, 1}), DiagramError);
}

TEST_CASE("a force step moves r_r out of the object along the closed-form second-order response") {
  const double r_d = 0.05, force = 0.1, g_f = 0.5;
  // Underdamped (zeta 0.4) and overdamped (zeta 5.59) sets of case 1.
  for (const auto& [k_s, k_i] : {std::pair{4.0, 25.0}, std::pair{25.0, 5.0}}) {
    INFO("K_s = " << k_s << ", K_i = " << k_i);
    DiagramBuilder b;
    auto* demand = b.AddNamedSystem<Constant>("r_d", r_d, "m");
    auto* contact = b.AddNamedSystem<Constant>("f_s", force, "N");
    auto* model = b.AddNamedSystem<Vrm>("model", ReferenceModelGains{k_s, k_i, g_f}, r_d);
    b.Connect(*demand, "y", *model, "r_d");
    b.Connect(*contact, "y", *model, "f_s");
    auto d = b.Build();
    Simulator sim(*d, nullptr, TightConfig());
    const double amplitude = g_f * force / k_i;  // the static deflection G_f f_s / K_i
    for (int i = 1; i <= 60; ++i) {
      const double t = 0.05 * i;
      sim.AdvanceTo(t);
      const auto x = sim.get_context().GetSubsystemContext(*model).get_continuous_state();
      const double expected = amplitude * UnitStepResponse(k_s, k_i, t);
      CHECK(std::abs((x[0] - r_d) - expected) <= 1e-6 * amplitude);
      CHECK(x[0] > r_d);  // yields outwards, never into the object
    }
  }
}

TEST_CASE("a rectangular force pulse gives the difference of two shifted step responses") {
  const double r_d = 0.03, force = 0.108, g_f = 2.28 / 4.33, t_on = 0.4, t_off = 1.2;
  for (const auto& [k_s, k_i] : {std::pair{4.0, 25.0}, std::pair{25.0, 5.0}}) {
    INFO("K_s = " << k_s << ", K_i = " << k_i);
    DiagramBuilder b;
    auto* demand = b.AddNamedSystem<Constant>("r_d", r_d, "m");
    // f_s = force on [0.4, 1.2) s, 0 elsewhere.
    auto* contact =
        b.AddNamedSystem<PiecewiseConstant>("f_s", 0.4, std::vector<double>{0, force, force, 0});
    auto* model = b.AddNamedSystem<Vrm>("model", ReferenceModelGains{k_s, k_i, g_f}, r_d);
    b.Connect(*demand, "y", *model, "r_d");
    b.Connect(*contact, "y", *model, "f_s");
    auto d = b.Build();
    Simulator sim(*d, nullptr, TightConfig());
    const double amplitude = g_f * force / k_i;
    for (int i = 1; i <= 80; ++i) {
      const double t = 0.05 * i + 0.013;
      sim.AdvanceTo(t);
      const auto x = sim.get_context().GetSubsystemContext(*model).get_continuous_state();
      const double expected = amplitude * (UnitStepResponse(k_s, k_i, t - t_on) -
                                           UnitStepResponse(k_s, k_i, t - t_off));
      CHECK(std::abs((x[0] - r_d) - expected) <= 1e-6 * amplitude);
    }
  }
}

TEST_CASE("without contact force r_r stays at a constant r_d, and tracks a moving one") {
  {
    const double r_d = 0.042;
    DiagramBuilder b;
    auto* demand = b.AddNamedSystem<Constant>("r_d", r_d, "m");
    auto* contact = b.AddNamedSystem<Constant>("f_s", 0.0, "N");
    auto* model = b.AddNamedSystem<Vrm>("model", ReferenceModelGains{8, 18, 10}, r_d);
    b.Connect(*demand, "y", *model, "r_d");
    b.Connect(*contact, "y", *model, "f_s");
    auto d = b.Build();
    Simulator sim(*d, nullptr, TightConfig());
    for (int i = 1; i <= 20; ++i) {
      sim.AdvanceTo(0.25 * i);
      const auto x = sim.get_context().GetSubsystemContext(*model).get_continuous_state();
      CHECK(x[0] == Approx(r_d).margin(1e-15));
      CHECK(x[1] == Approx(0).margin(1e-15));
    }
  }
  {
    // With r_d' and r_d'' supplied, R_e = 0 solves eq 19 for any r_d(t): r_r = r_d = a sin(w t).
    const double a = 0.01, w = 3.0;
    DiagramBuilder b;
    auto* demand = b.AddNamedSystem<testing::TimeSignal>(
        "r_d", [=](double t) { return 0.05 + a * std::sin(w * t); });
    auto* rate = b.AddNamedSystem<testing::TimeSignal>(
        "r_d_dot", [=](double t) { return a * w * std::cos(w * t); });
    auto* accel = b.AddNamedSystem<testing::TimeSignal>(
        "r_d_ddot", [=](double t) { return -a * w * w * std::sin(w * t); });
    auto* contact = b.AddNamedSystem<Constant>("f_s", 0.0, "N");
    auto* model = b.AddNamedSystem<Vrm>("model", ReferenceModelGains{8, 18, 10}, 0.05, a * w, true);
    b.Connect(*demand, "y", *model, "r_d");
    b.Connect(*rate, "y", *model, "r_d_dot");
    b.Connect(*accel, "y", *model, "r_d_ddot");
    b.Connect(*contact, "y", *model, "f_s");
    auto d = b.Build();
    Simulator sim(*d, nullptr, TightConfig());
    for (int i = 1; i <= 20; ++i) {
      const double t = 0.15 * i;
      sim.AdvanceTo(t);
      const auto x = sim.get_context().GetSubsystemContext(*model).get_continuous_state();
      CHECK(x[0] == Approx(0.05 + a * std::sin(w * t)).margin(1e-9 * a));
      CHECK(x[1] == Approx(a * w * std::cos(w * t)).margin(1e-8 * a * w));
    }
  }
}

TEST_CASE("r_r feeds back into r_d without an algebraic loop, and bad gains are refused") {
  DiagramBuilder b;
  auto* contact = b.AddNamedSystem<Constant>("f_s", 0.0, "N");
  auto* model = b.AddNamedSystem<Vrm>("model");
  b.Connect(*model, "r_r", *model, "r_d");
  b.Connect(*contact, "y", *model, "f_s");
  CHECK_NOTHROW(b.Build());
  CHECK_THROWS_AS(Vrm(ReferenceModelGains{-1, 18, 1}), DiagramError);
  CHECK_THROWS_AS(Vrm(ReferenceModelGains{8, 0, 1}), DiagramError);
  CHECK_THROWS_AS(Vrm(ReferenceModelGains{8, 18, -1}), DiagramError);
}

namespace {
// Runs a GfTuner at 1 kHz on f_s = forces[k] at t = k T; returns (G_f, frozen) after each sample.
std::vector<std::pair<double, double>> RunTuner(const GfTunerSettings& settings,
                                                const std::vector<double>& forces) {
  DiagramBuilder b;
  const double T = settings.period;
  auto* source = b.AddNamedSystem<testing::TimeSignal>("f_s", [T, forces](double t) {
    const auto k = static_cast<std::size_t>(std::llround(t / T));
    return forces[std::min(k, forces.size() - 1)];
  });
  auto* tuner = b.AddNamedSystem<GfTuner>("tuner", settings);
  b.Connect(*source, *tuner);
  auto d = b.Build();
  Simulator sim(*d);
  std::vector<std::pair<double, double>> out;
  for (std::size_t k = 0; k < forces.size(); ++k) {
    sim.AdvanceTo((static_cast<double>(k) + 0.5) * T);  // just after the sample at k T
    const Context& c = sim.get_context();
    out.emplace_back(tuner->get_output_port("G_f").Eval(c)[0],
                     tuner->get_output_port("frozen").Eval(c)[0]);
  }
  return out;
}
}  // namespace

TEST_CASE(
    "the tuner waits for N samples above F_L1, halves G_f per sample, then freezes above F_L2") {
  GfTunerSettings s;
  s.initial_G_f = 20;
  s.F_L1 = 1;
  s.F_L2 = 5;
  s.samples_above_F_L1 = 3;
  s.decay = 0.5;
  // k:                       0  1  2  3  4  5  6  7  8  9 10 11 12 13 14 15
  const std::vector<double> f{0, 2, 2, 0, 2, 2, 2, 2, 3, 0, 5, 2, 6, 2, 0, 9};
  // By hand: samples 1-2 above F_L1 but the dip at 3 restarts the count; 4, 5, 6 are three in a
  // row, so G_f halves at 6, 7, 8; the dip at 9 stops it; 5 = F_L2 at 10 is not above F_L2 (it
  // counts as above F_L1: count 1), 11 counts 2; 6 > F_L2 at 12 freezes G_f at 2.5 for good.
  const std::vector<double> g{20,  20,  20,  20,  20,  20,  10,  5,
                              2.5, 2.5, 2.5, 2.5, 2.5, 2.5, 2.5, 2.5};
  const auto out = RunTuner(s, f);
  for (std::size_t k = 0; k < f.size(); ++k) {
    INFO("sample " << k);
    CHECK(out[k].first == g[k]);
    CHECK(out[k].second == (k >= 12 ? 1.0 : 0.0));
  }
}

TEST_CASE("on the same rising force a higher F_L2 freezes a lower G_f, decay^n of the start") {
  GfTunerSettings s;
  s.initial_G_f = 20;
  s.F_L1 = 0.0205;
  s.samples_above_F_L1 = 5;
  s.decay = 0.999;
  std::vector<double> ramp;  // 1 mN per sample
  for (int k = 0; k < 200; ++k) ramp.push_back(1e-3 * k);
  // Above F_L1 from k = 21, so the fifth sample in a row is k = 25: decreases at k = 25 ... K-1,
  // where K is the first sample above F_L2 (51 for 0.0505 N, 101 for 0.1005 N).
  s.F_L2 = 0.0505;
  const auto low = RunTuner(s, ramp);
  s.F_L2 = 0.1005;
  const auto high = RunTuner(s, ramp);
  CHECK(low.back().first == Approx(20 * std::pow(0.999, 26)).epsilon(1e-12));
  CHECK(high.back().first == Approx(20 * std::pow(0.999, 76)).epsilon(1e-12));
  CHECK(high.back().first < low.back().first);
  CHECK(low[24].first == 20.0);
  CHECK(low[25].first == Approx(20 * 0.999).epsilon(1e-15));
  CHECK(low[50].second == 0.0);
  CHECK(low[51].second == 1.0);
  CHECK(high[100].second == 0.0);
  CHECK(high[101].second == 1.0);
}

TEST_CASE("the tuning phase ends at tuning_end: G_f frozen from that sample on, whatever f_s") {
  GfTunerSettings s;
  s.initial_G_f = 16;
  s.F_L1 = 1;
  s.F_L2 = 5;
  s.samples_above_F_L1 = 1;
  s.decay = 0.5;
  s.tuning_end = 3.5e-3;  // between the samples at 3 and 4 ms
  // Above F_L1 throughout: G_f halves at samples 0, 1, 2, 3 (16 -> 1), then the phase is over.
  const std::vector<double> f(8, 2.0);
  const auto out = RunTuner(s, f);
  const std::vector<double> g{8, 4, 2, 1, 1, 1, 1, 1};
  for (std::size_t k = 0; k < f.size(); ++k) {
    INFO("sample " << k);
    CHECK(out[k].first == g[k]);
    CHECK(out[k].second == (k >= 4 ? 1.0 : 0.0));
  }
  // Declared as a parameter only when finite: the default tuner has none.
  CHECK_NOTHROW(GfTuner(s).GetParameterIndex("tuning_end"));
  CHECK_THROWS(GfTuner().GetParameterIndex("tuning_end"));
  s.tuning_end = -1;
  CHECK_THROWS_WITH(GfTuner(s), Catch::Contains("tuning_end must be >= 0 s"));
}

TEST_CASE("the tuner starts from its initial_G_f parameter and refuses inconsistent settings") {
  GfTuner tuner;
  Simulator sim(tuner);
  sim.get_mutable_context().SetNumericParameter(ParameterIndex{0}, 12.5);  // initial_G_f
  sim.Initialize();
  CHECK(tuner.get_output_port("G_f").Eval(sim.get_context())[0] == 12.5);
  CHECK(tuner.period() == 1e-3);
  GfTunerSettings bad;
  bad.F_L1 = 0.1;
  bad.F_L2 = 0.05;
  CHECK_THROWS_AS(GfTuner(bad), DiagramError);
  bad = {};
  bad.decay = 0;
  CHECK_THROWS_AS(GfTuner(bad), DiagramError);
  bad = {};
  bad.samples_above_F_L1 = 0;
  CHECK_THROWS_AS(GfTuner(bad), DiagramError);
}

TEST_CASE("a block's error prints a tiny value readably and names the block's type") {
  // std::to_string would print -1e-7 as "-0.000000"; inside the constructor the block has no
  // name yet, so the message names its C++ type.
  GfTunerSettings bad;
  bad.initial_G_f = -1e-7;
  CHECK_THROWS_WITH(GfTuner(bad),
                    "handsim::GfTuner: initial_G_f must be > 0 m/(N*s^2) and "
                    "finite, not -1e-07");
  bad = {};
  bad.F_L1 = 0.25;
  bad.F_L2 = 1.5e-9;
  CHECK_THROWS_WITH(GfTuner(bad),
                    "handsim::GfTuner: F_L2 must be >= F_L1 (0.25 N) and finite, "
                    "not 1.5e-09");
}

TEST_CASE("with a G_f input the model uses the input's gain and has no G_f parameter") {
  const double r_d = 0.05, force = 0.1, g_f = 0.8, k_s = 4, k_i = 25;
  DiagramBuilder b;
  auto* demand = b.AddNamedSystem<Constant>("r_d", r_d, "m");
  auto* contact = b.AddNamedSystem<Constant>("f_s", force, "N");
  auto* gain = b.AddNamedSystem<Constant>("G_f", g_f, "m/(N*s^2)");
  // The parameter says 0.1: a model that read it would deflect 8 times less.
  auto* model =
      b.AddNamedSystem<Vrm>("model", ReferenceModelGains{k_s, k_i, 0.1}, r_d, 0.0, false, true);
  CHECK(model->has_G_f_input());
  // The gain taken from the input is not also a parameter that would do nothing.
  CHECK_FALSE(model->G_f_index().is_valid());
  CHECK_THROWS_AS(model->GetParameterIndex("G_f"), DiagramError);
  CHECK(model->num_parameters() == 2);
  b.Connect(*demand, "y", *model, "r_d");
  b.Connect(*contact, "y", *model, "f_s");
  b.Connect(*gain, "y", *model, "G_f");
  auto d = b.Build();
  {
    // Its gains as outputs, for a controller that must use the same ones; they follow the
    // parameters.
    auto context = d->CreateDefaultContext();
    Context& own = context->GetMutableSubsystemContext(*model);
    CHECK(model->get_output_port("K_s").Eval(own)[0] == k_s);
    CHECK(model->get_output_port("K_i").Eval(own)[0] == k_i);
    own.SetNumericParameter(model->K_s_index(), Matrix::Constant(1, 1, 7.5));
    own.SetNumericParameter(model->K_i_index(), Matrix::Constant(1, 1, 30.0));
    CHECK(model->get_output_port("K_s").Eval(own)[0] == 7.5);
    CHECK(model->get_output_port("K_i").Eval(own)[0] == 30.0);
  }
  Simulator sim(*d, nullptr, TightConfig());
  const double amplitude = g_f * force / k_i;
  for (double t : {0.3, 1.0, 3.0}) {
    sim.AdvanceTo(t);
    const auto x = sim.get_context().GetSubsystemContext(*model).get_continuous_state();
    CHECK(std::abs((x[0] - r_d) - amplitude * UnitStepResponse(k_s, k_i, t)) <= 1e-6 * amplitude);
  }
}

// ---- TaskSpaceModelEvaluator: one model evaluation per sample for a finger's two controllers ----

namespace {

// A two-dof model with coupled, configuration-dependent terms (nothing cancels), which counts its
// evaluations. r = 0.05 + 0.01 q0 + 0.02 q1 + 0.001 q0 q1, so J = (0.01 + 0.001 q1,
// 0.02 + 0.001 q0) and Jdot qd = 0.002 qd0 qd1.
class CountingModel final : public TaskSpaceModel {
 public:
  int num_dofs() const override { return 2; }
  void Compute(const DofVector& q, const DofVector& qd, TaskSpaceTerms* t) const override {
    ++calls;
    Eigen::Matrix2d M;
    M << 2e-3 + 5e-4 * std::cos(q[1]), 3e-4, 3e-4, 8e-4;
    t->mass = M;
    t->coriolis = Eigen::Vector2d(-4e-5 * std::sin(q[1]) * qd[0] * qd[1], 2e-5 * qd[0] * qd[0]);
    t->gravity = Eigen::Vector2d(0.03 * std::cos(q[0]), 0.01 * std::cos(q[0] + q[1]));
    t->r = 0.05 + 0.01 * q[0] + 0.02 * q[1] + 0.001 * q[0] * q[1];
    t->jacobian = Eigen::Vector2d(0.01 + 0.001 * q[1], 0.02 + 0.001 * q[0]);
    t->jacobian_dot_qd = 0.002 * qd[0] * qd[1];
  }
  mutable int calls = 0;  // test-only: a real model is stateless
};

using handsim_test::PointMassModel;

// q = q0 + v t, qd = v: a state that changes between samples, so that nothing can be reused
// from one sample to the next.
class Drift final : public LeafSystem {
 public:
  Drift(const Vector& q0, const Vector& v) : v_(v) {
    DeclareContinuousState(q0);
    DeclareVectorOutputPort("q", static_cast<int>(q0.size()), &Drift::CalcQ, DependsOn::NoInputs());
    DeclareVectorOutputPort("qd", static_cast<int>(q0.size()), &Drift::CalcQd,
                            DependsOn::NoInputs());
  }
  void DoCalcTimeDerivatives(const Context&, VectorView d) const override { d = v_; }

 private:
  void CalcQ(const Context& c, VectorView y) const { y = c.get_continuous_state(); }
  void CalcQd(const Context&, VectorView y) const { y = v_; }
  Vector v_;
};

struct FingerControllers {
  std::unique_ptr<Diagram> diagram;
  const IsmcTaskController* ismc = nullptr;
  const PostureController* posture = nullptr;
};

IsmcSettings CountingIsmcSettings(bool shared) {
  IsmcSettings s;
  s.gains = {8, 18, 0.5};
  s.Gamma_0 = 0.3;
  s.delta = 0.02;
  s.mass_estimate_scale = 0.8;
  s.model_terms_input = shared;
  return s;
}

PostureSettings CountingPostureSettings(bool shared) {
  PostureSettings s;
  s.weights = Eigen::Vector2d(3, 3);
  s.nominal = Eigen::Vector2d(0.45, 1.5);
  s.mass_estimate_scale = 0.8;
  s.model_terms_input = shared;
  return s;
}

// An ISMC and a posture controller on one drifting two-dof finger, either sharing one
// TaskSpaceModelEvaluator ("model") or each evaluating `model` itself.
FingerControllers BuildControllers(const std::shared_ptr<const TaskSpaceModel>& model,
                                   bool shared) {
  DiagramBuilder b;
  auto* plant = b.AddNamedSystem<Drift>("finger", Vector(Eigen::Vector2d(0.3, 0.9)),
                                        Vector(Eigen::Vector2d(1.5, -2.0)));
  auto* r_d = b.AddNamedSystem<Constant>("r_d", 0.06, "m");
  auto* f_s = b.AddNamedSystem<Constant>("f_s", 0.2, "N");
  FingerControllers out;
  auto* ismc =
      b.AddNamedSystem<IsmcTaskController>("controller", model, CountingIsmcSettings(shared));
  auto* posture =
      b.AddNamedSystem<PostureController>("posture", model, CountingPostureSettings(shared));
  for (const LeafSystem* controller :
       {static_cast<const LeafSystem*>(ismc), static_cast<const LeafSystem*>(posture)}) {
    b.Connect(*plant, "q", *controller, "q");
    b.Connect(*plant, "qd", *controller, "qd");
  }
  b.Connect(*r_d, "y", *ismc, "r_d");
  b.Connect(*f_s, "y", *ismc, "f_s");
  if (shared) {
    auto* evaluator = b.AddNamedSystem<TaskSpaceModelEvaluator>("model", model);
    b.Connect(*plant, "q", *evaluator, "q");
    b.Connect(*plant, "qd", *evaluator, "qd");
    b.Connect(*evaluator, "terms", *ismc, "model_terms");
    b.Connect(*evaluator, "terms", *posture, "model_terms");
  }
  out.ismc = ismc;
  out.posture = posture;
  out.diagram = b.Build();
  return out;
}

}  // namespace

TEST_CASE("one evaluator computes the model once per sample for both controllers, not twice") {
  constexpr int kSamples = 10;  // t = 0, 1, ..., 9 ms
  for (const bool shared : {true, false}) {
    INFO((shared ? "shared evaluator" : "each controller its own model"));
    const auto model = std::make_shared<CountingModel>();
    const FingerControllers loop = BuildControllers(model, shared);
    Simulator sim(*loop.diagram);
    sim.AdvanceTo((kSamples - 0.5) * 1e-3);
    // By hand: one Compute per sample with the evaluator, one per controller per sample without.
    CHECK(model->calls == (shared ? kSamples : 2 * kSamples));
  }
}

TEST_CASE("the controllers reading the evaluator's terms give their own evaluation's outputs") {
  // The same arithmetic on the same terms: equal to the last bit, at every sample of a finger
  // whose configuration moves (M, J and Jdot qd change from sample to sample).
  const auto model = std::make_shared<CountingModel>();
  const FingerControllers shared = BuildControllers(model, true);
  const FingerControllers own = BuildControllers(model, false);
  REQUIRE(shared.ismc->get_input_port("model_terms").index() ==
          InputPortIndex{4});  // after q, qd, r_d, f_s
  REQUIRE(shared.posture->get_input_port("model_terms").index() ==
          InputPortIndex{2});  // after q, qd
  CHECK_FALSE(own.ismc->has_input_port("model_terms"));
  Simulator a(*shared.diagram), b(*own.diagram);
  auto ismc_out = [](const FingerControllers& f, const Simulator& sim, const char* port) {
    return Vector(
        f.ismc->get_output_port(port).Eval(sim.get_context().GetSubsystemContext(*f.ismc)));
  };
  auto posture_torque = [](const FingerControllers& f, const Simulator& sim) {
    return Vector(f.posture->get_output_port("torque").Eval(
        sim.get_context().GetSubsystemContext(*f.posture)));
  };
  for (int k = 0; k < 8; ++k) {
    INFO("sample " << k);
    a.AdvanceTo((k + 0.5) * 1e-3);
    b.AdvanceTo((k + 0.5) * 1e-3);
    const Vector torque = ismc_out(shared, a, "torque");
    CHECK(torque.norm() > 0);  // not a trivial case
    CHECK((torque.array() == ismc_out(own, b, "torque").array()).all());
    for (const char* port : {"s", "F_0", "F_1", "r", "r_dot"})
      CHECK(ismc_out(shared, a, port)[0] == ismc_out(own, b, port)[0]);
    const Vector posture = posture_torque(shared, a);
    CHECK(posture.norm() > 0);
    CHECK((posture.array() == posture_torque(own, b).array()).all());
  }
}

TEST_CASE("an ISMC reading the evaluator's terms gives the hand-computed point-mass torque") {
  // As without the evaluator: q = 0.2, qd = 0.3, r = 0.1 + 0.5 q = 0.2, r_dot = 0.15; r_d = 0.18:
  // e = 0.02, e_dot = 0.15; f* = -8 * 0.15 - 18 * 0.02 = -1.56; M_bar = m / a^2 = 0.2;
  // G_bar = m g / a = 0.981; F_0 = 0.2 * -1.56 + 0.981 = 0.669; torque = a F_0 = 0.3345. At the
  // second sample s = T (K_i e - G_f f_s) = 2.6e-4 and F_1 = -2.6e-4 / (2.6e-4 + 0.01).
  const double m = 0.05, g = 9.81, a = 0.5, T = 1e-3;
  const auto model = std::make_shared<PointMassModel>(m, g, 0.1, a);
  IsmcSettings s;
  s.gains = {8, 18, 0.5};
  s.Gamma_0 = 1.0;
  s.delta = 0.01;
  s.model_terms_input = true;
  DiagramBuilder b;
  auto* q = b.AddNamedSystem<Constant>("q", 0.2, "rad");
  auto* qd = b.AddNamedSystem<Constant>("qd", 0.3, "rad/s");
  auto* r_d = b.AddNamedSystem<Constant>("r_d", 0.18, "m");
  auto* f_s = b.AddNamedSystem<Constant>("f_s", 0.2, "N");
  auto* evaluator = b.AddNamedSystem<TaskSpaceModelEvaluator>("model", model);
  auto* ismc = b.AddNamedSystem<IsmcTaskController>("controller", model, s);
  b.Connect(*q, "y", *evaluator, "q");
  b.Connect(*qd, "y", *evaluator, "qd");
  b.Connect(*q, "y", *ismc, "q");
  b.Connect(*qd, "y", *ismc, "qd");
  b.Connect(*r_d, "y", *ismc, "r_d");
  b.Connect(*f_s, "y", *ismc, "f_s");
  b.Connect(*evaluator, "terms", *ismc, "model_terms");
  auto d = b.Build();
  Simulator sim(*d);
  auto out = [&](const char* port) {
    return ismc->get_output_port(port).Eval(sim.get_context().GetSubsystemContext(*ismc))[0];
  };
  sim.AdvanceTo(0.5 * T);
  CHECK(out("F_0") == Approx(0.669).epsilon(1e-12));
  CHECK(out("torque") == Approx(0.3345).epsilon(1e-12));
  sim.AdvanceTo(1.5 * T);
  const double f1 = -2.6e-4 / (2.6e-4 + 0.01);
  CHECK(out("F_1") == Approx(f1).epsilon(1e-9));
  CHECK(out("torque") == Approx(a * (0.669 + f1)).epsilon(1e-9));
}

TEST_CASE("the evaluator passes the model's terms through and refuses a null model") {
  const auto model = std::make_shared<CountingModel>();
  const TaskSpaceModelEvaluator evaluator(model);
  CHECK(evaluator.num_dofs() == 2);
  CHECK(evaluator.num_input_ports() == 2);
  REQUIRE(evaluator.num_output_ports() == 1);
  CHECK_FALSE(evaluator.get_output_port("terms").is_vector());
  auto context = evaluator.CreateDefaultContext();
  context->FixInputPort(0, Vector(Eigen::Vector2d(0.4, 1.2)));
  context->FixInputPort(1, Vector(Eigen::Vector2d(-1.0, 3.0)));
  const auto& terms = evaluator.get_output_port("terms").Eval<TaskSpaceTerms>(*context);
  // r, J and Jdot qd by hand from the model's formulas.
  CHECK(terms.r == Approx(0.05 + 0.004 + 0.024 + 0.00048).epsilon(1e-14));
  CHECK(terms.jacobian[0] == Approx(0.0112).epsilon(1e-14));
  CHECK(terms.jacobian[1] == Approx(0.0204).epsilon(1e-14));
  CHECK(terms.jacobian_dot_qd == Approx(-0.006).epsilon(1e-14));
  CHECK(terms.mass.rows() == 2);
  CHECK_THROWS_WITH(TaskSpaceModelEvaluator(nullptr), Catch::Contains("TaskSpaceModelEvaluator"));
  CHECK_THROWS_AS(TaskSpaceModelEvaluator(nullptr), DiagramError);
}

TEST_CASE("a controller given the terms of a model with another dof count refuses them") {
  // A one-dof evaluator's terms on the "model_terms" input of a two-dof posture controller.
  DiagramBuilder b;
  auto* q1 = b.AddNamedSystem<Constant>("q1", 0.2, "rad");
  auto* q2 = b.AddNamedSystem<Constant>("q2", Vector(Eigen::Vector2d(0.3, 0.9)), "rad");
  auto* evaluator = b.AddNamedSystem<TaskSpaceModelEvaluator>(
      "model", std::make_shared<PointMassModel>(0.05, 9.81, 0.1, 0.5));
  auto* posture = b.AddNamedSystem<PostureController>("posture", std::make_shared<CountingModel>(),
                                                      CountingPostureSettings(true));
  b.Connect(*q1, "y", *evaluator, "q");
  b.Connect(*q1, "y", *evaluator, "qd");
  b.Connect(*q2, "y", *posture, "q");
  b.Connect(*q2, "y", *posture, "qd");
  b.Connect(*evaluator, "terms", *posture, "model_terms");
  auto d = b.Build();
  CHECK_THROWS_WITH(
      [&] {
        Simulator sim(*d);
        sim.AdvanceTo(0.5e-3);
      }(),
      Catch::Contains("PostureController") && Catch::Contains("model_terms has 1 dofs"));
}
