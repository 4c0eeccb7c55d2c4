#include "framework/internal/serial_vector_kernels.h"

#include <algorithm>
#include <cmath>

namespace handsim {

namespace {

// The contiguous data and length of a serial vector.
inline double* Data(N_Vector v) { return NV_DATA_S(v); }
inline sunindextype Length(N_Vector v) { return NV_LENGTH_S(v); }

// z = a x + b y, with the library's special cases and their rounding: a (x - y) for a = -b is
// not a x + b y to the last bit, and CVODE's step-size and Newton decisions can tell.
void LinearSum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
  const sunindextype n = Length(x);
  const double *xd = Data(x), *yd = Data(y);
  double* zd = Data(z);
  auto axpy = [n](double c, const double* u, double* w) {  // w += c u
    if (c == 1.0) {
      for (sunindextype i = 0; i < n; ++i) w[i] += u[i];
    } else if (c == -1.0) {
      for (sunindextype i = 0; i < n; ++i) w[i] -= u[i];
    } else {
      for (sunindextype i = 0; i < n; ++i) w[i] += c * u[i];
    }
  };
  if (b == 1.0 && z == y) return axpy(a, xd, zd);
  if (a == 1.0 && z == x) return axpy(b, yd, zd);
  if (a == 1.0 && b == 1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + yd[i];
  } else if ((a == 1.0 && b == -1.0) || (a == -1.0 && b == 1.0)) {
    const double* plus = a == 1.0 ? xd : yd;
    const double* minus = a == 1.0 ? yd : xd;
    for (sunindextype i = 0; i < n; ++i) zd[i] = plus[i] - minus[i];
  } else if (a == 1.0 || b == 1.0) {
    const double c = a == 1.0 ? b : a;
    const double* scaled = a == 1.0 ? yd : xd;
    const double* other = a == 1.0 ? xd : yd;
    for (sunindextype i = 0; i < n; ++i) zd[i] = c * scaled[i] + other[i];
  } else if (a == -1.0 || b == -1.0) {
    const double c = a == -1.0 ? b : a;
    const double* scaled = a == -1.0 ? yd : xd;
    const double* other = a == -1.0 ? xd : yd;
    for (sunindextype i = 0; i < n; ++i) zd[i] = c * scaled[i] - other[i];
  } else if (a == b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
  } else if (a == -b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
  } else {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
  }
}

void Const(double c, N_Vector z) {
  double* zd = Data(z);
  std::fill(zd, zd + Length(z), c);
}

void Prod(N_Vector x, N_Vector y, N_Vector z) {
  const double *xd = Data(x), *yd = Data(y);
  double* zd = Data(z);
  const sunindextype n = Length(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] * yd[i];
}

void Div(N_Vector x, N_Vector y, N_Vector z) {
  const double *xd = Data(x), *yd = Data(y);
  double* zd = Data(z);
  const sunindextype n = Length(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] / yd[i];
}

void Scale(double c, N_Vector x, N_Vector z) {
  const double* xd = Data(x);
  double* zd = Data(z);
  const sunindextype n = Length(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];
}

void Abs(N_Vector x, N_Vector z) {
  const double* xd = Data(x);
  double* zd = Data(z);
  const sunindextype n = Length(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = std::abs(xd[i]);
}

void Inv(N_Vector x, N_Vector z) {
  const double* xd = Data(x);
  double* zd = Data(z);
  const sunindextype n = Length(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = 1.0 / xd[i];
}

void AddConst(N_Vector x, double b, N_Vector z) {
  const double* xd = Data(x);
  double* zd = Data(z);
  const sunindextype n = Length(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + b;
}

double WSqrSum(N_Vector x, N_Vector w) {
  const double *xd = Data(x), *wd = Data(w);
  const sunindextype n = Length(x);
  double sum = 0;
  for (sunindextype i = 0; i < n; ++i) {
    const double p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

double WrmsNorm(N_Vector x, N_Vector w) {
  return std::sqrt(WSqrSum(x, w) / static_cast<double>(Length(x)));
}

double MaxNorm(N_Vector x) {
  const double* xd = Data(x);
  const sunindextype n = Length(x);
  double m = 0;
  for (sunindextype i = 0; i < n; ++i) m = std::max(m, std::abs(xd[i]));
  return m;
}

double Min(N_Vector x) {
  const double* xd = Data(x);
  const sunindextype n = Length(x);
  double m = xd[0];
  for (sunindextype i = 1; i < n; ++i) m = std::min(m, xd[i]);
  return m;
}

// z = sum_i c_i X_i, summed in the order i = 0, 1, ... as the library does. z may be X_0 (the
// integrators pass that); if it is another X_i, every input is read before an element is written.
int LinearCombination(int nvec, double* c, N_Vector* X, N_Vector z) {
  if (nvec < 1) return -1;
  // The library's forms for one and two vectors.
  if (nvec == 1) {
    Scale(c[0], X[0], z);
    return 0;
  }
  if (nvec == 2) {
    LinearSum(c[0], X[0], c[1], X[1], z);
    return 0;
  }
  double* zd = Data(z);
  const sunindextype n = Length(z);
  bool aliased = false;
  for (int i = 1; i < nvec; ++i) aliased = aliased || Data(X[i]) == zd;
  if (aliased) {
    for (sunindextype j = 0; j < n; ++j) {
      double sum = c[0] * Data(X[0])[j];
      for (int i = 1; i < nvec; ++i) sum += c[i] * Data(X[i])[j];
      zd[j] = sum;
    }
    return 0;
  }
  const double* x0 = Data(X[0]);
  for (sunindextype j = 0; j < n; ++j) zd[j] = c[0] * x0[j];
  for (int i = 1; i < nvec; ++i) {
    const double* xi = Data(X[i]);
    const double ci = c[i];
    for (sunindextype j = 0; j < n; ++j) zd[j] += ci * xi[j];
  }
  return 0;
}

// Z_i = a_i x + Y_i.
int ScaleAddMulti(int nvec, double* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  if (nvec < 1) return -1;
  const double* xd = Data(x);
  const sunindextype n = Length(x);
  for (int i = 0; i < nvec; ++i) {
    const double* yd = Data(Y[i]);
    double* zd = Data(Z[i]);
    for (sunindextype j = 0; j < n; ++j) zd[j] = a[i] * xd[j] + yd[j];
  }
  return 0;
}

}  // namespace

void UseFastSerialKernels(N_Vector v) {
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = LinearSum;
  ops->nvconst = Const;
  ops->nvprod = Prod;
  ops->nvdiv = Div;
  ops->nvscale = Scale;
  ops->nvabs = Abs;
  ops->nvinv = Inv;
  ops->nvaddconst = AddConst;
  ops->nvwrmsnorm = WrmsNorm;
  ops->nvwsqrsumlocal = WSqrSum;
  ops->nvmaxnorm = MaxNorm;
  ops->nvmaxnormlocal = MaxNorm;
  ops->nvmin = Min;
  ops->nvminlocal = Min;
  (void)LinearCombination;
  (void)ScaleAddMulti;
}

}  // namespace handsim
