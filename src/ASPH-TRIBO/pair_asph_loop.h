/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: the hot loop of pair_style asph, over cluster pairs.

   The physics of a pair, and what one atom's record holds, is asph_pair_eval.h:
   paireval::pair_rates is called for every lane of a vectorised pass and returns
   the pair's rates of both atoms; this file holds the cluster blocks, the
   cluster iteration, the lane masks, the passes and the sums of those rates. Atoms
   are grouped into clusters of LANES spatially close atoms of one type
   (pair_asph_cluster.h); a cluster's per-atom records are stored field by field
   (structure of arrays, LANES lanes per field), so one i atom against one j
   cluster is one pass of LANES lanes with contiguous loads and no gathers (two i
   atoms, 2 LANES lanes, in the float loop for AVX-512: cluster_loop's R), and the j-side
   sums of a cluster pair are contiguous vector adds. The physics tests
   (unittest/physics) pin it against the reference pair sum; doc/performance.md
   says what it costs.

   Which pairs: a cluster pair (A, B) is listed once (A local, B > A local, or B
   ghost). Inside it the lanes are masked: within the cutoff, the upper triangle
   of the self pair A == A, and for a ghost j with newton on a rule like that of
   LAMMPS' half/newton lists (j "above" i in x, then y, then z; LAMMPS orders z
   first), so that every pair of atoms is computed exactly once over all ranks:
   the rank of the other atom sees the pair with the opposite separation. With x
   first, most ghost clusters lie wholly above or below an owned cluster in x
   (periodic images in x and y, or a neighbour rank's columns), so the rule is
   decided per cluster pair when the list is built and tested per lane only
   where the two clusters' x ranges overlap. Masked lanes get g = 0 and
   add exact zeros: padding lanes hold a finite dummy atom far away.

   Accumulation: each thread has its own buffer in the cluster layout
   (NACC x LANES doubles per cluster, owned and ghost clusters), summed in thread
   order afterwards.
------------------------------------------------------------------------- */

#ifndef ASPHTRIBO_PAIR_ASPH_LOOP_H
#define ASPHTRIBO_PAIR_ASPH_LOOP_H

#include "asph_pair_eval.h"

#include <cmath>
#include <cstddef>
#include <cstring>
#include <type_traits>

namespace asphtribo {
namespace pairloop {

  constexpr int LANES = 8;    // atoms per cluster, the lanes of one pass (R = 1)

  // fields of a cluster block, each a row of LANES lanes: an atom's record (the fields
  // of paireval::Side, [0, NSIDE)), then its position
  enum { X = paireval::NSIDE, NF = X + 3 };
  // the accumulators per atom, by lane (paireval's rates; AV, the per-atom virial, is
  // written only by the loop with VIRIAL)
  using paireval::AF;
  using paireval::ADRHO;
  using paireval::ADU;
  using paireval::AL;
  using paireval::AV;
  using paireval::NACC;

  // field f of lane l of cluster c
  inline std::size_t at(int c, int f, int l) { return ((std::size_t) c * NF + f) * LANES + l; }
  inline std::size_t acc_at(int c, int k, int l) { return ((std::size_t) c * NACC + k) * LANES + l; }

  // lane l of the block at blk: the atom's record s (paireval::prepare_side) at x
  inline void pack_atom(double *blk, int l, const double *x, const paireval::Side<double> &s)
  {
    for (int k = 0; k < paireval::NSIDE; ++k) blk[k * LANES + l] = s.field[k];
    for (int a = 0; a < 3; ++a) blk[(X + a) * LANES + l] = x[a];
  }

  // a padding lane: paireval::pad_side, far from everything (outside every cutoff)
  inline void pack_pad(double *blk, int l)
  {
    const double far[3] = {1.0e10, 1.0e10, 1.0e10};
    pack_atom(blk, l, far, paireval::pad_side());
  }

  // the float copy of a packed block (precision mixed): every field rounded once
  inline void to_float_block(const double *blk, float *blkf)
  {
    for (int k = 0; k < NF * LANES; ++k) blkf[k] = (float) blk[k];
  }

  // the model's parameters that the loop reads: the kernel's alpha_W and eta_cut^2, the
  // artificial viscosity's alpha_Pi, beta_Pi and eps^2 (loop_model)
  struct LoopModel {
    double alpha_W, etacut2, alpha_Pi, beta_Pi, eps2;
  };

  inline LoopModel loop_model(double alpha_W, double eta_cut, double alpha_Pi, double beta_Pi,
                              double eps)
  {
    return {alpha_W, eta_cut * eta_cut, alpha_Pi, beta_Pi, eps * eps};
  }

  // what one run of the loop reads: the model and the cluster list with its blocks
  // (loop_setup, pair_asph_cluster.h)
  struct Setup : LoopModel {
    const double *cdata;     // cluster blocks, NF x LANES doubles each
    const float *cdataf;     // the same in float (precision mixed; x is read from cdata)
    const int *ctype;        // atom type of each cluster
    const int *nvalid;       // real atoms of each cluster (they come first)
    const int *first, *jc;   // CSR: j clusters of local cluster A
    const unsigned char *jrule;    // per jc entry: 1 = test the ghost rule per lane
    const double *cbox;      // per cluster: bounding box of this step, lo xyz, hi xyz
    double **cutsq;
    int nclocal;             // clusters [0, nclocal) hold owned atoms
  };

  // per lane of a pass (R = 1: lanes 0..LANES-1; R = 2: 2 LANES lanes, the second
  // LANES for the pass's second i atom): the j lane minus the i atom's offset in the pass, and that
  // offset (the self pair's triangle and the i padding are tested with these)
  alignas(64) constexpr double DLANE[2 * LANES] = {0, 1, 2, 3, 4, 5, 6, 7, -1, 0, 1, 2, 3, 4, 5, 6};
  alignas(64) constexpr double IOFF[2 * LANES] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1};

  // squared distance of the point (x0, x1, x2) from the box bx (lo xyz, hi xyz), 0 inside:
  // the loop skips an i atom whose distance from a j cluster's box is not within the
  // cutoff. (Ternaries, not std::fmax: that is a call into libm inside the loop.)
  inline double box_gap2(double x0, double x1, double x2, const double *bx)
  {
    const double d0 = x0 < bx[0] ? bx[0] - x0 : (x0 > bx[3] ? x0 - bx[3] : 0.0);
    const double d1 = x1 < bx[1] ? bx[1] - x1 : (x1 > bx[4] ? x1 - bx[4] : 0.0);
    const double d2 = x2 < bx[2] ? bx[2] - x2 : (x2 > bx[5] ? x2 - bx[5] : 0.0);
    return d0 * d0 + d1 * d1 + d2 * d2;
  }

  // p, with its value hidden from the optimiser. Given the pass loop's j bases this way,
  // GCC addresses every field and sum of a pass as base + constant; otherwise it hoists
  // the 40-odd addresses out of the pass loop, has too few registers to hold them and
  // reloads them from the stack in every pass (doc/performance.md, section 5). An empty
  // asm with a register operand: GCC and Clang, any target.
  template <typename Q> inline Q *opaque(Q *p)
  {
    asm("" : "+r"(p));
    return p;
  }

  // one lane's atom of a cluster block, for pair_rates (the accessors of
  // paireval::Fields): field k at q[k * FS]
  template <typename T, int FS> struct LaneSide : paireval::Fields<LaneSide<T, FS>, T> {
    const T *q;
    explicit LaneSide(const T *p) : q(p) {}
    ASPH_PAIR_FN T f(int k) const { return q[k * FS]; }
  };

  struct Counts {
    double cut, kernel;
    double visc;    // viscous heating rate sum_i m_i (du_i/dt)_Pi of these pairs (energy/time)
  };

  // the blocks the loop of type T reads its fields from
  template <typename T> inline const T *blocks(const Setup &s);
  template <> inline const double *blocks<double>(const Setup &s) { return s.cdata; }
  template <> inline const float *blocks<float>(const Setup &s) { return s.cdataf; }

  // the constants of the lanes of one cluster pair (A, B)
  struct ClusterPair {
    double cs;        // cutoff^2 of the two types
    double wcount;    // 2 where both atoms get the pair here, 1 (ghost j, newton off)
    bool self;        // B == A: the upper triangle only
    bool ghost;       // B holds ghost atoms
    bool rule;        // the ghost rule is tested per lane (newton on)
  };

  // the i sums that reduce_i multiplies by m_i, so that LaneSums::add_i_mi adds x, not
  // m_i x, to them: the virial, and without SHARED_FORCE (double) the force
  constexpr bool mi_in_reduce(int k, bool shared_force)
  {
    return k >= AV || (!shared_force && k < ADRHO);
  }

  // the sink of paireval::pair_rates for lane l of a pass: the i sums ib[k][l], or
  // iq[(k - ADRHO) * P] for k in [ADRHO, AV); the j sums jd[k * P], or jq[(k - ADRHO) * P];
  // the viscous heating into heat. Sums from NA on (the virial, without VIRIAL) are not kept.
  template <int NA, int P, typename T, typename TQ> struct LaneSums {
    double (&ib)[NA][P];
    int l;
    TQ *__restrict iq;
    double *__restrict jd;
    TQ *__restrict jq;
    double &heat;
    inline __attribute__((always_inline)) void add_i(int k, T x)
    {
      if (k >= ADRHO && k < AV)
        iq[(k - ADRHO) * P] += x;
      else if (k < NA)
        ib[k][l] += x;
    }
    inline __attribute__((always_inline)) void add_j(int k, T x)
    {
      if (k >= ADRHO && k < AV)
        jq[(k - ADRHO) * P] += x;
      else if (k < NA)
        jd[k * P] += x;
    }
    inline __attribute__((always_inline)) void sub_j(int k, T x)
    {
      if (k >= ADRHO && k < AV)
        jq[(k - ADRHO) * P] -= x;
      else if (k < NA)
        jd[k * P] -= x;
    }
    inline __attribute__((always_inline)) void add_heat(T x) { heat += x; }
    // m_i x (mi_in_reduce: m_i comes in reduce_i)
    static constexpr bool SHARED_FORCE = sizeof(T) < sizeof(double);
    inline __attribute__((always_inline)) void add_i_mi(int k, T mi, T x)
    {
      if (mi_in_reduce(k, SHARED_FORCE))
        add_i(k, x);
      else
        add_i(k, mi * x);
    }
  };

  // One pass: the i atom a (R = 2: atoms a, a + 1) against the P lanes of a j cluster.
  // Masks the lanes (cutoff, the self pair's triangle, the ghost rule, R = 2: an i atom
  // past na), takes every lane's rates of both atoms (paireval::pair_rates: masked lanes
  // give exact zeros) and adds them to the i sums ib / ibq and the j sums jdl / jql (sum
  // k of lane l at k * P + l; the force and the virial in double, [ADRHO, AV) in TQ).
  // i field f of lane l: isrc[f * IS + l * IL], coordinate k: ix[k * IS + l * IL];
  // j field f: jsl[f * P + l], coordinate k: jxl[k * P + l].
  template <int NEWTON, bool VIRIAL, paireval::Visc VISC, typename T, int R, typename TQ,
            int NA, int P = R * LANES>
  inline __attribute__((always_inline)) void
  lane_pass(const ClusterPair &cp, int a, int na, const double *__restrict ix,
            const T *__restrict isrc, const double *__restrict jxl, const T *__restrict jsl,
            double (&ib)[NA][P], TQ *__restrict ibq, double *__restrict jdl,
            TQ *__restrict jql, double (&lsum)[3][P], const paireval::Params<T> &prm)
  {
    constexpr int IS = R > 1 ? P : LANES, IL = R > 1 ? 1 : 0;
    const double cs = cp.cs, wcount = cp.wcount;
    const bool rule = cp.rule;
    // j's side where this rank adds it: a ghost j without newton gets nothing, its own
    // rank computes the pair again
    const T jw = (NEWTON || !cp.ghost) ? T(1.0) : T(0.0);
    // the self pair's upper triangle, compared in doubles: an int lane test
    // would make GCC pick 16 lanes (int width) for an 8-lane loop, i.e. none
    const double lmin = cp.self ? a + 0.5 : -(double) LANES;
    const double imax = na - a - 0.5;    // R > 1: lanes of an i atom past na are off
    // the lane count as a compile-time constant, so that the lane loop is vectorised
    // in every instance (doc/performance.md section 5)
    constexpr int nl = P;

#pragma omp simd
    for (int l = 0; l < nl; ++l) {
      const double xi0 = ix[l * IL], xi1 = ix[IS + l * IL], xi2 = ix[2 * IS + l * IL];
      const double xj0 = jxl[l], xj1 = jxl[P + l], xj2 = jxl[2 * P + l];
      const double x0 = xi0 - xj0, x1 = xi1 - xj1, x2 = xi2 - xj2;
      const double rsq = x0 * x0 + x1 * x1 + x2 * x2;
      // bitwise & and |, not && and ||: no branches in the loop body
      const bool above =
          (xj0 > xi0) | ((xj0 == xi0) & ((xj1 > xi1) | ((xj1 == xi1) & (xj2 >= xi2))));
      const bool m = (rsq < cs) & (DLANE[l] > lmin) & (!rule | above) &
          (R == 1 || IOFF[l] < imax);
      // (this store before pair_eval's loads: otherwise GCC sinks the loads that only a
      // kernel side within its cut uses into branches, and vectorises no lane loop
      // but AVX-512's, which has masked loads)
      lsum[0][l] += m ? wcount : 0.0;
      const T y0 = x0, y1 = x1, y2 = x2;    // the separation in T
      const LaneSide<T, IS> si(isrc + l * IL);
      const LaneSide<T, P> sj(jsl + l);
      const paireval::Terms<T> t = paireval::pair_eval<T, VISC>(m, y0, y1, y2, si, sj, prm);
      lsum[1][l] += t.kernel ? wcount : 0.0;
      LaneSums<NA, P, T, TQ> sums{ib, l, ibq + l, jdl + l, jql + l, lsum[2][l]};
      paireval::pair_rates(t, y0, y1, y2, si, sj, jw, sums);
    }
  }

  // R > 1: the fields of the i atoms of each pass of cluster A, lane by lane (atoms past
  // na are the block's padding records)
  template <int R, typename T, class IEXP, class IXP>
  inline __attribute__((always_inline)) void expand_i(const T *pat, const double *pa,
                                                      IEXP &iexp, IXP &ixp)
  {
    for (int p = 0; p < LANES / R; ++p)
      for (int h = 0; h < R; ++h) {
        for (int f = 0; f < NF; ++f)
          for (int l = 0; l < LANES; ++l) iexp[p][f][h * LANES + l] = pat[f * LANES + R * p + h];
        for (int k = 0; k < 3; ++k)
          for (int l = 0; l < LANES; ++l) ixp[p][k][h * LANES + l] = pa[(X + k) * LANES + R * p + h];
      }
  }

  // R > 1: prefetch the j cluster Bn's T block and x, which expand_j reads first
  template <typename T>
  inline __attribute__((always_inline)) void prefetch_j(const Setup &s, const T *tdata, int Bn)
  {
    const char *nt = (const char *) (tdata + (std::size_t) Bn * NF * LANES);
    for (int o = 0; o < (int) (NF * LANES * sizeof(T)); o += 64) __builtin_prefetch(nt + o);
    const char *nx = (const char *) (s.cdata + ((std::size_t) Bn * NF + X) * LANES);
    for (int o = 0; o < (int) (3 * LANES * sizeof(double)); o += 64) __builtin_prefetch(nx + o);
  }

  // R > 1: the j cluster's fields and x, R times over the lanes of a pass, and the zeroed
  // double j sums that the passes write (force and virial; [QA, NA) and [0, ADRHO)).
  // (Copies a field at a time, by memcpy: GCC turns element loops into scalar moves and
  // dst[l] = src[l % LANES] into gathers. These copies, zeroing and folds are a large share
  // of this loop's time, doc/performance.md sec. 6)
  template <int R, int NA, int QA, typename T, class JEXP, class JXP, class JT>
  inline __attribute__((always_inline)) void expand_j(const T *pbt, const double *pb,
                                                      JEXP &jexp, JXP &jxp, JT &jt)
  {
    constexpr int P = R * LANES;
    for (int f = 0; f < NF; ++f)
      for (int h = 0; h < R; ++h) std::memcpy(&jexp[f][h * LANES], pbt + f * LANES, sizeof(T) * LANES);
    for (int k = 0; k < 3; ++k)
      for (int h = 0; h < R; ++h) std::memcpy(&jxp[k][h * LANES], pb + (X + k) * LANES, sizeof(double) * LANES);
    for (int k = 0; k < NA; ++k)
      if (k < ADRHO || k >= QA) std::memset(&jt[k][0], 0, sizeof(double) * P);
  }

  // PICK: the passes of A (bit p) whose i atoms some lane of B can reach (B's box bx is
  // this step's) and, under the ghost rule, that do not lie above all of B in x: the LANES
  // atoms of A tested at once, without branches
  template <int R>
  inline __attribute__((always_inline)) unsigned
  pick_passes(const double *pa, const double *bx, double cs, bool rule)
  {
    // (B's box in locals: read through bx, GCC reloads it in the lane loop)
    const double bb[6] = {bx[0], bx[1], bx[2], bx[3], bx[4], bx[5]};
    alignas(64) double reach[LANES];
#pragma omp simd
    for (int l = 0; l < LANES; ++l) {    // (padding atoms are far from every box)
      const double xi0 = pa[X * LANES + l];
      reach[l] = (box_gap2(xi0, pa[(X + 1) * LANES + l], pa[(X + 2) * LANES + l], bb) < cs) &
              !(rule & (xi0 > bb[3]))
          ? 1.0
          : 0.0;
    }
    unsigned run = 0;
    for (int l = 0; l < LANES; ++l) run |= (unsigned) (reach[l] != 0.0) << l;
    if (R > 1) run = (run | (run >> 1)) & 0x55u;    // pass p: atoms 2p and 2p + 1
    return run;
  }

  // not PICK: whether pass p is to run (the test of pick_passes for its atoms, a branch
  // per pass)
  template <int R>
  inline __attribute__((always_inline)) bool
  pass_reaches(const double *pa, int p, const double *bx, double cs, bool rule)
  {
    bool reach = false;
    for (int h = 0; h < R; ++h) {
      const int ai = R * p + h;
      const double xi0 = pa[X * LANES + ai];
      reach = reach || (box_gap2(xi0, pa[(X + 1) * LANES + ai], pa[(X + 2) * LANES + ai], bx) < cs &&
                        !(rule && xi0 > bx[3]));
    }
    return reach;
  }

  // the j sums of a cluster pair's passes into B's accumulators ab: R > 1, the double sums
  // jt folded into the cluster's LANES lanes; MIX, the float sums jtq of drho, du and L
  template <bool MIX, int R, int NA, int QA, class JT, class JTQ>
  inline __attribute__((always_inline)) void fold_j(double *__restrict ab, JT &jt, JTQ &jtq)
  {
    constexpr int NJQ = AV - ADRHO;
    if constexpr (R > 1) {
      auto fold = [&](int k) {
#pragma omp simd
        for (int l = 0; l < LANES; ++l) ab[k * LANES + l] += jt[k][l] + jt[k][LANES + l];
      };
      for (int k = 0; k < ADRHO; ++k) fold(k);
      for (int k = QA; k < NA; ++k) fold(k);
    }
    if constexpr (MIX)
      for (int k = 0; k < NJQ; ++k)
#pragma omp simd
        for (int l = 0; l < LANES; ++l) {
          // (R > 1: the two halves added in float first, one convert instead of two)
          if constexpr (R > 1)
            ab[(ADRHO + k) * LANES + l] += (double) (jtq[k][l] + jtq[k][LANES + l]);
          else
            ab[(ADRHO + k) * LANES + l] += (double) jtq[k][l];
        }
  }

  // MIX: the float i sums iaq of the passes run (bits of qrun: their first atoms) into
  // the double ones ia, and zeroed
  template <int R, typename T, class IA, class IAQ>
  inline __attribute__((always_inline)) void flush_i(unsigned &qrun, IA &ia, IAQ &iaq)
  {
    constexpr int NJQ = AV - ADRHO, P = R * LANES;
    for (; qrun != 0; qrun &= qrun - 1) {
      const int p = __builtin_ctz(qrun) / R;
      for (int k = 0; k < NJQ; ++k)
        for (int l = 0; l < P; ++l) {
          ia[p][ADRHO + k][l] += (double) iaq[p][k][l];
          iaq[p][k][l] = T(0.0);
        }
    }
  }

  // the i side of cluster A, summed over the lanes, into its accumulators ai, times m_i
  // where mi_in_reduce
  template <bool SHARED_FORCE, int R, int NA, class IA>
  inline __attribute__((always_inline)) void reduce_i(double *ai, const double *pa, int na,
                                                      const IA &ia)
  {
    for (int a = 0; a < na; ++a) {
      const double mi = pa[paireval::M * LANES + a];
      const int p = a / R, h = a % R;
      for (int k = 0; k < NA; ++k) {
        double sum = 0.0;
        for (int l = 0; l < LANES; ++l) sum += ia[p][k][h * LANES + l];
        ai[k * LANES + a] += (mi_in_reduce(k, SHARED_FORCE) ? mi : 1.0) * sum;
      }
    }
  }

  // local clusters [lo, hi); NEWTON = newton_pair, PAPER = visc paper; VIRIAL: also
  // the per-pair virial (per-atom virial, or the global one without fdotr) into AV;
  // T: the per-pair arithmetic (double; float for precision mixed: the separations,
  // the cutoff tests and the ghost rule stay in double, as do the sums: drho, du and L
  // after float partial sums, jtq and iaq).
  // R: i atoms per pass. R = 1: one i atom (its fields broadcast) against the LANES lanes
  // of a j cluster. R = 2: two i atoms against the j cluster twice, 2 LANES lanes, for
  // float on AVX-512 (16 lanes fill a zmm; LANES = 16 clusters would fill fewer lanes
  // within the cutoff); the i fields of each pass and the j fields are first laid out
  // lane by lane, and the j sums of a j cluster's passes are folded into its LANES lanes
  // at the end. PICK: how the passes of a j cluster that can reach it are found
  // (pick_passes, or pass_reaches per pass: which each loop uses, the faster one,
  // doc/performance.md section 5).
  // The results do not depend on R or PICK beyond round-off (R) and not at all (PICK).
  // The pairs' physics is paireval::pair_rates (asph_pair_eval.h), called by lane_pass.

  template <int NEWTON, int PAPER, bool VIRIAL, typename T = double, int R = 1,
            bool PICK = true>
  inline __attribute__((always_inline)) void
  cluster_loop(const Setup &s, int lo, int hi, double *__restrict acc, Counts &cnt)
  {
    static_assert(R == 1 || R == 2, "one or two i atoms per pass");
    constexpr int NA = VIRIAL ? NACC : AV;    // the accumulators this loop writes
    constexpr int P = R * LANES;              // lanes of a pass
    constexpr int NP = LANES / R;             // passes of one cluster A over one j cluster
    constexpr int RX = R > 1 ? 1 : 0;         // the lane-by-lane copies exist (R > 1)
    constexpr paireval::Visc VISC = PAPER ? paireval::Visc::paper : paireval::Visc::dissipative;
    const paireval::Params<T> prm = {T(s.alpha_W), T(s.etacut2), T(s.alpha_Pi), T(s.beta_Pi),
                                     T(s.eps2)};
    const T *const tdata = blocks<T>(s);
    constexpr bool MIX = sizeof(T) < sizeof(double);
    // pair counts as doubles (exact: integers far below 2^53), as unconditional adds of
    // a selected 0/1/2, which the file's -fno-trapping-math lets GCC if-convert; 64-bit
    // integer counts would need a 64-bit integer select, which SSE2 lacks, so the
    // baseline loop would not be vectorised
    // viscous heating: an unconditional FP sum (masked lanes add exact zeros: gg = 0).
    // The three sums are kept per lane and summed over the lanes once, at the end: as
    // simd reductions they would be summed in scalar adds after every pass
    // (doc/performance.md section 5)
    alignas(64) double lsum[3][P];    // cut, kernel, visc
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < P; ++l) lsum[k][l] = 0.0;

    // R > 1: the i fields of each pass, the j cluster's fields and its j sums, by lane
    alignas(64) T iexp[RX ? NP : 1][RX ? NF : 1][RX ? P : 1];
    alignas(64) double ixp[RX ? NP : 1][3][RX ? P : 1];
    alignas(64) T jexp[RX ? NF : 1][RX ? P : 1];
    alignas(64) double jxp[3][RX ? P : 1];
    alignas(64) double jt[RX ? NA : 1][RX ? P : 1];
    // MIX: the j sums other than the force and the virial (drho, du, L: NJQ of them)
    // summed in float over the passes of one j cluster (at most LANES terms a lane), then
    // added to the double sums once per cluster pair. The force stays double pair by
    // pair, so that j gets exactly minus what i gets.
    constexpr int NJQ = AV - ADRHO;
    constexpr int QA = MIX ? AV : ADRHO;      // the j sums of k in [ADRHO, QA) go to jtq
    alignas(64) T jtq[MIX ? NJQ : 1][MIX ? P : 1];
    using TQ = std::conditional_t<MIX, T, double>;

    for (int A = lo; A < hi; ++A) {
      const double *__restrict pa = s.cdata + (std::size_t) A * NF * LANES;
      const T *__restrict pat = tdata + (std::size_t) A * NF * LANES;
      const double *cutsqa = s.cutsq[s.ctype[A]];
      const int qb = s.first[A], qe = s.first[A + 1];
      const int na = s.nvalid[A];
      const int npass = (na + R - 1) / R;
      // i-side sums of each atom of A, per lane: the atoms of A run over one j
      // cluster after the other, so each j block is read from memory once per A
      // (with the paper's kernel the j blocks of one atom do not fit in L2)
      alignas(64) double ia[NP][NA][P];
      for (int p = 0; p < NP; ++p)
        for (int k = 0; k < NA; ++k)
          for (int l = 0; l < P; ++l) ia[p][k][l] = 0.0;
      // MIX: the i sums other than force and virial, as the j ones (jtq), in float over
      // up to QFLUSH j clusters, then added to ia (qrun: the passes run since)
      constexpr int QFLUSH = 8;
      alignas(64) T iaq[MIX ? NP : 1][MIX ? NJQ : 1][MIX ? P : 1];
      unsigned qrun = 0;
      if constexpr (MIX)
        for (int p = 0; p < NP; ++p)
          for (int k = 0; k < NJQ; ++k)
            for (int l = 0; l < P; ++l) iaq[p][k][l] = T(0.0);
      if constexpr (R > 1) expand_i<R>(pat, pa, iexp, ixp);

      for (int q = qb; q < qe; ++q) {
        const int B = s.jc[q];
        const double *__restrict pb = s.cdata + (std::size_t) B * NF * LANES;
        const T *__restrict pbt = tdata + (std::size_t) B * NF * LANES;
        double *__restrict ab = acc + (std::size_t) B * NACC * LANES;
        if constexpr (R > 1)
          if (q + 1 < qe) prefetch_j(s, tdata, s.jc[q + 1]);
        const bool ghost = B >= s.nclocal;
        const ClusterPair cp = {cutsqa[s.ctype[B]], (NEWTON || !ghost) ? 2.0 : 1.0, B == A,
                                ghost, NEWTON && s.jrule[q]};
        if constexpr (R > 1) expand_j<R, NA, QA>(pbt, pb, jexp, jxp, jt);
        if constexpr (MIX)
          for (int k = 0; k < NJQ; ++k)
            for (int l = 0; l < P; ++l) jtq[k][l] = T(0.0);
        // j field f of lane l: jsrc[f * P + l]; coordinate k: jx[k * P + l]; j sum k:
        // jdst[k * P + l]
        const T *__restrict jsrc = R > 1 ? &jexp[0][0] : pbt;
        const double *__restrict jx = R > 1 ? &jxp[0][0] : pb + X * LANES;
        double *__restrict jdst = R > 1 ? &jt[0][0] : ab;
        // j sum k in [ADRHO, AV): jqdst[(k - ADRHO) * P + l] (MIX: jtq; otherwise jdst's)
        TQ *__restrict jqdst;
        if constexpr (MIX)
          jqdst = &jtq[0][0];
        else
          jqdst = jdst + ADRHO * P;

        const double *bx = s.cbox + (std::size_t) 6 * B;
        unsigned run = 0;
        if constexpr (PICK) run = pick_passes<R>(pa, bx, cp.cs, cp.rule);
        for (int it = 0; PICK ? run != 0 : it < npass; ++it) {
          int p = it;
          if constexpr (PICK) {
            p = __builtin_ctz(run) / R;
            run &= run - 1;
          } else if (!pass_reaches<R>(pa, p, bx, cp.cs, cp.rule))
            continue;
          const int a = R * p;    // the pass's first i atom
          const T *__restrict isrc = R > 1 ? &iexp[p][0][0] : pat + a;
          const double *__restrict ix = R > 1 ? &ixp[p][0][0] : pa + X * LANES + a;
          // i sum k in [ADRHO, AV): ibq[(k - ADRHO) * P + l] (MIX: iaq; otherwise ia's)
          TQ *__restrict ibq;
          if constexpr (MIX) {
            ibq = &iaq[p][0][0];
            qrun |= 1u << a;
          } else
            ibq = &ia[p][ADRHO][0];
          // the j cluster's bases, opaque (see opaque())
          const T *__restrict jsl = opaque(jsrc);
          const double *__restrict jxl = opaque(jx);
          double *__restrict jdl = opaque(jdst);
          TQ *__restrict jql = opaque(jqdst);
          lane_pass<NEWTON, VIRIAL, VISC, T, R>(cp, a, na, ix, isrc, jxl, jsl, ia[p], ibq, jdl,
                                                jql, lsum, prm);
        }
        fold_j<MIX, R, NA, QA>(ab, jt, jtq);
        if constexpr (MIX)
          if ((q - qb) % QFLUSH == QFLUSH - 1 || q == qe - 1) flush_i<R, T>(qrun, ia, iaq);
      }
      reduce_i<MIX, R, NA>(acc + (std::size_t) A * NACC * LANES, pa, na, ia);
    }
    double sum[3] = {0.0, 0.0, 0.0};
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < P; ++l) sum[k] += lsum[k][l];
    cnt.cut += sum[0];
    cnt.kernel += sum[1];
    cnt.visc += sum[2];
  }

}    // namespace pairloop
}    // namespace asphtribo

#endif
