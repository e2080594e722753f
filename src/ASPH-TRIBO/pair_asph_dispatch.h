/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: the choice of the vectorised pair loop of pair_style asph
   (pair_asph_loop.h) by instruction set, and the call of the chosen one.
------------------------------------------------------------------------- */

#ifndef ASPHTRIBO_PAIR_ASPH_DISPATCH_H
#define ASPHTRIBO_PAIR_ASPH_DISPATCH_H

#include "pair_asph_loop.h"

#include <string>

namespace asphtribo {
namespace pairloop {

  // the vectorised loop (pair_asph_loop.h) compiled for AVX-512, AVX2 + FMA and the
  // baseline (pair_style asph keyword isa). find_cluster_loop: the loop's id for "auto"
  // (the widest that this CPU and build run), "avx512", "avx2" or "baseline";
  // LOOP_UNSUPPORTED for a loop that the CPU lacks or the build has not compiled,
  // LOOP_UNKNOWN for any other name.
  enum { LOOP_BASELINE = 0, LOOP_AVX2 = 1, LOOP_AVX512 = 2, NLOOPS = 3 };
  enum { LOOP_UNKNOWN = -1, LOOP_UNSUPPORTED = -2 };
  int find_cluster_loop(const std::string &isa);
  // the same for a given set of loops that run (bit k: loop id k), and that set here
  int find_cluster_loop(const std::string &isa, unsigned runnable);
  unsigned runnable_loops();
  const char *cluster_loop_name(int loop);    // "avx512", "avx2" or "baseline"

  // which compiled loop to run: isa, an id from find_cluster_loop; newton: newton_pair
  // (each owned-ghost pair on one rank only); paper: the printed form of the artificial
  // viscosity, else the dissipative one; virial: also the per-pair virial (accumulators
  // AV); mixed: the per-pair arithmetic in float (Setup::cdataf), the sums in double
  // (drho, du and L after float partial sums)
  struct LoopVariant {
    int isa = LOOP_BASELINE;
    bool newton = false, paper = false, virial = false, mixed = false;
  };

  // run that loop over the owned clusters [lo, hi)
  void run_cluster_loop(const LoopVariant &v, const Setup &s, int lo, int hi, double *acc,
                        Counts &cnt);

}    // namespace pairloop
}    // namespace asphtribo

#endif
