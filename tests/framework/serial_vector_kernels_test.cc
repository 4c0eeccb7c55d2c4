// handsim's serial N_Vector kernels against the SUNDIALS library's own serial implementations
// (N_V*_Serial, called directly), on random vectors: the same values to the last bit for every
// operation the kernels replace, with the coefficients the library treats specially (1, -1,
// a = b, a = -b) and outputs that are also inputs.
#include "framework/internal/serial_vector_kernels.h"

#include <catch2/catch.hpp>
#include <random>
#include <vector>

namespace {

class Vectors {
 public:
  explicit Vectors(sunindextype n) {
    SUNContext_Create(nullptr, &ctx_);
    fast_ = N_VNew_Serial(n, ctx_);
    handsim::UseFastSerialKernels(fast_);
  }
  ~Vectors() {
    for (N_Vector v : made_) N_VDestroy(v);
    N_VDestroy(fast_);
    SUNContext_Free(&ctx_);
  }
  // A clone of the fast vector (it inherits the kernels), filled with values in [lo, hi].
  N_Vector Fast(double lo = -2, double hi = 2) { return Fill(N_VClone(fast_), lo, hi); }
  // The same values in a vector with the library's operations.
  N_Vector Library(N_Vector like) {
    N_Vector v = N_VNew_Serial(NV_LENGTH_S(like), ctx_);
    made_.push_back(v);
    std::copy(NV_DATA_S(like), NV_DATA_S(like) + NV_LENGTH_S(like), NV_DATA_S(v));
    return v;
  }

 private:
  N_Vector Fill(N_Vector v, double lo, double hi) {
    made_.push_back(v);
    std::uniform_real_distribution<double> u(lo, hi);
    for (sunindextype i = 0; i < NV_LENGTH_S(v); ++i) NV_DATA_S(v)[i] = u(rng_);
    return v;
  }
  SUNContext ctx_ = nullptr;
  N_Vector fast_ = nullptr;
  std::vector<N_Vector> made_;
  std::mt19937 rng_{7};
};

void CheckSame(N_Vector fast, N_Vector library) {
  REQUIRE(NV_LENGTH_S(fast) == NV_LENGTH_S(library));
  for (sunindextype i = 0; i < NV_LENGTH_S(fast); ++i)
    CHECK(NV_DATA_S(fast)[i] == NV_DATA_S(library)[i]);  // to the last bit
}

}  // namespace

TEST_CASE("the fast serial kernels compute what the SUNDIALS serial vector operations compute") {
  for (const sunindextype n : {1, 7, 33}) {
    INFO("length " << n);
    Vectors v(n);
    N_Vector x = v.Fast(), y = v.Fast(), z = v.Fast();
    N_Vector w = v.Fast(0.5, 3);  // positive weights and divisors
    N_Vector lx = v.Library(x), ly = v.Library(y), lz = v.Library(z), lw = v.Library(w);

    const double coefficients[][2] = {{0.3, -1.7}, {1, 1},    {1, -1},   {-1, 1},    {1, 0.7},
                                      {0.7, 1},    {-1, 0.7}, {0.7, -1}, {0.6, 0.6}, {0.6, -0.6}};
    for (const auto& ab : coefficients) {
      INFO("a = " << ab[0] << ", b = " << ab[1]);
      N_VLinearSum(ab[0], x, ab[1], y, z);
      N_VLinearSum_Serial(ab[0], lx, ab[1], ly, lz);
      CheckSame(z, lz);
      // Into an input: z = y (with b = 1 the library adds in place), z = x.
      N_Vector y2 = v.Fast(), x2 = v.Fast();
      N_Vector ly2 = v.Library(y2), lx2 = v.Library(x2);
      N_VLinearSum(ab[0], x, ab[1], y2, y2);
      N_VLinearSum_Serial(ab[0], lx, ab[1], ly2, ly2);
      CheckSame(y2, ly2);
      N_VLinearSum(ab[0], x2, ab[1], y, x2);
      N_VLinearSum_Serial(ab[0], lx2, ab[1], ly, lx2);
      CheckSame(x2, lx2);
    }
    N_VScale(2.5, x, z);
    N_VScale_Serial(2.5, lx, lz);
    CheckSame(z, lz);
    N_VProd(x, y, z);
    N_VProd_Serial(lx, ly, lz);
    CheckSame(z, lz);
    N_VDiv(x, w, z);
    N_VDiv_Serial(lx, lw, lz);
    CheckSame(z, lz);
    N_VAbs(x, z);
    N_VAbs_Serial(lx, lz);
    CheckSame(z, lz);
    N_VInv(w, z);
    N_VInv_Serial(lw, lz);
    CheckSame(z, lz);
    N_VAddConst(x, -0.25, z);
    N_VAddConst_Serial(lx, -0.25, lz);
    CheckSame(z, lz);
    N_VConst(4.0, z);
    N_VConst_Serial(4.0, lz);
    CheckSame(z, lz);

    CHECK(N_VWrmsNorm(x, w) == N_VWrmsNorm_Serial(lx, lw));
    CHECK(N_VWSqrSumLocal(x, w) == N_VWSqrSumLocal_Serial(lx, lw));
    CHECK(N_VMaxNorm(x) == N_VMaxNorm_Serial(lx));
    CHECK(N_VMin(x) == N_VMin_Serial(lx));

    // A stage sum as the Runge-Kutta steppers form it: z = sum c_i X_i, also with z = X_0.
    for (const int nvec : {1, 2, 3, 5}) {
      INFO(nvec << " vectors");
      std::vector<N_Vector> X, LX;
      std::vector<double> c;
      for (int i = 0; i < nvec; ++i) {
        X.push_back(v.Fast());
        LX.push_back(v.Library(X.back()));
        c.push_back(i == 0 ? 1.0 : 0.5 - 0.3 * i);  // c_0 = 1: the library's in-place sum
      }
      REQUIRE(N_VLinearCombination(nvec, c.data(), X.data(), z) == 0);
      REQUIRE(N_VLinearCombination_Serial(nvec, c.data(), LX.data(), lz) == 0);
      CheckSame(z, lz);
      REQUIRE(N_VLinearCombination(nvec, c.data(), X.data(), X[0]) == 0);
      REQUIRE(N_VLinearCombination_Serial(nvec, c.data(), LX.data(), LX[0]) == 0);
      CheckSame(X[0], LX[0]);
    }
    // Z_i = a_i x + Y_i.
    std::vector<N_Vector> Y{v.Fast(), v.Fast()}, Z{v.Fast(), v.Fast()};
    std::vector<N_Vector> LY{v.Library(Y[0]), v.Library(Y[1])},
        LZ{v.Library(Z[0]), v.Library(Z[1])};
    double a[] = {1.5, -0.5};
    REQUIRE(N_VScaleAddMulti(2, a, x, Y.data(), Z.data()) == 0);
    REQUIRE(N_VScaleAddMulti_Serial(2, a, lx, LY.data(), LZ.data()) == 0);
    CheckSame(Z[0], LZ[0]);
    CheckSame(Z[1], LZ[1]);
  }
}
