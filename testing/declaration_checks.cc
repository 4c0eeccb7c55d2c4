#include "testing/declaration_checks.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "framework/internal/leaf_system_attorney.h"

namespace handsim::testing {
namespace {

void RequireOwnContext(const LeafSystem& leaf, const Context& context, const char* check) {
  if (&context.system() != &leaf || !context.is_root())
    throw DiagramError(std::string(check) + ": the context is not a root context of '" +
                       leaf.name() + "' (make one with its CreateDefaultContext())");
}

// "" when a and b are equal bit for bit; else the first difference, "[i] a -> b".
std::string FirstDifference(const Vector& a, const Vector& b) {
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i]))) continue;
    std::ostringstream text;
    text.precision(17);
    text << "[" << i << "] " << a[i] << " -> " << b[i];
    return text.str();
  }
  return "";
}

}  // namespace

JacobianComparison CompareJacobianWithFiniteDifferences(const LeafSystem& leaf,
                                                        const Context& context,
                                                        double relative_step) {
  constexpr const char* kCheck = "CompareJacobianWithFiniteDifferences";
  RequireOwnContext(leaf, context, kCheck);
  const JacobianCalc& jacobian = LeafSystemAttorney::jacobian_calc(leaf);
  const int n = leaf.num_continuous_states();
  if (n == 0 || !jacobian)
    throw DiagramError(std::string(kCheck) + ": '" + leaf.name() +
                       "' declares no Jacobian (DeclareTimeDerivativesJacobian) or has no "
                       "continuous state");
  if (!(relative_step > 0) || !std::isfinite(relative_step))
    throw DiagramError(std::string(kCheck) + ": relative_step must be a number > 0");
  JacobianComparison result;
  result.declared = Matrix::Zero(n, n);
  jacobian(context, result.declared);
  result.finite_difference.resize(n, n);
  const Vector x = context.get_continuous_state();
  auto work = context.Clone();
  Vector plus(n), minus(n), moved = x;
  for (int j = 0; j < n; ++j) {
    const double h = relative_step * std::max(1.0, std::abs(x[j]));
    moved[j] = x[j] + h;
    work->SetContinuousState(moved);
    leaf.CalcTimeDerivatives(*work, VectorView(plus.data(), n));
    moved[j] = x[j] - h;
    work->SetContinuousState(moved);
    leaf.CalcTimeDerivatives(*work, VectorView(minus.data(), n));
    moved[j] = x[j];
    // The step actually taken, (x + h) - (x - h), in floating point.
    result.finite_difference.col(j) = (plus - minus) / ((x[j] + h) - (x[j] - h));
  }
  const Matrix error = (result.declared - result.finite_difference).cwiseAbs();
  Eigen::Index row = 0, col = 0;
  result.max_error = error.maxCoeff(&row, &col);
  result.row = static_cast<int>(row);
  result.col = static_cast<int>(col);
  return result;
}

std::vector<std::string> FindBrokenDependencyDeclarations(const LeafSystem& leaf,
                                                          const Context& context,
                                                          double perturbation) {
  RequireOwnContext(leaf, context, "FindBrokenDependencyDeclarations");
  if (!(perturbation != 0) || !std::isfinite(perturbation))
    throw DiagramError("FindBrokenDependencyDeclarations: perturbation must be a number != 0");
  std::vector<std::string> broken;
  for (int p = 0; p < leaf.num_output_ports(); ++p) {
    const OutputPort& output = leaf.get_output_port(p);
    if (!output.is_vector()) continue;
    const DependsOn& deps = output.depends_on();
    const Vector before = output.Eval(context);
    auto report = [&](const std::string& what, const Context& moved) {
      const std::string difference = FirstDifference(before, Vector(output.Eval(moved)));
      if (!difference.empty())
        broken.push_back("output '" + output.name() + "' of '" + leaf.name() + "' " + what +
                         ", and changed: " + difference);
    };
    if (!deps.all()) {
      for (int j = 0; j < leaf.num_input_ports(); ++j) {
        const InputPort& input = leaf.get_input_port(j);
        const auto& names = deps.names();
        if (!input.is_vector() ||
            std::find(names.begin(), names.end(), input.name()) != names.end())
          continue;
        auto moved = context.Clone();
        Vector u = input.Eval(*moved);
        u.array() += perturbation;
        input.FixValue(moved.get(), u);
        report("is declared not to read input '" + input.name() + "', which moved", *moved);
      }
    }
    if (deps.sampled()) {
      auto later = context.Clone();
      later->SetTime(context.get_time() + std::abs(perturbation));
      report("is declared Sampled(), the time moved", *later);
      if (leaf.num_continuous_states() > 0) {
        auto moved = context.Clone();
        Vector x = context.get_continuous_state();
        x.array() += perturbation;
        moved->SetContinuousState(x);
        report("is declared Sampled(), the continuous state moved", *moved);
      }
    }
  }
  return broken;
}

}  // namespace handsim::testing
