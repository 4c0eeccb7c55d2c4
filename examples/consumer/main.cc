// Builds against an installed handsim, as a user's project would: the README's first diagram,
// exponential decay x' = -4 x from x(0) = 1 to t = 1 s, with ports found by name, the simulator's
// statistics and a logged signal written to CSV, each checked against exp(-4 t).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "blocks/continuous/integrator.h"
#include "blocks/math/gain.h"
#include "blocks/sinks/logger.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"

namespace {
int failures = 0;
void Expect(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "handsim consumer: FAILED: %s\n", what);
    ++failures;
  }
}
}  // namespace

int main() {
  using namespace handsim;
  DiagramBuilder builder;
  auto* x = builder.AddNamedSystem<Integrator>("x", Vector::Constant(1, 1.0));
  auto* decay = builder.AddNamedSystem<Gain>("decay", -4.0);
  auto* logger =
      builder.AddNamedSystem<Logger>("logger", std::vector<Logger::Input>{{"x", 1}}, 0.01);
  builder.Connect(x->get_output_port("y"), decay->get_input_port("u"));
  builder.Connect(*decay, *x);
  builder.Connect(*x, *logger);
  builder.ExportOutput(x->get_output_port(), "x");
  auto diagram = builder.Build("decay");

  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator simulator(*diagram, nullptr, config);
  simulator.AdvanceTo(1.0);
  const Context& context = simulator.get_context();

  const double x1 = diagram->get_output_port("x").Eval(context)[0];
  std::printf("handsim consumer: x(1) = %.10f, exact %.10f, %ld steps\n", x1, std::exp(-4.0),
              simulator.statistics().steps);
  Expect(std::abs(x1 - std::exp(-4.0)) < 1e-8, "x(1) = exp(-4)");
  Expect(simulator.statistics().steps > 0 &&
             simulator.statistics().rhs_evaluations >= simulator.statistics().steps,
         "statistics count the steps and right-hand sides");

  const SignalLog& log = logger->GetLog(context);
  Expect(log.rows() == 101, "a row every 10 ms from 0 to 1 s");
  const std::vector<double> xs = log.Column("x");
  double worst = 0;
  for (int r = 0; r < log.rows(); ++r)
    worst = std::max(worst, std::abs(xs[r] - std::exp(-4.0 * log.times[r])));
  Expect(worst < 1e-7, "every logged x(t) = exp(-4 t), dense output included");

  const std::filesystem::path csv =
      std::filesystem::temp_directory_path() / "handsim_consumer_decay.csv";
  logger->WriteCsv(context, csv.string());
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  int lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  Expect(header == "time,x" && lines == 101, "the CSV has the header and one line per row");
  std::filesystem::remove(csv);
  return failures == 0 ? 0 : 1;
}
