// bench/engine_overhead: what the block-diagram framework costs over a hand-written right-hand
// side. The same model -- a chain of 50 masses joined by springs and dampers (and to a wall at
// each end), each mass positioned by its own PID controller -- is simulated for 10 s with
// cvode-bdf twice: once as a handsim diagram of 202 blocks (50 x mass, set-point, error sum, PID,
// plus two walls) and once as a plain C++ function handed to CVODE with the same tolerances,
// state order and arithmetic. Both runs must take the same steps and RHS evaluations; the ratio
// of their wall times (median of 5) is the framework's overhead. Target <= 1.3, goal 1.1.
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "blocks/control/pid_controller.h"
#include "blocks/math/sum.h"
#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"
#include "framework/internal/serial_vector_kernels.h"
#include "framework/simulator.h"

namespace {

using namespace handsim;

constexpr int kMasses = 50;
constexpr double kMass = 0.5;         // [kg]
constexpr double kStiffness = 400.0;  // [N/m], each spring
constexpr double kDamping = 0.8;      // [N*s/m], each damper
constexpr double kDuration = 10.0;    // [s]
constexpr double kRtol = 1e-6, kAtol = 1e-8;

PidGains Gains() {
  PidGains g;
  g.kp = 300;
  g.ki = 600;
  g.kd = 20;
  g.tf = 0.01;
  g.u_min = -40;
  g.u_max = 40;
  g.kb = 5;
  return g;
}

double Target(int i) { return 0.02 * ((i % 5) - 2); }  // [m]

// One mass of the chain: inputs force, (x, v) of the left and right neighbours.
class ChainMass final : public LeafSystem {
 public:
  ChainMass() {
    DeclareVectorInputPort("force", 1);
    DeclareVectorInputPort("left", 2);
    DeclareVectorInputPort("right", 2);
    DeclareContinuousState(2);
    DeclareVectorOutputPort("state", 2, &ChainMass::CalcState, DependsOn::NoInputs());
    DeclareVectorOutputPort("position", 1, &ChainMass::CalcPosition, DependsOn::NoInputs());
  }
  void DoCalcTimeDerivatives(const Context& c, VectorView d) const override {
    const ConstVectorView s = c.get_continuous_state();
    const double f = EvalVectorInput(c, InputPortIndex{0})[0];
    const ConstVectorView l = EvalVectorInput(c, InputPortIndex{1});
    const ConstVectorView r = EvalVectorInput(c, InputPortIndex{2});
    d[0] = s[1];
    d[1] = (f + kStiffness * (l[0] - s[0]) + kDamping * (l[1] - s[1]) + kStiffness * (r[0] - s[0]) +
            kDamping * (r[1] - s[1])) /
           kMass;
  }

 private:
  void CalcState(const Context& c, VectorView y) const { y = c.get_continuous_state(); }
  void CalcPosition(const Context& c, VectorView y) const { y[0] = c.get_continuous_state()[0]; }
};

std::unique_ptr<Diagram> BuildChain() {
  DiagramBuilder b;
  std::vector<ChainMass*> masses;
  const PidGains gains = Gains();
  for (int i = 0; i < kMasses; ++i) {
    // Added in this order, the state is [x_i, v_i, I_i, filter_i] per mass, as in the
    // hand-written version below.
    auto* mass = b.AddNamedSystem<ChainMass>("mass" + std::to_string(i));
    auto* target = b.AddNamedSystem<Constant>("target" + std::to_string(i), Target(i), "m");
    auto* error = b.AddNamedSystem<Sum>("error" + std::to_string(i), "+-");
    auto* pid = b.AddNamedSystem<PidController>("pid" + std::to_string(i), gains);
    b.Connect(target->get_output_port(0), error->get_input_port(0));
    b.Connect(mass->get_output_port("position"), error->get_input_port(1));
    b.Connect(error->get_output_port(0), pid->get_input_port(0));
    b.Connect(pid->get_output_port(0), mass->get_input_port("force"));
    masses.push_back(mass);
  }
  auto* wall_left = b.AddNamedSystem<Constant>("wall_left", Vector::Zero(2), "m");
  auto* wall_right = b.AddNamedSystem<Constant>("wall_right", Vector::Zero(2), "m");
  for (int i = 0; i < kMasses; ++i) {
    const OutputPort& left =
        i == 0 ? wall_left->get_output_port(0) : masses[i - 1]->get_output_port("state");
    const OutputPort& right =
        i == kMasses - 1 ? wall_right->get_output_port(0) : masses[i + 1]->get_output_port("state");
    b.Connect(left, masses[i]->get_input_port("left"));
    b.Connect(right, masses[i]->get_input_port("right"));
  }
  return b.Build("chain");
}

// ---- The same model written by hand, with the blocks' arithmetic in the blocks' order ----

int HandWrittenRhs(double, N_Vector y_vec, N_Vector ydot_vec, void*) {
  const double* y = N_VGetArrayPointer(y_vec);
  double* d = N_VGetArrayPointer(ydot_vec);
  const PidGains g = Gains();
  for (int i = 0; i < kMasses; ++i) {
    const double* s = y + 4 * i;
    const double xl = i == 0 ? 0.0 : y[4 * (i - 1)], vl = i == 0 ? 0.0 : y[4 * (i - 1) + 1];
    const double xr = i == kMasses - 1 ? 0.0 : y[4 * (i + 1)];
    const double vr = i == kMasses - 1 ? 0.0 : y[4 * (i + 1) + 1];
    const double e = Target(i) - s[0];
    const double v = g.kp * e + s[2] + g.kd * (e - s[3]) / g.tf;
    const double u = std::min(std::max(v, g.u_min), g.u_max);
    d[4 * i] = s[1];
    d[4 * i + 1] = (u + kStiffness * (xl - s[0]) + kDamping * (vl - s[1]) +
                    kStiffness * (xr - s[0]) + kDamping * (vr - s[1])) /
                   kMass;
    d[4 * i + 2] = g.ki * e + g.kb * (u - v);
    d[4 * i + 3] = (e - s[3]) / g.tf;
  }
  return 0;
}

struct Run {
  double seconds;
  long steps, rhs;
  double x_last;
};

Run RunHandWritten() {
  SUNContext ctx;
  SUNContext_Create(nullptr, &ctx);
  const int n = 4 * kMasses;
  N_Vector y = N_VNew_Serial(n, ctx);
  // The vector kernels the Simulator gives its solvers (Debian's are unoptimised): the ratio
  // measures the block framework, not the vector arithmetic.
  UseFastSerialKernels(y);
  N_VConst(0.0, y);
  const auto start = std::chrono::steady_clock::now();
  void* mem = CVodeCreate(CV_BDF, ctx);
  CVodeInit(mem, HandWrittenRhs, 0.0, y);
  CVodeSStolerances(mem, kRtol, kAtol);
  CVodeSetMaxNumSteps(mem, 1000000);
  SUNMatrix A = SUNDenseMatrix(n, n, ctx);
  SUNLinearSolver LS = SUNLinSol_Dense(y, A, ctx);
  CVodeSetLinearSolver(mem, LS, A);
  CVodeSetStopTime(mem, kDuration);
  double t = 0;
  CVode(mem, kDuration, y, &t, CV_NORMAL);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  long steps = 0, nfe = 0, nfe_ls = 0;
  CVodeGetNumSteps(mem, &steps);
  CVodeGetNumRhsEvals(mem, &nfe);
  CVodeGetNumLinRhsEvals(mem, &nfe_ls);
  const double x_last = NV_Ith_S(y, 4 * (kMasses - 1));
  CVodeFree(&mem);
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  return {seconds, steps, nfe + nfe_ls, x_last};
}

Run RunHandsim(const Diagram& chain) {
  SimulatorConfig config;
  config.integrator = "cvode-bdf";
  config.rtol = kRtol;
  config.atol = kAtol;
  const auto start = std::chrono::steady_clock::now();
  Simulator sim(chain, nullptr, config);
  sim.AdvanceTo(kDuration);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const SimulatorStatistics& st = sim.statistics();
  const double x_last = sim.get_context().get_continuous_state()[4 * (kMasses - 1)];
  return {seconds, st.steps, st.rhs_evaluations, x_last};
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main() {
  const auto chain = BuildChain();
  int blocks = 0;
  for (int i = 0; i < chain->num_subsystems(); ++i) ++blocks;
  std::vector<double> t_handsim, t_hand;
  Run h{}, w{};
  for (int rep = 0; rep < 5; ++rep) {
    h = RunHandsim(*chain);
    w = RunHandWritten();
    t_handsim.push_back(h.seconds);
    t_hand.push_back(w.seconds);
  }
  const double ratio = Median(t_handsim) / Median(t_hand);
  const double per_block_ns =
      1e9 * (Median(t_handsim) - Median(t_hand)) / (static_cast<double>(h.rhs) * blocks);
  std::printf(
      "model: %d masses, %d blocks, %d states, %.0f s simulated, cvode-bdf rtol %g atol %g\n",
      kMasses, blocks, 4 * kMasses, kDuration, kRtol, kAtol);
  std::printf("handsim:      %ld steps, %ld RHS evaluations, median %.2f ms, x_last %.9f\n",
              h.steps, h.rhs, 1e3 * Median(t_handsim), h.x_last);
  std::printf("hand-written: %ld steps, %ld RHS evaluations, median %.2f ms, x_last %.9f\n",
              w.steps, w.rhs, 1e3 * Median(t_hand), w.x_last);
  std::printf("steps and RHS evaluations agree: %s\n",
              (h.steps == w.steps && h.rhs == w.rhs) ? "yes" : "NO");
  std::printf("framework cost per block evaluation: %.1f ns\n", per_block_ns);
  std::printf("overhead_ratio=%.3f\n", ratio);
  return (h.steps == w.steps && h.rhs == w.rhs) ? 0 : 1;
}
