/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: the qualifier of the functions that one pair's evaluation calls
   (asph_pair_eval.h, the exp of asph_vexp.h), and the few math functions they
   need, so that the same code can compile for another target.

   ASPH_PAIR_FN is always-inline on the host (the vectorised pair loop needs the
   whole pair inlined into its lane loop). A build for a device defines it first,
   e.g. as "__host__ __device__ inline" or KOKKOS_INLINE_FUNCTION, and, if its
   compiler lacks the GCC builtins used below, ASPH_PAIR_FABS, ASPH_PAIR_FABSF and
   ASPH_PAIR_MEMCPY. Inside these functions nothing from std:: is called.
------------------------------------------------------------------------- */

#ifndef ASPHTRIBO_ASPH_PAIR_FN_H
#define ASPHTRIBO_ASPH_PAIR_FN_H

#include <cstdint>

#ifndef ASPH_PAIR_FN
#define ASPH_PAIR_FN inline __attribute__((always_inline))
#endif
#ifndef ASPH_PAIR_FABS
#define ASPH_PAIR_FABS(x) __builtin_fabs(x)
#endif
#ifndef ASPH_PAIR_FABSF
#define ASPH_PAIR_FABSF(x) __builtin_fabsf(x)
#endif
#ifndef ASPH_PAIR_MEMCPY
#define ASPH_PAIR_MEMCPY(d, s, n) __builtin_memcpy(d, s, n)
#endif

namespace asphtribo {
namespace math {

  ASPH_PAIR_FN double abs_of(double x) { return ASPH_PAIR_FABS(x); }
  ASPH_PAIR_FN float abs_of(float x) { return ASPH_PAIR_FABSF(x); }

  // the bits of a double or float as an unsigned integer, and back (exp_nonpos's 2^k)
  ASPH_PAIR_FN std::uint64_t bits_of(double x)
  {
    std::uint64_t b;
    ASPH_PAIR_MEMCPY(&b, &x, sizeof b);
    return b;
  }
  ASPH_PAIR_FN std::uint32_t bits_of(float x)
  {
    std::uint32_t b;
    ASPH_PAIR_MEMCPY(&b, &x, sizeof b);
    return b;
  }
  ASPH_PAIR_FN double double_of(std::uint64_t b)
  {
    double x;
    ASPH_PAIR_MEMCPY(&x, &b, sizeof x);
    return x;
  }
  ASPH_PAIR_FN float float_of(std::uint32_t b)
  {
    float x;
    ASPH_PAIR_MEMCPY(&x, &b, sizeof x);
    return x;
  }

}    // namespace math
}    // namespace asphtribo

#endif
