// Benchmark of plants/bullet's bolt/plate contact (paper 000's grooved bolt and keyed hole).
// It measures and compares:
//  1. the cost of one contact query, bolt against plate (Bullet GJK/EPA over the convex pieces),
//     at poses spread over the plate, and of one pressing-mode evaluation (the quasi-static
//     height solve, a few queries);
//  2. the pressing force over radial lines against paper 000's eq 20 (F_C for r >= a, the ellipse
//     (F_C / a) sqrt(r (2a - r)) at the edge, 0 centred; a = the hole's diameter), computed here
//     in a few lines, not by the analytic block: RMS and largest difference at the edge;
//  3. a short simulated insertion (cvode-bdf): a bolt held by a compliant hand (planar
//     mass-spring-damper pulling it to the hole centre), pressed with F_C, turned from 0.6 rad to
//     aligned over 0.3 s, friction from the contact wrench; it drops in once centred and aligned;
//  4. the registered diagram bolt_insertion_bullet (paper 000's strategy and compliant bolt with
//     the Bullet force) run with its defaults through the registry, next to bolt_insertion: wall
//     time, time to insertion. Last line: realtime_factor=<simulated seconds per wall second> of
//     bolt_insertion_bullet.
// Usage: bullet_contact [--csv <file>]   (the radial profiles, for plotting)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "diagrams/registry.h"
#include "diagrams/run.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"
#include "plants/bullet/bullet_bolt_contact.h"

using namespace handsim;

namespace {

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double Eq20(double r, double a, double f_c) {
  if (r >= a) return f_c;
  if (r <= 0) return 0;
  return f_c / a * std::sqrt(r * (2 * a - r));
}

// The bolt in a compliant hand: m p'' = -k p - c p' + F_xy (contact), pulled to the hole centre;
// the hand turns it about its axis from theta0 to 0 over `turn_time`.
class HeldBolt final : public LeafSystem {
 public:
  HeldBolt(const Eigen::Vector2d& p0, double theta0, double turn_time)
      : theta0_(theta0), turn_time_(turn_time) {
    DeclareVectorInputPort("wrench", 6);
    DeclareContinuousState(Eigen::Vector4d(p0.x(), p0.y(), 0, 0));
    DeclareVectorOutputPort("position", 2, &HeldBolt::Position, DependsOn::NoInputs());
    DeclareVectorOutputPort("velocity", 2, &HeldBolt::Velocity, DependsOn::NoInputs());
    DeclareVectorOutputPort("rotation", 1, &HeldBolt::Rotation, DependsOn::NoInputs());
  }
  void DoCalcTimeDerivatives(const Context& context, VectorView xdot) const override {
    const ConstVectorView x = context.get_continuous_state();
    const ConstVectorView wrench = EvalVectorInput(context, InputPortIndex{0});
    xdot.head<2>() = x.tail<2>();
    xdot.tail<2>() =
        (-kStiffness * x.head<2>() - kDamping * x.tail<2>() + wrench.head<2>()) / kMass;
  }

 private:
  static constexpr double kMass = 0.05, kStiffness = 2e4, kDamping = 44;
  void Position(const Context& c, VectorView y) const { y = c.get_continuous_state().head<2>(); }
  void Velocity(const Context& c, VectorView y) const { y = c.get_continuous_state().tail<2>(); }
  void Rotation(const Context& c, VectorView y) const {
    y[0] = theta0_ * std::max(0.0, 1 - c.get_time() / turn_time_);
  }
  double theta0_, turn_time_;
};

}  // namespace

int main(int argc, char** argv) {
  const char* csv = (argc == 3 && std::strcmp(argv[1], "--csv") == 0) ? argv[2] : nullptr;
  const BoltPlateGeometry g;
  CompliantContactParameters law;
  law.stiffness = 1e5;
  law.damping = 20;
  law.friction = 0.3;
  law.slip_speed = 1e-4;
  const double f_c = 10;
  const BoltPlateContact model(g);

  // 1. Query cost, at 2000 poses over the plate, the bolt a resting depth into it.
  std::mt19937 random(7);
  std::uniform_real_distribution<double> offset(-0.012, 0.012), turn(-M_PI, M_PI);
  std::vector<Pose> poses;
  std::vector<BoltState> states;
  for (int i = 0; i < 2000; ++i) {
    BoltState s;
    s.x = offset(random);
    s.y = offset(random);
    s.rotation = turn(random);
    states.push_back(s);
    poses.push_back(model.BoltPose(s.x, s.y, -0.2 * f_c / law.stiffness, s.rotation));
  }
  long contacts = 0;
  auto start = std::chrono::steady_clock::now();
  const int rounds = 5;
  for (int r = 0; r < rounds; ++r)
    for (const Pose& pose : poses)
      model.contact_geometry().ForEachContact(model.bolt(), pose, model.plate(), Pose(),
                                              [&](const ContactPoint&) { ++contacts; });
  const double query_us = Seconds(start) / (rounds * poses.size()) * 1e6;
  start = std::chrono::steady_clock::now();
  double sink = 0;
  for (const BoltState& s : states) sink += model.Pressed(s, f_c, law).force;
  const double pressed_us = Seconds(start) / states.size() * 1e6;
  std::printf("contact query (bolt vs %d-piece plate): %.1f us, %.1f touching piece pairs\n",
              model.contact_geometry().num_pieces(model.plate()), query_us,
              static_cast<double>(contacts) / (rounds * poses.size()));
  std::printf("pressing-mode evaluation (height solve): %.1f us (mean force %.3f N)\n", pressed_us,
              sink / states.size());

  // 2. Force profile against eq 20, eight radial lines, key aligned; a = the hole's diameter (the
  // paper's text) and a = its radius (how the analytic block reads eq 17-20).
  FILE* out = csv ? std::fopen(csv, "w") : nullptr;
  if (out) std::fprintf(out, "direction_rad,r_m,bullet_N,eq20_a_diameter_N,eq20_a_radius_N\n");
  const double as[2] = {2 * g.hole_radius, g.hole_radius};
  double sum_sq[2] = {0, 0}, largest[2] = {0, 0}, far_error[2] = {0, 0}, drop_radius = 0;
  int partial = 0;
  int edge[2] = {0, 0};
  for (int d = 0; d < 8; ++d) {
    const double angle = 2 * M_PI * d / 8 + 0.1;
    for (int i = 0; i <= 280; ++i) {
      const double r = 0.014 * i / 280;
      BoltState s;
      s.x = r * std::cos(angle);
      s.y = r * std::sin(angle);
      const double bullet = model.Pressed(s, f_c, law).force;
      if (out)
        std::fprintf(out, "%.4f,%.6g,%.9g,%.9g,%.9g\n", angle, r, bullet, Eq20(r, as[0], f_c),
                     Eq20(r, as[1], f_c));
      for (int k = 0; k < 2; ++k) {
        const double analytic = Eq20(r, as[k], f_c);
        if (r >= as[k]) far_error[k] = std::max(far_error[k], std::abs(bullet - analytic));
        if (r > 0 && r < as[k]) {
          sum_sq[k] += (bullet - analytic) * (bullet - analytic);
          largest[k] = std::max(largest[k], std::abs(bullet - analytic));
          ++edge[k];
        }
      }
      if (bullet < 0.5 * f_c) drop_radius = std::max(drop_radius, r);
      if (bullet > 0.01 * f_c && bullet < 0.99 * f_c) ++partial;
    }
  }
  if (out) std::fclose(out);
  for (int k = 0; k < 2; ++k)
    std::printf(
        "eq 20 (a = %.4g m) vs Bullet, F_C = %g N: r >= a max |diff| %.3g N; 0 < r < a "
        "RMS %.3f N (%.3f F_C), largest %.3f N\n",
        as[k], f_c, far_error[k], std::sqrt(sum_sq[k] / edge[k]),
        std::sqrt(sum_sq[k] / edge[k]) / f_c, largest[k]);
  std::printf(
      "Bullet: the aligned bolt drops in up to r = %.3g mm; %d of %d map points carry "
      "between 1 %% and 99 %% of F_C\n",
      drop_radius * 1e3, partial, 8 * 281);

  // 3. Insertion.
  DiagramBuilder b;
  auto* bolt = b.AddNamedSystem<HeldBolt>("bolt", Eigen::Vector2d(0.0015, -0.001), 0.6, 0.3);
  auto* contact =
      b.AddNamedSystem<BulletBoltContact>("contact", g, BoltContactMode::kPressingForce, law, f_c);
  b.Connect(*bolt, "position", *contact, "position");
  b.Connect(*bolt, "rotation", *contact, "rotation");
  b.Connect(*bolt, "velocity", *contact, "velocity");
  b.Connect(*contact, "wrench", *bolt, "wrench");
  auto diagram = b.Build("bullet_bolt_insertion");
  const double duration = 0.5;
  Simulator sim(*diagram);
  start = std::chrono::steady_clock::now();
  sim.AdvanceTo(duration);
  const double wall = Seconds(start);
  const Context& cc = sim.get_context().GetSubsystemContext(*contact);
  const double height = contact->get_output_port("height").Eval(cc)[0];
  // When did it drop in? A second run, checked every millisecond (not timed).
  Simulator probe(*diagram);
  double inserted_at = -1;
  for (int k = 1; k <= 500 && inserted_at < 0; ++k) {
    probe.AdvanceTo(1e-3 * k);
    const Context& pc = probe.get_context().GetSubsystemContext(*contact);
    if (contact->get_output_port("height").Eval(pc)[0] <= -g.plate_thickness)
      inserted_at = 1e-3 * k;
  }
  const SimulatorStatistics& st = sim.statistics();
  std::printf(
      "insertion: %.2f s simulated in %.3f s wall, %ld steps, %ld RHS evaluations; final "
      "tip height %.4g m; dropped in at t = %.3f s\n",
      duration, wall, st.steps, st.rhs_evaluations, height, inserted_at);

  // 4. The registered diagrams.
  double bullet_factor = 0;
  for (const char* name : {"bolt_insertion", "bolt_insertion_bullet"}) {
    const PreparedDiagram prepared(BuiltinDiagrams().Find(name));
    const RunRequest request = prepared.DefaultRequest();
    start = std::chrono::steady_clock::now();
    const RunResult result = prepared.Run(request);
    const double run_wall = Seconds(start);
    double t_done = -1;
    const std::vector<double> status = result.log.Column("status");
    for (int r = 0; r < result.log.rows() && t_done < 0; ++r)
      if (status[r] == 3) t_done = result.log.times[r];
    std::printf(
        "%s: %s, %.1f s simulated in %.2f s wall, %ld steps, %ld RHS evaluations; time to "
        "insertion %.3f s (-1: not inserted)\n",
        name, result.ok ? "ok" : result.error.c_str(), result.t_reached, run_wall,
        result.statistics.steps, result.statistics.rhs_evaluations, t_done);
    bullet_factor = result.t_reached / run_wall;
  }
  std::printf("short insertion (section 3): realtime factor %.4g\n", duration / wall);
  std::printf("realtime_factor=%.4g\n", bullet_factor);
  return 0;
}
