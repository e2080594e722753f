/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: exp(x) for x <= 0, in operations that vectorise (no calls, no branches).

   The pair kernel needs two exps per pair. glibc's vector exp (libmvec) is only
   used under -ffast-math, and a call to the scalar exp stops a loop from being
   vectorised, so the kernel uses this one: x = k ln2 + r with |r| <= ln2/2, exp(r)
   by its Taylor polynomial of degree 13 (remainder < 5e-18 relative) in Estrin's
   scheme (6 levels, not Horner's 13: a shorter longest dependency chain for the pair
   loop; its gain: doc/performance.md section 5), 2^k made by
   putting k + 1023 into the exponent field (no branches, no int conversion: the
   magic constant 1.5 * 2^52 leaves k + 1023 in the low mantissa bits).
   Inputs below -708 are clamped to -708 (exp(-708) = 3.3e-308, the kernel is then
   long since zero); inputs above 0 are not supported (the kernel never needs them).
   Accuracy (unittest/math/test_vexp.cpp): within 2.5 ulp of std::exp on [-708, 0].

   The float version (pair_style asph precision mixed) is the same construction:
   degree 7 (remainder < 6e-9 relative), magic 1.5 * 2^23, exponent bias 127, inputs
   clamped to -87; within 2 float ulp of the correctly rounded exp on [-87, 0].

   Both are ASPH_PAIR_FN (asph_pair_fn.h): the pair evaluator calls them.
------------------------------------------------------------------------- */

#ifndef ASPHTRIBO_VEXP_H
#define ASPHTRIBO_VEXP_H

#include "asph_pair_fn.h"

#include <cstdint>

namespace asphtribo {
namespace math {

  ASPH_PAIR_FN double exp_nonpos(double x)
  {
    constexpr double LOG2E = 1.4426950408889634074;
    constexpr double LN2_HI = 6.93147180369123816490e-01;    // 0x3fe62e42fee00000
    constexpr double LN2_LO = 1.90821492927058770002e-10;
    constexpr double MAGIC = 6755399441055744.0;               // 1.5 * 2^52
    x = x < -708.0 ? -708.0 : x;
    const double kd = (x * LOG2E + MAGIC) - MAGIC;    // nearest integer to x/ln2
    const double r = (x - kd * LN2_HI) - kd * LN2_LO;
    // 1 + (r + r^2 q(r)), q by Estrin's scheme (1/n! for n = 2 ... 13): six levels of
    // operations instead of Horner's 13 in a row (the pair loop's longest dependency
    // chain), the 1 and r added last for accuracy
    const double r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
    const double a23 = 0.5 + 1.6666666666666666667e-01 * r;
    const double a45 = 4.1666666666666666667e-02 + 8.3333333333333333333e-03 * r;
    const double a67 = 1.3888888888888888889e-03 + 1.9841269841269841270e-04 * r;
    const double a89 = 2.4801587301587301587e-05 + 2.7557319223985890653e-06 * r;
    const double a1011 = 2.7557319223985890653e-07 + 2.5052108385441718775e-08 * r;
    const double a1213 = 2.0876756987868098979e-09 + 1.6059043836821614599e-10 * r;
    const double b0 = a23 + a45 * r2, b1 = a67 + a89 * r2, b2 = a1011 + a1213 * r2;
    const double q = (b0 + b1 * r4) + b2 * r8;
    const double p = 1.0 + (r + r2 * q);
    // 2^kd: kd + 1023 in [1, 1023] lands in the low bits of m; << 52 moves it into
    // the exponent field and shifts the magic's own bits out
    const double m = kd + (MAGIC + 1023.0);
    return p * double_of(bits_of(m) << 52);
  }

  ASPH_PAIR_FN float exp_nonpos(float x)
  {
    constexpr float LOG2E = 1.44269504f;
    constexpr float LN2_HI = 0.693145752f;    // 0x3f317200: k LN2_HI exact for |k| < 2^8
    constexpr float LN2_LO = 1.42860677e-06f;
    constexpr float MAGIC = 12582912.0f;      // 1.5 * 2^23
    x = x < -87.0f ? -87.0f : x;
    const float kd = (x * LOG2E + MAGIC) - MAGIC;
    const float r = (x - kd * LN2_HI) - kd * LN2_LO;
    // 1 + (r + r^2 q(r)), q by Estrin's scheme (1/n! for n = 2 ... 7)
    const float r2 = r * r, r4 = r2 * r2;
    const float a23 = 0.5f + 1.66666667e-01f * r;
    const float a45 = 4.16666667e-02f + 8.33333333e-03f * r;
    const float a67 = 1.38888889e-03f + 1.98412698e-04f * r;
    const float p = 1.0f + (r + r2 * ((a23 + a45 * r2) + a67 * r4));
    // 2^kd: kd + 127 in [1, 127] in the low bits of m, << 23 into the exponent field
    const float m = kd + (MAGIC + 127.0f);
    return p * float_of(bits_of(m) << 23);
  }

}    // namespace math
}    // namespace asphtribo

#endif
