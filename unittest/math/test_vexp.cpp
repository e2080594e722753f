// Unit tests of exp_nonpos (asph_vexp.h), the vectorisable exp of the pair loop.
// Each test states the bug it catches.

#include "asph_vexp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using asphtribo::math::exp_nonpos;

namespace {

// |got - want| in ulps of T at want (T = double, or float for the float exp)
template <typename T> double ulps(T got, double want)
{
  const T w = (T) want;
  const double ulp = (double) std::nextafter(w, (T) INFINITY) - (double) w;
  return std::fabs((double) got - want) / ulp;
}

// the largest error over random points of [lo, 0] and of the kernel's [-14, 0]
template <typename T> double worst_ulps(unsigned seed, T lo)
{
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<T> wide(lo, T(0)), kernel(T(-14), T(0));
  double worst = 0.0;
  for (int n = 0; n < 400000; ++n) {
    const T x = n % 2 ? wide(gen) : kernel(gen);
    worst = std::fmax(worst, ulps(exp_nonpos(x), std::exp((double) x)));
  }
  return worst;
}

}    // namespace

// Catches a wrong polynomial coefficient, a missing low part of ln 2, or a rounding
// of k that leaves |r| > ln2/2 (each gives errors of many ulp somewhere in the range).
TEST(VectorExp, WithinThreeUlpOnTheWholeRange)
{
  EXPECT_LE(worst_ulps(12345u, -708.0), 3.0);
}

// Catches an off-by-one in the exponent bias (2^(k+1) or 2^(k-1): a factor 2) and a
// wrong branch at the ends of the range.
TEST(VectorExp, ExactPointsAndClamp)
{
  EXPECT_EQ(exp_nonpos(0.0), 1.0);
  EXPECT_EQ(exp_nonpos(-0.0), 1.0);
  for (int k = 1; k <= 1021; ++k) {    // near 2^-k: every exponent the bias makes
    const double x = -k * std::log(2.0);
    EXPECT_LE(ulps(exp_nonpos(x), std::exp(x)), 3.0) << k;
    EXPECT_NEAR(exp_nonpos(x) / std::ldexp(1.0, -k), 1.0, 1e-12) << k;
  }
  EXPECT_LE(ulps(exp_nonpos(-708.0), std::exp(-708.0)), 3.0);
  EXPECT_EQ(exp_nonpos(-800.0), exp_nonpos(-708.0));    // clamped, not 0 or garbage
  EXPECT_EQ(exp_nonpos(-1e300), exp_nonpos(-708.0));
  EXPECT_GT(exp_nonpos(-708.0), 0.0);
}

// Catches a result that depends on being vectorised (the loop below is vectorised by
// GCC at -O3; the scalar calls above are not): both must agree bit for bit.
TEST(VectorExp, VectorisedLoopEqualsScalarCalls)
{
  std::vector<double> x(1024), y(1024);
  for (int n = 0; n < 1024; ++n) x[n] = -0.0137 * n * n / 7.0;
#pragma omp simd
  for (int n = 0; n < 1024; ++n) y[n] = exp_nonpos(x[n]);
  for (int n = 0; n < 1024; n += 37) {
    volatile double xn = x[n];
    EXPECT_EQ(y[n], exp_nonpos(xn)) << n;
  }
}

// The float version (precision mixed). Catches a wrong coefficient or ln 2 split, a
// rounding of k that leaves |r| > ln2/2, and a wrong float exponent bias.
TEST(VectorExpFloat, WithinTwoUlpOnTheWholeRange)
{
  EXPECT_LE(worst_ulps(54321u, -87.0f), 2.0);
  EXPECT_EQ(exp_nonpos(0.0f), 1.0f);
  for (int k = 1; k <= 125; ++k) {    // near 2^-k: every exponent the bias makes
    const float x = -k * 0.693147180559945f;
    EXPECT_LE(ulps(exp_nonpos(x), std::exp((double) x)), 2.0) << k;
  }
  EXPECT_EQ(exp_nonpos(-1e30f), exp_nonpos(-87.0f));
  EXPECT_GT(exp_nonpos(-87.0f), 0.0f);
}
