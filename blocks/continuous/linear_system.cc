#include "blocks/continuous/linear_system.h"

#include <string>

namespace handsim {

namespace {

std::string Shape(const Matrix& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

void RequireShape(const char* name, const Matrix& m, Eigen::Index rows, Eigen::Index cols,
                  const std::string& why) {
  if (m.rows() != rows || m.cols() != cols)
    throw DiagramError(std::string("LinearSystem: matrix ") + name + " must be " +
                       std::to_string(rows) + "x" + std::to_string(cols) + " (" + why +
                       "), but is " + Shape(m));
}

void RequireFinite(const char* name, const Matrix& m) {
  if (!m.allFinite())
    throw DiagramError(std::string("LinearSystem: matrix ") + name +
                       " has a non-finite entry; every entry must be a finite number");
}

}  // namespace

LinearSystem::LinearSystem(const Matrix& A, const Matrix& B, const Matrix& C, const Matrix& D,
                           const Vector& initial_state)
    : num_states_(static_cast<int>(A.rows())),
      num_inputs_(static_cast<int>(B.cols())),
      num_outputs_(static_cast<int>(C.rows())),
      feedthrough_(!D.isZero(0.0)) {
  // Parameters cannot be empty, so every dimension must be at least 1.
  if (A.rows() < 1 || A.rows() != A.cols())
    throw DiagramError("LinearSystem: matrix A must be square and at least 1x1, but is " +
                       Shape(A));
  if (B.cols() < 1)
    throw DiagramError(
        "LinearSystem: matrix B must have at least one column (one per input), but is " + Shape(B) +
        "; give a zero column for an autonomous system");
  RequireShape("B", B, A.rows(), B.cols(), "as many rows as A");
  if (C.rows() < 1)
    throw DiagramError(
        "LinearSystem: matrix C must have at least one row (one per output), but is " + Shape(C));
  RequireShape("C", C, C.rows(), A.cols(), "as many columns as A");
  RequireShape("D", D, C.rows(), B.cols(), "rows of C by columns of B");
  RequireFinite("A", A);
  RequireFinite("B", B);
  RequireFinite("C", C);
  RequireFinite("D", D);
  if (initial_state.size() != 0 && initial_state.size() != A.rows())
    throw DiagramError("LinearSystem: initial_state has " + std::to_string(initial_state.size()) +
                       " elements, but A is " + Shape(A) + " (n = " + std::to_string(A.rows()) +
                       " states; pass an empty vector for x(0) = 0)");

  // The unit strings assume dimensionless signals; entries of mixed units cannot share one.
  a_ = DeclareNumericParameter(
      {"A", A, "1/s", -kInfinity, kInfinity, "state matrix of x' = A x + B u"});
  b_ = DeclareNumericParameter(
      {"B", B, "1/s", -kInfinity, kInfinity, "input matrix of x' = A x + B u"});
  c_ = DeclareNumericParameter(
      {"C", C, "1", -kInfinity, kInfinity, "output matrix of y = C x + D u"});
  if (feedthrough_) {
    d_ = DeclareNumericParameter(
        {"D", D, "1", -kInfinity, kInfinity, "feedthrough matrix of y = C x + D u"});
  } else {
    d_ = DeclareNumericParameter({"D", D, "1", 0.0, 0.0,
                                  "feedthrough matrix of y = C x + D u; zero when built, and so "
                                  "held at zero: the output is declared independent of u"});
  }

  DeclareVectorInputPort("u", num_inputs_);
  DeclareContinuousState(initial_state.size() == 0 ? Vector(Vector::Zero(num_states_))
                                                   : initial_state);
  DeclareVectorOutputPort("y", num_outputs_, &LinearSystem::CalcOutput,
                          feedthrough_ ? DependsOn::AllInputs() : DependsOn::NoInputs());
  DeclareTimeDerivativesJacobian(&LinearSystem::CalcJacobian);
}

// The products go straight into the destination views (noalias): no temporary, no allocation.
void LinearSystem::DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const {
  derivatives.noalias() = context.get_numeric_parameter_matrix(a_) * context.get_continuous_state();
  derivatives.noalias() +=
      context.get_numeric_parameter_matrix(b_) * EvalVectorInput(context, InputPortIndex{0});
}

void LinearSystem::CalcOutput(const Context& context, VectorView y) const {
  y.noalias() = context.get_numeric_parameter_matrix(c_) * context.get_continuous_state();
  // Without feedthrough the input must not be read: the output was declared independent of it.
  if (feedthrough_)
    y.noalias() +=
        context.get_numeric_parameter_matrix(d_) * EvalVectorInput(context, InputPortIndex{0});
}

void LinearSystem::CalcJacobian(const Context& context, Eigen::Ref<Matrix> jacobian) const {
  jacobian = context.get_numeric_parameter_matrix(a_);
}

}  // namespace handsim
