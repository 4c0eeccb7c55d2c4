// Paper 003's task and posture controllers on the BERUL finger and thumb plants: the task-space
// models against finite differences and energies, then closed loops at 1 kHz -- sliding from
// t = 0 with |s| at the boundary-layer level derived from eq 7, r following the virtual
// reference r_r (eq 19-20), robustness to stiction and a 30 % mass error for Gamma_0 above the
// eq 26 bound, the sign of F_1 (V_s decreasing after a kick), Fact 1 (posture does not move the
// task) and the posture cost U descending at rest (eq 17).
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <memory>
#include <vector>

#include "blocks/compliance/virtual_reference_model.h"
#include "blocks/math/sum.h"
#include "blocks/sources/constant.h"
#include "blocks/sources/signal_generator.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"
#include "plants/berul/task_space_models.h"

using namespace handsim;

namespace {

constexpr double kPeriod = 1e-3;

// ---- Independent truths ----

// ||h||_1 of h = impulse response of p / (p^2 + K_s p + K_i): from eq 20, with constant r_d,
// s = e~' + K_s e~ + K_i int e~ (e~ = r - r_r, zero initial values) so |r - r_r| <= ||h||_1 max|s|.
// h = g' with g(t) the impulse response of 1 / (p^2 + K_s p + K_i) (underdamped, closed form):
// ||h||_1 is the total variation of g, summed here on a fine grid.
double SlidingToTrackingGain(double K_s, double K_i) {
  const double a = K_s / 2, w = std::sqrt(K_i - a * a);
  REQUIRE(K_i > a * a);
  auto g = [&](double t) { return std::exp(-a * t) * std::sin(w * t) / w; };
  double total = 0, previous = 0;
  const double dt = 1e-5;
  for (double t = dt; t < 20 / a; t += dt) {
    const double now = g(t);
    total += std::abs(now - previous);
    previous = now;
  }
  return total;
}

berul::PlanarChain Chain(const BerulFingerParameters& p) {
  berul::PlanarChain chain;
  chain.lengths = p.link_lengths;
  chain.masses = p.link_masses;
  chain.gravity = berul::GravityVector(p.gravity, p.gravity_angle);
  return chain;
}

berul::JointVector Links(const BerulFingerParameters& p, const DofVector& theta) {
  const Vector offset =
      p.link_angle_offset.size() == 0 ? Vector::Zero(p.link_lengths.size()) : p.link_angle_offset;
  return offset + p.coupling * theta;
}

berul::ThumbModel ThumbModelOf(const BerulThumbParameters& p) {
  berul::ThumbModel m;
  m.chain.lengths = p.link_lengths;
  m.chain.masses = p.link_masses;
  m.coupling = p.coupling;
  m.offset = p.link_angle_offset;
  m.gravity = p.gravity;
  m.abduction_inertia = p.abduction_inertia;
  return m;
}

// The plant's own r at generalised coordinates theta (its output port, from a context).
template <class Plant, class Params>
double PlantRadius(const Params& p, const DofVector& theta) {
  const Plant plant(p);
  auto context = plant.CreateDefaultContext();
  Vector x = Vector::Zero(2 * theta.size());
  x.head(theta.size()) = theta;
  context->SetContinuousState(x);
  return plant.get_output_port("r").Eval(*context)[0];
}

// Kinetic energy of a BerulFinger by hand: link centres (berul::LinkCenter) differentiated by
// central differences along qd, plus the rods' spin m l^2 / 12 phi'^2.
double FingerKineticByHand(const BerulFingerParameters& p, const DofVector& theta,
                           const DofVector& theta_dot) {
  const berul::PlanarChain chain = Chain(p);
  const double h = 1e-6;
  const berul::JointVector plus = Links(p, theta + h * theta_dot);
  const berul::JointVector minus = Links(p, theta - h * theta_dot);
  const berul::JointVector link_rates = p.coupling * theta_dot;
  double T = 0, phi_dot = 0;
  for (int i = 0; i < chain.num_links(); ++i) {
    const Eigen::Vector2d v =
        (berul::LinkCenter(chain, plus, i) - berul::LinkCenter(chain, minus, i)) / (2 * h);
    phi_dot += link_rates[i];
    const double I = chain.masses[i] * chain.lengths[i] * chain.lengths[i] / 12;
    T += 0.5 * chain.masses[i] * v.squaredNorm() + 0.5 * I * phi_dot * phi_dot;
  }
  return T;
}

// Kinetic energy of the thumb by hand: 3D link centres and rod directions (a thin rod spins at
// |u'|) by trigonometry and central differences, plus the abduction inertia.
double ThumbKineticByHand(const berul::ThumbModel& m, const DofVector& theta,
                          const DofVector& theta_dot) {
  const double h = 1e-6;
  auto centre_and_direction = [&](const DofVector& th, int i, Eigen::Vector3d* c,
                                  Eigen::Vector3d* u) {
    *c = berul::ThumbLinkCenter(m, Eigen::Vector2d(th[0], th[1]), i);
    double phi = 0;
    for (int j = 0; j <= i; ++j) phi += m.offset[j] + m.coupling[j] * th[0];
    *u = Eigen::Vector3d(std::cos(phi), std::sin(phi) * std::cos(th[1]),
                         std::sin(phi) * std::sin(th[1]));
  };
  double T = 0.5 * m.abduction_inertia * theta_dot[1] * theta_dot[1];
  for (int i = 0; i < m.chain.num_links(); ++i) {
    Eigen::Vector3d cp, up, cm, um;
    centre_and_direction(theta + h * theta_dot, i, &cp, &up);
    centre_and_direction(theta - h * theta_dot, i, &cm, &um);
    const double I = m.chain.masses[i] * m.chain.lengths[i] * m.chain.lengths[i] / 12;
    T += 0.5 * m.chain.masses[i] * ((cp - cm) / (2 * h)).squaredNorm() +
         0.5 * I * ((up - um) / (2 * h)).squaredNorm();
  }
  return T;
}

// Checks a task-space model at (theta, theta_dot) against independent truths: r and J against
// the plant's r (central differences), Jdot qd against the second difference of r along the
// straight path theta + t theta_dot (on which theta'' = 0, so r'' = Jdot qd) and against the
// difference of J along it, M against the kinetic energy by hand (polarisation), G against
// central differences of the potential energy, V qd against Lagrange's equations with
// differences of M.
void CheckModel(const TaskSpaceModel& model, const DofVector& theta, const DofVector& theta_dot,
                const std::function<double(const DofVector&)>& radius,
                const std::function<double(const DofVector&, const DofVector&)>& kinetic,
                const std::function<double(const DofVector&)>& potential) {
  const int n = model.num_dofs();
  TaskSpaceTerms t;
  model.Compute(theta, theta_dot, &t);
  REQUIRE(t.mass.rows() == n);
  REQUIRE(t.jacobian.size() == n);
  CHECK(t.r == Approx(radius(theta)).epsilon(1e-12));
  auto unit = [n](int i) {
    DofVector e = DofVector::Zero(n);
    e[i] = 1;
    return e;
  };
  const double h = 1e-6;
  for (int i = 0; i < n; ++i) {
    const double fd = (radius(theta + h * unit(i)) - radius(theta - h * unit(i))) / (2 * h);
    CHECK(t.jacobian[i] == Approx(fd).margin(1e-8));
  }
  // r'' on theta(t) = theta + t theta_dot.
  const double h2 = 1e-4;
  const double r_ddot =
      (radius(theta + h2 * theta_dot) - 2 * radius(theta) + radius(theta - h2 * theta_dot)) /
      (h2 * h2);
  const double scale = theta_dot.squaredNorm() * 0.1;  // |qd|^2 * (a finger length)
  CHECK(t.jacobian_dot_qd == Approx(r_ddot).margin(1e-5 * scale));
  TaskSpaceTerms tp, tm;
  model.Compute(theta + h2 * theta_dot, theta_dot, &tp);
  model.Compute(theta - h2 * theta_dot, theta_dot, &tm);
  CHECK(t.jacobian_dot_qd ==
        Approx((tp.jacobian - tm.jacobian).dot(theta_dot) / (2 * h2)).margin(1e-6 * scale));
  CHECK(std::abs(t.jacobian_dot_qd) > 1e-3 * scale);  // not a trivial case
  // M by polarisation: 2 T(e_i) = M_ii, T(e_i + e_j) - T(e_i) - T(e_j) = M_ij.
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double m_ij = i == j ? 2 * kinetic(theta, unit(i))
                                 : kinetic(theta, unit(i) + unit(j)) - kinetic(theta, unit(i)) -
                                       kinetic(theta, unit(j));
      CHECK(t.mass(i, j) == Approx(m_ij).epsilon(1e-6).margin(1e-6 * t.mass.norm()));
    }
  for (int i = 0; i < n; ++i) {
    const double g = (potential(theta + h * unit(i)) - potential(theta - h * unit(i))) / (2 * h);
    CHECK(t.gravity[i] == Approx(g).epsilon(1e-6).margin(1e-9));
  }
  // V qd = d/dt(dT/dqd) - dT/dq at theta'' = 0: c_k = sum_j M_kj' qd_j - 1/2 qd^T dM/dq_k qd.
  auto mass = [&](const DofVector& th) {
    TaskSpaceTerms tt;
    model.Compute(th, theta_dot, &tt);
    return DofMatrix(tt.mass);
  };
  const DofMatrix m_dot = (mass(theta + h * theta_dot) - mass(theta - h * theta_dot)) / (2 * h);
  for (int k = 0; k < n; ++k) {
    const DofMatrix dm_k = (mass(theta + h * unit(k)) - mass(theta - h * unit(k))) / (2 * h);
    const double c = m_dot.row(k).dot(theta_dot) - 0.5 * theta_dot.dot(dm_k * theta_dot);
    CHECK(t.coriolis[k] == Approx(c).margin(1e-6 * t.mass.norm() * theta_dot.squaredNorm()));
  }
}

// ---- Closed loops ----

struct Pulse {
  double amplitude = 0;  ///< [N]; 0: no contact force at all
  double start = 0.4;    ///< [s]
  double width = 0.3;    ///< [s]
};

struct LoopOptions {
  IsmcSettings ismc;
  bool with_posture = false;
  PostureSettings posture;
  double r_d_offset = -0.01;  ///< r_d = r(0) + this [m]
  Pulse pulse;                ///< f_s, fed to the controller, the reference model and the plant
  double duration = 1.2;      ///< [s]
  /// Called before sample k with the plant's context: may disturb its state.
  std::function<void(int k, Context* plant_context)> disturb;
};

struct Trace {
  double r0 = 0;
  std::vector<double> s, r, r_r, U;
  std::vector<Vector> q, qd;
  double max_tracking_error() const {
    double worst = 0;
    for (std::size_t k = 0; k < r.size(); ++k) worst = std::max(worst, std::abs(r[k] - r_r[k]));
    return worst;
  }
  /// max |s[k]| over from <= k < to (to < 0: to the end).
  double max_abs_s(int from = 0, int to = -1) const {
    const auto end = to < 0 ? s.end() : s.begin() + std::min<std::ptrdiff_t>(to, s.size());
    double worst = 0;
    for (auto it = s.begin() + from; it < end; ++it) worst = std::max(worst, std::abs(*it));
    return worst;
  }
};

// Plant + ISMC (+ posture, torques summed) + constant r_d + f_s pulse + VirtualReferenceModel
// with the same gains started at (r(0), 0). Entry k of the trace is read after AdvanceTo((k+1) T):
// s[k] is the controller's s of sample k (t = k T), r[k] and r_r[k] are at t = (k + 1) T.
template <class Plant, class Params>
Trace RunLoop(Params p, std::shared_ptr<const TaskSpaceModel> model, const LoopOptions& o) {
  p.contact_force_input = true;
  DiagramBuilder b;
  auto* plant = b.AddNamedSystem<Plant>("plant", p);
  const int n = model->num_dofs();
  Trace trace;
  {
    auto context = plant->CreateDefaultContext();
    trace.r0 = plant->get_output_port("r").Eval(*context)[0];
  }
  auto* ismc = b.AddNamedSystem<IsmcTaskController>("ismc", model, o.ismc);
  auto* demand = b.AddNamedSystem<Constant>("r_d", trace.r0 + o.r_d_offset, "m");
  SignalGeneratorOptions pulse;
  pulse.amplitude = o.pulse.amplitude;
  pulse.frequency = 1 / (2 * o.pulse.width);
  pulse.duty_cycle = 0.5;
  pulse.delay = o.pulse.start;
  auto* force = b.AddNamedSystem<SignalGenerator>("f_s", Waveform::kPulse, pulse, "N");
  auto* vrm = b.AddNamedSystem<VirtualReferenceModel>("vrm", o.ismc.gains, trace.r0, 0.0);
  b.Connect(*plant, "q", *ismc, "q");
  b.Connect(*plant, "qd", *ismc, "qd");
  b.Connect(*demand, "y", *ismc, "r_d");
  b.Connect(*force, "y", *ismc, "f_s");
  b.Connect(*force, "y", *plant, "contact_force");
  b.Connect(*demand, "y", *vrm, "r_d");
  b.Connect(*force, "y", *vrm, "f_s");
  PostureController* posture = nullptr;
  if (o.with_posture) {
    posture = b.AddNamedSystem<PostureController>("posture", model, o.posture);
    auto* sum = b.AddNamedSystem<Sum>("sum", "++", n);
    b.Connect(*plant, "q", *posture, "q");
    b.Connect(*plant, "qd", *posture, "qd");
    b.Connect(ismc->get_output_port("torque"), sum->get_input_port(0));
    b.Connect(posture->get_output_port("torque"), sum->get_input_port(1));
    b.Connect(sum->get_output_port(0), plant->get_input_port("torque"));
  } else {
    b.Connect(*ismc, "torque", *plant, "torque");
  }
  auto diagram = b.Build();
  SimulatorConfig config;
  config.max_step = o.ismc.period;
  Simulator sim(*diagram, nullptr, config);
  const double T = o.ismc.period;
  const int samples = static_cast<int>(std::lround(o.duration / T));
  for (int k = 0; k < samples; ++k) {
    if (o.disturb) o.disturb(k, &sim.get_mutable_context().GetMutableSubsystemContext(*plant));
    sim.AdvanceTo((k + 1) * T);
    const Context& c = sim.get_context();
    const Context& pc = c.GetSubsystemContext(*plant);
    trace.s.push_back(ismc->get_output_port("s").Eval(c.GetSubsystemContext(*ismc))[0]);
    trace.r.push_back(plant->get_output_port("r").Eval(pc)[0]);
    trace.r_r.push_back(vrm->get_output_port("r_r").Eval(c.GetSubsystemContext(*vrm))[0]);
    trace.q.push_back(plant->get_output_port("q").Eval(pc));
    trace.qd.push_back(plant->get_output_port("qd").Eval(pc));
    if (posture)
      trace.U.push_back(posture->get_output_port("U").Eval(c.GetSubsystemContext(*posture))[0]);
  }
  return trace;
}

BerulFingerParameters Frictionless(BerulFingerParameters p) {
  p.viscous = Vector();
  p.coulomb = Vector();
  p.stiction = Vector();
  return p;
}

BerulThumbParameters Frictionless(BerulThumbParameters p) {
  p.viscous.setZero();
  p.coulomb.setZero();
  p.stiction.setZero();
  return p;
}

}  // namespace

TEST_CASE("FingerTaskSpaceModel matches the plant: r, J, Jdot qd, M, G and V qd") {
  for (const BerulFingerParameters& p : {IndexFingerParameters(), RingFingerParameters()}) {
    const FingerTaskSpaceModel model(p);
    const int n = model.num_dofs();
    const berul::PlanarChain chain = Chain(p);
    auto radius = [&](const DofVector& th) { return PlantRadius<BerulFinger>(p, th); };
    auto kinetic = [&](const DofVector& th, const DofVector& thd) {
      return FingerKineticByHand(p, th, thd);
    };
    auto potential = [&](const DofVector& th) {
      return berul::PotentialEnergy(chain, Links(p, th));
    };
    for (int trial = 0; trial < 3; ++trial) {
      DofVector theta(n), theta_dot(n);
      for (int i = 0; i < n; ++i) {
        theta[i] = 0.2 + 0.35 * trial + 0.3 * i;
        theta_dot[i] = (i % 2 == 0 ? 2.0 : -3.0) + trial;
      }
      INFO("n = " << n << ", trial " << trial);
      CheckModel(model, theta, theta_dot, radius, kinetic, potential);
    }
  }
}

TEST_CASE("ThumbTaskSpaceModel matches the plant: r, J, Jdot qd, M, G and V qd") {
  BerulThumbParameters p = ThumbParameters();
  p.gravity = Eigen::Vector3d(1.0, -3.0, -9.0);  // all components, so every term is exercised
  const ThumbTaskSpaceModel model(p);
  const berul::ThumbModel truth = ThumbModelOf(p);
  auto radius = [&](const DofVector& th) { return PlantRadius<BerulThumb>(p, th); };
  auto kinetic = [&](const DofVector& th, const DofVector& thd) {
    return ThumbKineticByHand(truth, th, thd);
  };
  auto potential = [&](const DofVector& th) {
    return berul::ThumbPotentialEnergy(truth, Eigen::Vector2d(th[0], th[1]));
  };
  for (const auto& [theta, theta_dot] :
       {std::pair{Eigen::Vector2d(0.3, 0.4), Eigen::Vector2d(2.0, -1.5)},
        std::pair{Eigen::Vector2d(0.8, -0.2), Eigen::Vector2d(-1.0, 3.0)},
        std::pair{Eigen::Vector2d(1.2, 1.0), Eigen::Vector2d(0.5, 2.5)}}) {
    INFO("theta = " << theta.transpose());
    CheckModel(model, theta, theta_dot, radius, kinetic, potential);
  }
}

TEST_CASE("the task-space models refuse inconsistent parameters with their names") {
  BerulFingerParameters p = IndexFingerParameters();
  p.link_masses = Eigen::Vector3d(0.1, 0.1, 0.1);
  CHECK_THROWS_WITH(FingerTaskSpaceModel(p), Catch::Contains("FingerTaskSpaceModel"));
  p = IndexFingerParameters();
  p.coupling = Matrix::Zero(2, 1);
  CHECK_THROWS_WITH(FingerTaskSpaceModel(p), Catch::Contains("rank"));
  BerulThumbParameters t = ThumbParameters();
  t.coupling = Eigen::Vector2d(1, 1);
  CHECK_THROWS_WITH(ThumbTaskSpaceModel(t), Catch::Contains("ThumbTaskSpaceModel"));
}

namespace {

// What the tests below expect of a loop with exact estimates and no friction, from eq 7:
// with the plant's contact force f along +r and the term G_f f_s of eq 8 that f* lacks,
// M_bar s' = F_1 + d with d = f (1 - M_bar G_f), so in steady sliding F_1 = -d and
// s = delta d / (Gamma_0 - d); before any contact only the zero-order hold disturbs s.
struct SlidingExpectation {
  double plateau_low, plateau_high;  ///< s at the end of the pulse lies between these [m/s]
  double sampling;                   ///< allowance for the hold's O(T) error [m/s]
};

SlidingExpectation ExpectSliding(const IsmcSettings& s, double f, double m_bar_max) {
  const double d_high = f, d_low = f * (1 - m_bar_max * s.gains.G_f);
  REQUIRE(s.Gamma_0 > d_high);
  return {s.delta * d_low / (s.Gamma_0 - d_low), s.delta * d_high / (s.Gamma_0 - d_high),
          0.05 * s.delta};
}

// Checks a frictionless, exactly modelled loop against the expectation: s(0) = 0, s at the
// sampling level before the pulse, on the plateau at its end, never above it (lambda T <= 1:
// a monotone approach), and r within ||h||_1 max|s_continuous| of r_r.
void CheckSlidingAndTracking(const Trace& trace, const LoopOptions& o, double m_bar_max) {
  const SlidingExpectation x = ExpectSliding(o.ismc, o.pulse.amplitude, m_bar_max);
  const auto T = o.ismc.period;
  const int pulse_on = static_cast<int>(std::lround(o.pulse.start / T));
  const int pulse_off = static_cast<int>(std::lround((o.pulse.start + o.pulse.width) / T));
  const double before = trace.max_abs_s(0, pulse_on);
  const double at_end = trace.s[pulse_off - 1];
  const double s_max = trace.max_abs_s();
  // The continuous-time s of eq 20 differs from the sampled one by the rectangle rule:
  // K_i T max|e - e(0)| / 2 + G_f f T.
  double excursion = 0;
  for (double r : trace.r) excursion = std::max(excursion, std::abs(r - trace.r[0]));
  const double s_continuous = x.plateau_high + x.sampling + o.ismc.gains.K_i * T * excursion / 2 +
                              o.ismc.gains.G_f * o.pulse.amplitude * T;
  const double gain = SlidingToTrackingGain(o.ismc.gains.K_s, o.ismc.gains.K_i);
  const double error = trace.max_tracking_error();
  INFO("max|s| = " << s_max << " m/s (before contact " << before << "), plateau " << at_end
                   << " in [" << x.plateau_low << ", " << x.plateau_high
                   << "], max|r - r_r| = " << error << " m <= " << 1.1 * gain * s_continuous);
  CHECK(trace.s[0] == 0.0);
  CHECK(before < x.sampling);
  CHECK(at_end >= x.plateau_low - x.sampling);
  CHECK(at_end <= x.plateau_high + x.sampling);
  CHECK(s_max <= x.plateau_high + x.sampling);
  CHECK(error <= 1.1 * gain * s_continuous);
  // Not trivial: r moved by at least half the demanded step.
  CHECK(excursion > 0.5 * std::abs(o.r_d_offset));
}

// The largest task-space mass of the true model at the configurations of a trace.
double MaxTaskMass(const TaskSpaceModel& truth, const Trace& trace) {
  double m_bar = 0;
  for (const Vector& q : trace.q) {
    TaskSpaceTerms t;
    truth.Compute(q, DofVector::Zero(q.size()), &t);
    m_bar = std::max(m_bar, ProjectToTaskSpace(t).m_bar);
  }
  return m_bar;
}

}  // namespace

TEST_CASE("ring finger, exact model, no friction: s slides from t = 0 and r follows r_r") {
  BerulFingerParameters p = Frictionless(RingFingerParameters());
  p.theta0 = Vector::Constant(1, 0.1);
  const auto model = std::make_shared<FingerTaskSpaceModel>(p);
  LoopOptions o;
  o.ismc = RingFingerIsmcSettings();
  o.pulse.amplitude = 0.1;  // N: 0.023 V of the paper's sensor
  const Trace trace = RunLoop<BerulFinger>(p, model, o);
  CheckSlidingAndTracking(trace, o, MaxTaskMass(*model, trace));
  // The hold's effect on s is O(T): half the period, half of it (the boundary-layer rate
  // Gamma_0 / (M_bar delta) does not depend on T).
  LoopOptions half = o;
  half.ismc.period = kPeriod / 2;
  half.duration = o.pulse.start;
  const Trace fine = RunLoop<BerulFinger>(p, model, half);
  const double ratio = trace.max_abs_s(0, 400) / fine.max_abs_s();
  INFO("max|s| before contact: " << trace.max_abs_s(0, 400) << " m/s at T, " << fine.max_abs_s()
                                 << " at T/2");
  CHECK(ratio > 1.5);
  CHECK(ratio < 2.6);
}

TEST_CASE("index finger with posture, exact model, no friction: s slides and r follows r_r") {
  BerulFingerParameters p = Frictionless(IndexFingerParameters());
  p.theta0 = Eigen::Vector2d(0.6, 1.0);
  const auto model = std::make_shared<FingerTaskSpaceModel>(p);
  LoopOptions o;
  o.ismc = IndexFingerIsmcSettings();
  o.with_posture = true;  // needed: the task controller leaves gravity in the null space
  o.posture = IndexFingerPostureSettings();
  o.r_d_offset = -0.005;
  o.pulse.amplitude = 0.1;
  const Trace trace = RunLoop<BerulFinger>(p, model, o);
  CheckSlidingAndTracking(trace, o, MaxTaskMass(*model, trace));
}

TEST_CASE("thumb with posture, exact model, no friction: s slides and r follows r_r") {
  BerulThumbParameters p = Frictionless(ThumbParameters());
  p.theta0 = Eigen::Vector2d(0.6, 0.4);
  const auto model = std::make_shared<ThumbTaskSpaceModel>(p);
  LoopOptions o;
  o.ismc = ThumbIsmcSettings();
  o.with_posture = true;
  o.posture = ThumbPostureSettings();
  o.r_d_offset = -0.005;
  o.pulse.amplitude = 0.1;
  const Trace trace = RunLoop<BerulThumb>(p, model, o);
  CheckSlidingAndTracking(trace, o, MaxTaskMass(*model, trace));
}

namespace {

// The unmodelled task force of eq 26 for a one-dof finger with estimates `scale` times the truth
// (N-hat = N: no posture terms), over theta_range at speeds up to theta_dot_max and |f*| up to
// f_star_max, from the plant's functions: |(1 - scale)(M_bar f* + V_bar r' + G_bar)| + D_f / |J|
// with D_f = Fs + b theta_dot_max the friction's largest value. Also the smallest M_bar there.
struct DisturbanceBound {
  double d_max = 0;
  double m_bar_min = kInfinity;
};

DisturbanceBound RingDisturbanceBound(const BerulFingerParameters& p, double scale, double theta_lo,
                                      double theta_hi, double theta_dot_max, double f_star_max) {
  const berul::PlanarChain chain = Chain(p);
  const berul::JointVector offset = Links(p, DofVector::Zero(1));
  auto jacobian = [&](double theta) {
    const berul::JointVector q = Links(p, DofVector::Constant(1, theta));
    return (p.coupling.transpose() * berul::CylindricalRadius(berul::FingertipPosition(chain, q),
                                                              berul::FingertipJacobian(chain, q),
                                                              p.object_center)
                                         .jacobian)[0];
  };
  DisturbanceBound out;
  for (double theta = theta_lo; theta <= theta_hi; theta += 0.005) {
    const berul::ReducedDynamics dyn =
        berul::ReduceDynamics(chain, p.coupling, offset, DofVector::Constant(1, theta),
                              DofVector::Constant(1, theta_dot_max));
    const double J = jacobian(theta), h = 1e-6;
    const double dJ = (jacobian(theta + h) - jacobian(theta - h)) / (2 * h);
    const double m_bar = dyn.mass(0, 0) / (J * J);
    // One dof: V_bar r' = (V qd) / J - M_bar Jdot qd with Jdot qd = dJ/dtheta theta'^2.
    const double v_bar =
        std::abs(dyn.coriolis[0] / J) + m_bar * std::abs(dJ) * theta_dot_max * theta_dot_max;
    const double model_error =
        (1 - scale) * (m_bar * f_star_max + v_bar + std::abs(dyn.gravity[0] / J));
    const double friction = (p.stiction[0] + p.viscous[0] * theta_dot_max) / std::abs(J);
    out.d_max = std::max(out.d_max, model_error + friction);
    out.m_bar_min = std::min(out.m_bar_min, m_bar);
  }
  return out;
}

}  // namespace

TEST_CASE("ring finger with stiction and a 30 % mass error: tracks for Gamma_0 above eq 26") {
  BerulFingerParameters p = RingFingerParameters();  // default friction: Fs = 6 mN m
  p.theta0 = Vector::Constant(1, 0.1);
  const auto estimate = std::make_shared<FingerTaskSpaceModel>(p);  // friction is not in it
  LoopOptions o;
  o.ismc = RingFingerIsmcSettings();
  o.ismc.mass_estimate_scale = 0.7;
  o.r_d_offset = -0.01;  // closes from theta = 0.1 to about 0.23 rad
  // The move: |e| <= 1 cm, |e'| and |r'| below 3 cm/s (the reference peaks at 1.6 cm/s), so
  // |f*| <= K_s 0.03 + K_i 0.012 and theta' <= 0.03 / |J|min = 0.6 rad/s; range with margin.
  const double f_star_max = o.ismc.gains.K_s * 0.03 + o.ismc.gains.K_i * 0.012;
  const DisturbanceBound bound = RingDisturbanceBound(p, 0.7, 0.05, 0.28, 0.6, f_star_max);
  // Gamma_0 twice the bound; delta for lambda T = 1 at the smallest M_bar.
  o.ismc.Gamma_0 = 2 * bound.d_max;
  o.ismc.delta = o.ismc.Gamma_0 * o.ismc.period / bound.m_bar_min;
  const Trace trace = RunLoop<BerulFinger>(p, estimate, o);
  // |s| <= delta d / (Gamma_0 - d) = delta (plus the hold's allowance), and r - r_r from it.
  const double s_bound = 1.05 * o.ismc.delta;
  const double gain = SlidingToTrackingGain(o.ismc.gains.K_s, o.ismc.gains.K_i);
  const double r_tolerance = 1.1 * gain * (s_bound + o.ismc.gains.K_i * o.ismc.period * 0.011 / 2);
  const double tracked = trace.max_tracking_error();
  double theta_lo = kInfinity, theta_hi = -kInfinity;
  for (const Vector& q : trace.q) {
    theta_lo = std::min(theta_lo, q[0]);
    theta_hi = std::max(theta_hi, q[0]);
  }
  // Gamma_0 far too small: the 30 % gravity error and stiction win, r is nowhere near r_r.
  LoopOptions weak = o;
  weak.ismc.Gamma_0 = 1e-4 * o.ismc.Gamma_0;
  const double failed_error = RunLoop<BerulFinger>(p, estimate, weak).max_tracking_error();
  INFO("d_max = " << bound.d_max << " N, Gamma_0 = " << o.ismc.Gamma_0
                  << " N, delta = " << o.ismc.delta << " m/s, max|s| = " << trace.max_abs_s()
                  << ", max|r - r_r| = " << tracked << " m <= " << r_tolerance
                  << "; Gamma_0 x 1e-4: " << failed_error << " m");
  CHECK(trace.s[0] == 0.0);
  CHECK(trace.max_abs_s() <= s_bound);
  CHECK(tracked <= r_tolerance);
  CHECK(theta_lo >= 0.05);  // the bound's range covered the motion
  CHECK(theta_hi <= 0.28);
  CHECK(failed_error > 10 * tracked);
  CHECK(failed_error > 5 * r_tolerance);
}

TEST_CASE("index finger with stiction and a 30 % mass error: Gamma_0 above eq 26 tracks") {
  // Eq 26 evaluated along the closed-loop trajectory with the true model and the friction the
  // plant applies at the sampled speeds (N-hat = N for a uniform mass error, so the posture
  // terms of eq 26 vanish): d = |0.3 (M_bar f* + V_bar r' + G_bar)| + |J_bar^T D_f(qd)|.
  BerulFingerParameters p = IndexFingerParameters();
  p.theta0 = Eigen::Vector2d(0.6, 1.0);
  const auto truth = std::make_shared<FingerTaskSpaceModel>(p);
  LoopOptions o;
  o.ismc = IndexFingerIsmcSettings();
  o.ismc.mass_estimate_scale = 0.7;
  o.with_posture = true;
  o.posture = IndexFingerPostureSettings();
  o.posture.mass_estimate_scale = 0.7;
  o.r_d_offset = -0.005;
  const Trace trace = RunLoop<BerulFinger>(p, truth, o);
  const double r_d = trace.r0 + o.r_d_offset;
  const BerulFinger plant(p);
  const auto plant_context = plant.CreateDefaultContext();
  double d_max = 0;
  for (std::size_t k = 0; k < trace.q.size(); ++k) {
    TaskSpaceTerms t;
    truth->Compute(trace.q[k], trace.qd[k], &t);
    const TaskSpaceDynamics task = ProjectToTaskSpace(t);
    const double e = t.r - r_d, e_dot = t.jacobian.dot(trace.qd[k]);
    const double f_star = -o.ismc.gains.K_s * e_dot - o.ismc.gains.K_i * e;
    double friction = 0;
    for (int i = 0; i < 2; ++i)
      friction += task.j_bar[i] *
                  berul::FrictionTorque(plant.GetFriction(*plant_context, i), trace.qd[k][i]);
    d_max = std::max(
        d_max, std::abs(0.3 * (task.m_bar * f_star + task.v_bar_r_dot + task.g_bar) + friction));
  }
  REQUIRE(o.ismc.Gamma_0 > d_max);  // eq 26 holds along the motion
  const double s_bound = o.ismc.delta * d_max / (o.ismc.Gamma_0 - d_max) + 0.05 * o.ismc.delta;
  const double gain = SlidingToTrackingGain(o.ismc.gains.K_s, o.ismc.gains.K_i);
  const double r_tolerance = 1.1 * gain * (s_bound + o.ismc.gains.K_i * o.ismc.period * 0.006 / 2);
  const double tracked = trace.max_tracking_error();
  LoopOptions weak = o;
  weak.ismc.Gamma_0 = 1e-4 * o.ismc.Gamma_0;
  const double failed_error = RunLoop<BerulFinger>(p, truth, weak).max_tracking_error();
  INFO("d_max = " << d_max << " N, max|s| = " << trace.max_abs_s() << " <= " << s_bound
                  << ", max|r - r_r| = " << tracked << " m <= " << r_tolerance
                  << "; Gamma_0 x 1e-4: " << failed_error << " m");
  CHECK(trace.max_abs_s() <= s_bound);
  CHECK(tracked <= r_tolerance);
  CHECK(failed_error > 10 * tracked);
}

TEST_CASE("the sign of F_1: after a velocity kick V_s = s^2/2 falls monotonically to the layer") {
  // Exact model, no friction: M_bar s' = F_1 between kicks (no other disturbance), so with
  // F_1 = -Gamma_0 s / (|s| + delta) V_s' = s F_1 / M_bar < 0. A kick theta' += 3 rad/s at
  // t = 0.3 s makes |s| = |J| 3 ~ 0.25 m/s >> delta; V_s must then fall at every sample until s
  // is back at the sampling level, within the reaching time: |F_1| >= Gamma_0 / 2 while
  // |s| >= delta gives |s| <= delta after 2 M_bar |s_0| / Gamma_0, then |s| decays at least at
  // the rate Gamma_0 / (2 M_bar delta).
  BerulFingerParameters p = Frictionless(RingFingerParameters());
  p.theta0 = Vector::Constant(1, 0.1);
  const auto model = std::make_shared<FingerTaskSpaceModel>(p);
  LoopOptions o;
  o.ismc = RingFingerIsmcSettings();
  o.duration = 0.6;
  const int kick = 300;
  o.disturb = [&](int k, Context* plant_context) {
    if (k == kick) plant_context->get_mutable_continuous_state()[1] += 3.0;
  };
  const Trace trace = RunLoop<BerulFinger>(p, model, o);
  const double s_kick = std::abs(trace.s[kick]);
  REQUIRE(s_kick > 10 * o.ismc.delta);
  const double m_bar_max = MaxTaskMass(*model, trace);
  const double floor = 0.05 * o.ismc.delta;
  const double reach = 2 * m_bar_max * s_kick / o.ismc.Gamma_0 + 2 * m_bar_max * o.ismc.delta /
                                                                     o.ismc.Gamma_0 *
                                                                     std::log(o.ismc.delta / floor);
  int k = kick;
  bool decreasing = true;
  while (k + 1 < static_cast<int>(trace.s.size()) && std::abs(trace.s[k]) > floor) {
    decreasing = decreasing && trace.s[k + 1] * trace.s[k + 1] < trace.s[k] * trace.s[k];
    ++k;
  }
  INFO("|s| = " << s_kick << " m/s back below " << floor << " after " << (k - kick) * o.ismc.period
                << " s (bound " << reach << " s)");
  CHECK(decreasing);  // V_s fell at every sample
  CHECK((k - kick) * o.ismc.period <= reach);
  CHECK(trace.max_abs_s(k) <= floor);  // and stays at the sampling level
}

TEST_CASE("Fact 1: with M-hat = M the task motion r(t) is the same with posture on and off") {
  // Index finger, exact model, no friction. Gravity is off here: the task controller alone
  // leaves the null space free, and under gravity it falls into a singular configuration
  // within 0.2 s (which is why the posture controller is always on elsewhere). With the
  // torques held between samples J_bar^T N^T = 0 holds only at the sample instants, so the
  // posture torque leaks into the task by O(T): measured, halving T must shrink the difference.
  BerulFingerParameters p = Frictionless(IndexFingerParameters());
  p.gravity = 0;
  p.theta0 = Eigen::Vector2d(0.6, 1.0);
  const auto model = std::make_shared<FingerTaskSpaceModel>(p);
  double difference[2] = {0, 0}, posture_moved = 0;
  for (int halving = 0; halving < 2; ++halving) {
    LoopOptions o;
    o.ismc = IndexFingerIsmcSettings();
    o.posture = IndexFingerPostureSettings();
    o.ismc.period = o.posture.period = kPeriod / (1 + halving);
    o.r_d_offset = -0.005;
    o.duration = 0.6;
    const Trace off = RunLoop<BerulFinger>(p, model, o);
    o.with_posture = true;
    const Trace on = RunLoop<BerulFinger>(p, model, o);
    for (std::size_t k = 0; k < on.r.size(); ++k) {
      difference[halving] = std::max(difference[halving], std::abs(on.r[k] - off.r[k]));
      if (halving == 0) posture_moved = std::max(posture_moved, (on.q[k] - off.q[k]).norm());
    }
  }
  INFO("max|r_on - r_off| = " << difference[0] << " m at T = 1 ms, " << difference[1]
                              << " m at 0.5 ms; posture moved q by " << posture_moved << " rad");
  CHECK(posture_moved > 0.1);   // the posture controller really changed the configuration
  CHECK(difference[0] < 2e-6);  // against a 5 mm move of r
  CHECK(difference[1] < 0.75 * difference[0]);
}

TEST_CASE("posture at a resting task: U never increases and reaches the constrained minimum") {
  // Eq 17 with r at rest (r_d = r(0), r' = 0): U' = -K_v |dU/dq B|^2 + dU/dq s_hat, so U falls
  // while s_hat stays in its boundary layer. The index finger with gravity and the default
  // friction; the paper's cost (w = 3, 3, phi = 0.45, 1.5) and K_v = 4, K_dp and K_SL scaled
  // (IndexFingerPostureSettings). Truth for the end point: the minimum of U on the curve
  // r(q) = r_d. The start keeps the path where M_bar >= 0.02 kg (towards q_0 = 0 the index
  // finger's M_bar falls to 7 g, where delta = 0.02 m/s is too thin for 1 kHz: the task loop
  // chatters there, see task_space_models.cc).
  BerulFingerParameters p = IndexFingerParameters();
  p.theta0 = Eigen::Vector2d(0.6, 1.0);
  const auto model = std::make_shared<FingerTaskSpaceModel>(p);
  LoopOptions o;
  o.ismc = IndexFingerIsmcSettings();
  o.with_posture = true;
  o.posture = IndexFingerPostureSettings();
  o.r_d_offset = 0;
  o.duration = 1.5;
  const Trace trace = RunLoop<BerulFinger>(p, model, o);
  double worst_rise = 0;
  for (std::size_t k = 1; k < trace.U.size(); ++k)
    worst_rise = std::max(worst_rise, trace.U[k] - trace.U[k - 1]);

  // The constrained minimum: trace the curve r(q) = r_d from the start in the direction in
  // which U falls (predictor along the tangent, Newton corrector along grad r), to the first
  // point where U rises again.
  const berul::PlanarChain chain = Chain(p);
  auto radius = [&](const Eigen::Vector2d& q) {
    return (berul::FingertipPosition(chain, berul::JointVector(q)) - p.object_center).norm();
  };
  auto grad_r = [&](const Eigen::Vector2d& q) {
    const double h = 1e-7;
    return Eigen::Vector2d(
        (radius(q + Eigen::Vector2d(h, 0)) - radius(q - Eigen::Vector2d(h, 0))) / (2 * h),
        (radius(q + Eigen::Vector2d(0, h)) - radius(q - Eigen::Vector2d(0, h))) / (2 * h));
  };
  const Eigen::Vector2d w(3, 3), phi(0.45, 1.5);
  auto cost = [&](const Eigen::Vector2d& q) { return w.dot((q - phi).cwiseAbs2()); };
  const double r_d = trace.r0;
  Eigen::Vector2d q_min = p.theta0;
  Eigen::Vector2d g = grad_r(q_min);
  Eigen::Vector2d tangent(-g[1], g[0]);
  tangent.normalize();
  if (tangent.dot(w.cwiseProduct(q_min - phi)) > 0) tangent = -tangent;  // downhill in U
  for (int step = 0; step < 5000; ++step) {
    Eigen::Vector2d q = q_min + 1e-3 * tangent;
    for (int it = 0; it < 20; ++it) {
      g = grad_r(q);
      q -= (radius(q) - r_d) * g / g.squaredNorm();
    }
    if (cost(q) >= cost(q_min)) break;
    tangent = (q - q_min).normalized();
    q_min = q;
  }
  const double best_u = cost(q_min);
  const Vector& q_end = trace.q.back();
  const double u_end = trace.U.back();
  // The task stayed at r_r = r_d within what eq 20 allows for the sliding variable measured.
  double r_error = 0;
  for (const Vector& q : trace.q) r_error = std::max(r_error, std::abs(radius(q) - r_d));
  INFO("U " << trace.U[0] << " -> " << u_end << " (constrained minimum " << best_u << " at "
            << q_min.transpose() << "), q_end " << q_end.transpose() << ", largest rise "
            << worst_rise << ", max|r - r_d| " << r_error << ", max|s| " << trace.max_abs_s());
  CHECK(worst_rise <= 1e-6 * trace.U[0]);  // U never increases (to rounding)
  CHECK(r_error <= 1.1 * SlidingToTrackingGain(o.ismc.gains.K_s, o.ismc.gains.K_i) *
                       (trace.max_abs_s() + 0.05 * o.ismc.delta));
  CHECK(u_end <= best_u + 0.02 * (trace.U[0] - best_u));
  CHECK((q_end - q_min).norm() < 0.02);
}
