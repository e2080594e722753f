/* ----------------------------------------------------------------------
   ASPH-TRIBO: the dispatch of the vectorised pair loop (pair_asph_loop.h);
   see pair_asph_dispatch.h. The loop is compiled here three times, for
   AVX-512, AVX2 + FMA and the baseline (SSE2), and picked by the CPU's
   features (__builtin_cpu_supports), not by its model name, which virtual
   machines often do not report.
------------------------------------------------------------------------- */

#include "pair_asph_dispatch.h"

namespace asphtribo {
namespace pairloop {

  namespace {

    using LoopFn = void (*)(int, int, int, const Setup &, int, int, double *, Counts &);

    template <int NEWTON, int PAPER, typename T, int R, bool PICK>
    inline __attribute__((always_inline)) void loop_body(int virial, const Setup &s, int lo,
                                                         int hi, double *acc, Counts &cnt)
    {
      if (virial)
        cluster_loop<NEWTON, PAPER, true, T, R, PICK>(s, lo, hi, acc, cnt);
      else
        cluster_loop<NEWTON, PAPER, false, T, R, PICK>(s, lo, hi, acc, cnt);
    }

    // T: double, or float for precision mixed; R: i atoms per pass; PICK: the passes of
    // a j cluster picked by one test of all atoms (cluster_loop); each its own function,
    // so that each can have its own target options
#define ASPHTRIBO_LOOP_FN(NAME, ATTR, T, R, PICK)                                       \
  ATTR void NAME(int newton, int paper, int virial, const Setup &s, int lo, int hi,      \
                 double *acc, Counts &cnt)                                               \
  {                                                                                      \
    if (newton)                                                                          \
      paper ? loop_body<1, 1, T, R, PICK>(virial, s, lo, hi, acc, cnt)                   \
            : loop_body<1, 0, T, R, PICK>(virial, s, lo, hi, acc, cnt);                  \
    else                                                                                 \
      paper ? loop_body<0, 1, T, R, PICK>(virial, s, lo, hi, acc, cnt)                   \
            : loop_body<0, 0, T, R, PICK>(virial, s, lo, hi, acc, cnt);                  \
  }

    ASPHTRIBO_LOOP_FN(loop_base, , double, 1, true)
    ASPHTRIBO_LOOP_FN(loop_base_mixed, , float, 1, true)
#if defined(__x86_64__) && defined(__GNUC__)
#define ASPHTRIBO_HAVE_X86_CLONES 1
    ASPHTRIBO_LOOP_FN(loop_avx2, __attribute__((target("avx2,fma"))), double, 1, true)
    ASPHTRIBO_LOOP_FN(loop_avx2_mixed, __attribute__((target("avx2,fma"))), float, 1, true)
    // (a branch per pass here, not PICK: faster on AVX-512, doc/performance.md section 5)
    ASPHTRIBO_LOOP_FN(loop_avx512, __attribute__((target("avx512f,avx2,fma"))), double, 1, false)
    // float on AVX-512: two i atoms per pass, 16 lanes, one zmm (a one-atom, 8-lane
    // float loop leaves half of each register empty); a branch per pass here too
    // (doc/performance.md sections 5 and 6)
    ASPHTRIBO_LOOP_FN(loop_avx512_mixed, __attribute__((target("avx512f,avx2,fma"))), float, 2,
                      false)
#endif

    struct Loops {
      LoopFn dbl, mixed;    // null: not compiled in this build
    };

    // by the ids of pair_asph_cluster.h (LOOP_BASELINE, LOOP_AVX2, LOOP_AVX512)
    const char *const loop_names[NLOOPS] = {"baseline", "avx2", "avx512"};
    const Loops loops[NLOOPS] = {
        {loop_base, loop_base_mixed},
#if defined(ASPHTRIBO_HAVE_X86_CLONES)
        {loop_avx2, loop_avx2_mixed},
        {loop_avx512, loop_avx512_mixed},
#else
        {nullptr, nullptr},
        {nullptr, nullptr},
#endif
    };

  }    // namespace

  // compiled here and the CPU has the instructions
  unsigned runnable_loops()
  {
    unsigned mask = 1u << LOOP_BASELINE;
#if defined(ASPHTRIBO_HAVE_X86_CLONES)
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) mask |= 1u << LOOP_AVX2;
    if (__builtin_cpu_supports("avx512f")) mask |= 1u << LOOP_AVX512;
#endif
    return mask;
  }

  int find_cluster_loop(const std::string &isa, unsigned runnable)
  {
    if (isa == "auto") {
      for (int k = NLOOPS - 1; k > 0; --k)
        if (runnable >> k & 1u) return k;
      return LOOP_BASELINE;
    }
    for (int k = 0; k < NLOOPS; ++k)
      if (isa == loop_names[k]) return runnable >> k & 1u ? k : LOOP_UNSUPPORTED;
    return LOOP_UNKNOWN;
  }

  int find_cluster_loop(const std::string &isa) { return find_cluster_loop(isa, runnable_loops()); }

  const char *cluster_loop_name(int loop)
  {
    return loop >= 0 && loop < NLOOPS ? loop_names[loop] : "none";
  }

  void run_cluster_loop(const LoopVariant &v, const Setup &s, int lo, int hi, double *acc,
                        Counts &cnt)
  {
    (v.mixed ? loops[v.isa].mixed : loops[v.isa].dbl)(v.newton, v.paper, v.virial, s, lo, hi,
                                                      acc, cnt);
  }

}    // namespace pairloop
}    // namespace asphtribo
