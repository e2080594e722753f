/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: the hot loop of pair_style asph, over cluster pairs.

   The same arithmetic as the Eigen helpers of asph_math.h (kernel_side,
   kernel_pair, visc_Pi_pair[_dissipative], pair_tensor, pair_accel, pair_drho,
   pair_du, pair_velgrad), written out so that the compiler vectorises it. Atoms
   are grouped into clusters of W spatially close atoms of one type
   (pair_asph_cluster.h); a cluster's per-atom records are stored field by field
   (structure of arrays, W lanes per field), so one i atom against one j cluster
   is one pass of W lanes with contiguous loads and no gathers (two i atoms, 2W
   lanes, in the float loop for AVX-512: cluster_loop's R), and the j-side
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
   (NACC x W doubles per cluster, owned and ghost clusters), summed in thread
   order afterwards.
------------------------------------------------------------------------- */

#ifndef ASPHTRIBO_PAIR_ASPH_KERNEL_H
#define ASPHTRIBO_PAIR_ASPH_KERNEL_H

#include "asph_vexp.h"

#include <cmath>
#include <cstddef>
#include <cstring>
#include <initializer_list>
#include <type_traits>

namespace asphtribo {
namespace pairkernel {

  constexpr int W = 8;    // lanes per cluster

  // fields of a per-atom record (each a row of W lanes in a cluster block)
  enum {
    G = 0,        // 9, row-major G
    WN = 9,       // kernel_norm(alpha_W) det G
    SR = 10,      // 6, sigma/rho^2, Voigt xx yy zz xy xz yz
    C = 16,       // sound speed
    IRHO = 17,    // 1 / rho
    M = 18,       // mass
    MRHO = 19,    // mass / rho
    X = 20,       // 3
    V = 23,       // 3, vest
    GG = 26,      // 6, G^T G (Voigt): |G r|^2 = r.(G^T G r), grad from G^T G r
    NF = 32
  };
  // per-atom accumulators; AV: the per-atom virial (6, Voigt xx yy zz xy xz yz, half of
  // each pair's r f to each side, as ev_tally_xyz), written only by the loop with VIRIAL
  enum { AF = 0, ADRHO = 3, ADU = 4, AL = 5, AV = 14, NACC = 20 };

  // field f of lane l of cluster c
  inline std::size_t at(int c, int f, int l) { return ((std::size_t) c * NF + f) * W + l; }
  inline std::size_t acc_at(int c, int k, int l) { return ((std::size_t) c * NACC + k) * W + l; }

  // the record of atom (lane l of the block at blk)
  inline void pack_atom(double *blk, int l, const double *x, const double *v, const double *g,
                        double wn, const double *sr, double c, double rho, double m)
  {
    for (int k = 0; k < 9; ++k) blk[(G + k) * W + l] = g[k];
    blk[WN * W + l] = wn;
    for (int k = 0; k < 6; ++k) blk[(SR + k) * W + l] = sr[k];
    blk[C * W + l] = c;
    blk[IRHO * W + l] = 1.0 / rho;
    blk[M * W + l] = m;
    blk[MRHO * W + l] = m / rho;
    for (int a = 0; a < 3; ++a) blk[(X + a) * W + l] = x[a], blk[(V + a) * W + l] = v[a];
    const int ab[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
    for (int k = 0; k < 6; ++k) {
      const int a = ab[k][0], b = ab[k][1];
      blk[(GG + k) * W + l] = g[a] * g[b] + g[3 + a] * g[3 + b] + g[6 + a] * g[6 + b];
    }
  }

  // a padding lane: finite, far from everything (outside every cutoff), W = 0
  inline void pack_pad(double *blk, int l)
  {
    for (int f = 0; f < NF; ++f) blk[f * W + l] = 0.0;
    for (int k : {0, 4, 8}) blk[(G + k) * W + l] = 1.0;
    for (int k = 0; k < 3; ++k) blk[(GG + k) * W + l] = 1.0;
    blk[C * W + l] = blk[IRHO * W + l] = blk[M * W + l] = blk[MRHO * W + l] = 1.0;
    for (int a = 0; a < 3; ++a) blk[(X + a) * W + l] = 1.0e10;
  }

  // the float copy of a packed block (precision mixed): every field rounded once
  inline void to_float_block(const double *blk, float *blkf)
  {
    for (int k = 0; k < NF * W; ++k) blkf[k] = (float) blk[k];
  }

  struct Setup {
    double alpha_W, etacut2, alpha_Pi, beta_Pi, eps2;
    const double *cdata;     // cluster blocks, NF x W doubles each
    const float *cdataf;     // the same in float (precision mixed; x is read from cdata)
    const int *ctype;        // atom type of each cluster
    const int *nvalid;       // real atoms of each cluster (they come first)
    const int *first, *jc;   // CSR: j clusters of local cluster A
    const unsigned char *jrule;    // per jc entry: 1 = test the ghost rule per lane
    const double *cbox;      // per cluster: bounding box of this step, lo xyz, hi xyz
    double **cutsq;
    int nclocal;             // clusters [0, nclocal) hold owned atoms
  };

  // per lane of a pass (R = 1: lanes 0..W-1; R = 2: 2W lanes, the second W for the
  // pass's second i atom): the j lane minus the i atom's offset in the pass, and that
  // offset (the self pair's triangle and the i padding are tested with these)
  alignas(64) constexpr double DLANE[2 * W] = {0, 1, 2, 3, 4, 5, 6, 7, -1, 0, 1, 2, 3, 4, 5, 6};
  alignas(64) constexpr double IOFF[2 * W] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1};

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

  struct Counts {
    double cut, kernel;
    double visc;    // viscous heating rate sum_i m_i (du_i/dt)_Pi of these pairs (energy/time)
  };

  // the blocks the loop of type T reads its fields from
  template <typename T> inline const T *blocks(const Setup &s);
  template <> inline const double *blocks<double>(const Setup &s) { return s.cdata; }
  template <> inline const float *blocks<float>(const Setup &s) { return s.cdataf; }

  // local clusters [lo, hi); NEWTON = newton_pair, PAPER = visc paper; VIRIAL: also
  // the per-pair virial (per-atom virial, or the global one without fdotr) into AV;
  // T: the per-pair arithmetic (double; float for precision mixed: the separations,
  // the cutoff tests and the ghost rule stay in double, as do the sums: drho, du and L
  // after float partial sums, jtq and iaq).
  // R: i atoms per pass. R = 1: one i atom (its fields broadcast) against the W lanes
  // of a j cluster. R = 2: two i atoms against the j cluster twice, 2W lanes, for
  // float on AVX-512 (16 lanes fill a zmm; W = 16 clusters would fill fewer lanes
  // within the cutoff); the i fields of each pass and the j fields are first laid out
  // lane by lane, and the j sums of a j cluster's passes are folded into its W lanes
  // at the end. PICK: how the passes of a j cluster that can reach it are found (below).
  // The results do not depend on R or PICK beyond round-off (R) and not at all (PICK).

  template <int NEWTON, int PAPER, bool VIRIAL, typename T = double, int R = 1,
            bool PICK = true>
  inline __attribute__((always_inline)) void
  cluster_loop(const Setup &s, int lo, int hi, double *__restrict acc, Counts &cnt)
  {
    static_assert(R == 1 || R == 2, "one or two i atoms per pass");
    constexpr int NA = VIRIAL ? NACC : AV;    // the accumulators this loop writes
    constexpr int P = R * W;                  // lanes of a pass
    constexpr int NP = W / R;                 // passes of one cluster A over one j cluster
    // i field f of lane l: isrc[f * IS + l * IL] (R = 1: the block itself, one lane)
    constexpr int IS = R > 1 ? P : W, IL = R > 1 ? 1 : 0;
    constexpr int RX = R > 1 ? 1 : 0;         // the lane-by-lane copies exist (R > 1)
    const T aW = s.alpha_W, ec2 = s.etacut2, eps2 = s.eps2;
    const T aPi = s.alpha_Pi, bPi = s.beta_Pi;
    const T *const tdata = blocks<T>(s);
    constexpr bool MIX = sizeof(T) < sizeof(double);
    // pair counts as doubles (exact: integers far below 2^53), as unconditional adds of
    // a selected 0/1/2, which the file's -fno-trapping-math lets GCC if-convert; 64-bit
    // integer counts would need a 64-bit integer select, which SSE2 lacks, so the
    // baseline loop would not be vectorised
    // viscous heating: an unconditional FP sum (masked lanes add exact zeros: gg = 0).
    // The three sums are kept per lane, not as simd reductions: GCC reduces those
    // across the lanes after every pass, in scalar adds (a fifth of the AVX-512 float
    // loop's time)
    alignas(64) double lsum[3][P];    // cut, kernel, visc
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < P; ++l) lsum[k][l] = 0.0;
    // the lane count as a constant: GCC 12 vectorises the lane loop of every instance
    // (one zmm per field on AVX-512; two ymm, which it interleaves, on AVX2;
    // doc/performance.md section 5)
    constexpr int nl = P;

    // R > 1: the i fields of each pass, the j cluster's fields and its j sums, by lane
    alignas(64) T iexp[RX ? NP : 1][RX ? NF : 1][RX ? P : 1];
    alignas(64) double ixp[RX ? NP : 1][3][RX ? P : 1];
    alignas(64) T jexp[RX ? NF : 1][RX ? P : 1];
    alignas(64) double jxp[3][RX ? P : 1];
    alignas(64) double jt[RX ? NA : 1][RX ? P : 1];
    // MIX: the j sums other than the force and the virial (drho, du, L: NJQ of them)
    // summed in float over the passes of one j cluster (at most W terms a lane), then
    // added to the double sums once per cluster pair. The force stays double pair by
    // pair, so that j gets exactly minus what i gets.
    constexpr int NJQ = AV - ADRHO, QU = ADU - ADRHO, QL = AL - ADRHO;
    constexpr int QA = MIX ? AV : ADRHO;      // the j sums of k in [ADRHO, QA) go to jtq
    alignas(64) T jtq[MIX ? NJQ : 1][MIX ? P : 1];

    for (int A = lo; A < hi; ++A) {
      const double *__restrict pa = s.cdata + (std::size_t) A * NF * W;
      const T *__restrict pat = tdata + (std::size_t) A * NF * W;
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
      if constexpr (R > 1)    // (atoms past na are the block's padding records)
        for (int p = 0; p < NP; ++p)
          for (int h = 0; h < R; ++h) {
            for (int f = 0; f < NF; ++f)
              for (int l = 0; l < W; ++l) iexp[p][f][h * W + l] = pat[f * W + R * p + h];
            for (int k = 0; k < 3; ++k)
              for (int l = 0; l < W; ++l) ixp[p][k][h * W + l] = pa[(X + k) * W + R * p + h];
          }

      for (int q = qb; q < qe; ++q) {
        const int B = s.jc[q];
        const double *__restrict pb = s.cdata + (std::size_t) B * NF * W;
        const T *__restrict pbt = tdata + (std::size_t) B * NF * W;
        double *__restrict ab = acc + (std::size_t) B * NACC * W;
        // R > 1: prefetch the next j cluster's T block and x, which its copies below
        // read first
        if constexpr (R > 1)
          if (q + 1 < qe) {
            const int Bn = s.jc[q + 1];
            const char *nt = (const char *) (tdata + (std::size_t) Bn * NF * W);
            for (int o = 0; o < (int) (NF * W * sizeof(T)); o += 64) __builtin_prefetch(nt + o);
            const char *nx = (const char *) (s.cdata + ((std::size_t) Bn * NF + X) * W);
            for (int o = 0; o < (int) (3 * W * sizeof(double)); o += 64)
              __builtin_prefetch(nx + o);
          }
        const double cs = cutsqa[s.ctype[B]];
        const bool self = B == A, ghost = B >= s.nclocal;
        const bool rule = NEWTON && s.jrule[q];    // the per-lane rule for ghosts
        const double wcount = (NEWTON || !ghost) ? 2.0 : 1.0;
        if constexpr (R > 1) {
          // (copies a field at a time, by memcpy: GCC turns element loops into scalar
          // moves and dst[l] = src[l % W] into gathers. Only the double j sums that the
          // passes write, force and virial, are zeroed and folded: these copies, zeroing
          // and folds are a large share of this loop's time, doc/performance.md sec. 6)
          for (int f = 0; f < NF; ++f)
            for (int h = 0; h < R; ++h) std::memcpy(&jexp[f][h * W], pbt + f * W, sizeof(T) * W);
          for (int k = 0; k < 3; ++k)
            for (int h = 0; h < R; ++h)
              std::memcpy(&jxp[k][h * W], pb + (X + k) * W, sizeof(double) * W);
          for (int k = 0; k < NA; ++k)
            if (k < ADRHO || k >= QA) std::memset(&jt[k][0], 0, sizeof(double) * P);
        }
        if constexpr (MIX)
          for (int k = 0; k < NJQ; ++k)
            for (int l = 0; l < P; ++l) jtq[k][l] = T(0.0);
        // j field f of lane l: jsrc[f * P + l]; coordinate k: jx[k * P + l]; j sum k:
        // jdst[k * P + l]
        const T *__restrict jsrc = R > 1 ? &jexp[0][0] : pbt;
        const double *__restrict jx = R > 1 ? &jxp[0][0] : pb + X * W;
        double *__restrict jdst = R > 1 ? &jt[0][0] : ab;
        // j sum k in [ADRHO, AV): jqdst[(k - ADRHO) * P + l] (MIX: jtq; otherwise jdst's)
        using TQ = std::conditional_t<MIX, T, double>;
        TQ *__restrict jqdst;
        if constexpr (MIX)
          jqdst = &jtq[0][0];
        else
          jqdst = jdst + ADRHO * P;

        // the passes to run: those whose i atoms some lane of B can reach (B's bounding
        // box is this step's) and, under the ghost rule, that do not lie above all of B
        // in x. PICK: the W atoms of A tested at once, without branches, and the set bits
        // run in turn; otherwise a test and a branch per pass (which each loop uses:
        // the faster one, doc/performance.md section 5)
        const double *bx = s.cbox + (std::size_t) 6 * B;
        unsigned run = 0;
        if constexpr (PICK) {
          // (B's box in locals: read through bx, GCC reloads it in the lane loop)
          const double bb[6] = {bx[0], bx[1], bx[2], bx[3], bx[4], bx[5]};
          alignas(64) double reach[W];
#pragma omp simd
          for (int l = 0; l < W; ++l) {    // (padding atoms are far from every box)
            const double xi0 = pa[X * W + l];
            reach[l] = (box_gap2(xi0, pa[(X + 1) * W + l], pa[(X + 2) * W + l], bb) < cs) &
                    !(rule & (xi0 > bb[3]))
                ? 1.0
                : 0.0;
          }
          for (int l = 0; l < W; ++l) run |= (unsigned) (reach[l] != 0.0) << l;
          if (R > 1) run = (run | (run >> 1)) & 0x55u;    // pass p: atoms 2p and 2p + 1
        }
        for (int it = 0; PICK ? run != 0 : it < npass; ++it) {
          int p = it;
          if constexpr (PICK) {
            p = __builtin_ctz(run) / R;
            run &= run - 1;
          } else {
            bool reach = false;
            for (int h = 0; h < R; ++h) {
              const int ai = R * p + h;
              const double xi0 = pa[X * W + ai];
              reach = reach || (box_gap2(xi0, pa[(X + 1) * W + ai], pa[(X + 2) * W + ai], bx) < cs &&
                                !(rule && xi0 > bx[3]));
            }
            if (!reach) continue;
          }
          const int a = R * p;    // the pass's first i atom
          const T *__restrict isrc = R > 1 ? &iexp[p][0][0] : pat + a;
          const double *__restrict ix = R > 1 ? &ixp[p][0][0] : pa + X * W + a;
          double(&ib)[NA][P] = ia[p];
          // i sum k in [ADRHO, AV): ibq[(k - ADRHO) * P + l] (MIX: iaq; otherwise ib's)
          TQ *__restrict ibq;
          if constexpr (MIX) {
            ibq = &iaq[p][0][0];
            qrun |= 1u << a;
          } else
            ibq = &ib[ADRHO][0];
          // the j cluster's bases, opaque (see opaque())
          const T *__restrict jsl = opaque(jsrc);
          const double *__restrict jxl = opaque(jx);
          double *__restrict jdl = opaque(jdst);
          TQ *__restrict jql = opaque(jqdst);
          // the self pair's upper triangle, compared in doubles: an int lane test
          // would make GCC pick 16 lanes (int width) for an 8-lane loop, i.e. none
          const double lmin = self ? a + 0.5 : -(double) W;
          const double imax = na - a - 0.5;    // R > 1: lanes of an i atom past na are off
          auto I = [isrc](int f, int l) -> T { return isrc[f * IS + l * IL]; };
          auto J = [jsl](int f, int l) -> T { return jsl[f * P + l]; };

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
            const T y0 = x0, y1 = x1, y2 = x2;    // the separation in T
            // |G r|^2 and G^T G r, both sides
            const T mi0 = I(GG, l) * y0 + I(GG + 3, l) * y1 + I(GG + 4, l) * y2;
            const T mi1 = I(GG + 3, l) * y0 + I(GG + 1, l) * y1 + I(GG + 5, l) * y2;
            const T mi2 = I(GG + 4, l) * y0 + I(GG + 5, l) * y1 + I(GG + 2, l) * y2;
            const T e2i = y0 * mi0 + y1 * mi1 + y2 * mi2;
            const T mj0 = J(GG, l) * y0 + J(GG + 3, l) * y1 + J(GG + 4, l) * y2;
            const T mj1 = J(GG + 3, l) * y0 + J(GG + 1, l) * y1 + J(GG + 5, l) * y2;
            const T mj2 = J(GG + 4, l) * y0 + J(GG + 5, l) * y1 + J(GG + 2, l) * y2;
            const T e2j = y0 * mj0 + y1 * mj1 + y2 * mj2;
            const bool ini = m & (e2i <= ec2), inj = m & (e2j <= ec2);    // ordered: SSE2 has no vector "unordered >="
            lsum[0][l] += m ? wcount : 0.0;
            lsum[1][l] += (ini | inj) ? wcount : 0.0;
            // gradW = -4 alpha W |eta|^2 G^T G r on each side (kernel_side of asph_math.h)
            const T ei = T(-4.0) * aW * I(WN, l) * math::exp_nonpos(-aW * e2i * e2i) * e2i;
            const T ej = T(-4.0) * aW * J(WN, l) * math::exp_nonpos(-aW * e2j * e2j) * e2j;
            const T wi = ini ? ei : T(0.0), wj = inj ? ej : T(0.0);
            const T gg0 = T(0.5) * (wi * mi0 + wj * mj0);
            const T gg1 = T(0.5) * (wi * mi1 + wj * mj1);
            const T gg2 = T(0.5) * (wi * mi2 + wj * mj2);
            const T w0 = I(V, l) - J(V, l), w1 = I(V + 1, l) - J(V + 1, l),
                    w2 = I(V + 2, l) - J(V + 2, l);
            const T mi = I(M, l), mjm = J(M, l), irhoi = I(IRHO, l), irhoj = J(IRHO, l);
            const T mrhoi = I(MRHO, l);
            const T vg = w0 * gg0 + w1 * gg1 + w2 * gg2;
            // eq. 12 (visc_Pi_pair / visc_Pi_pair_dissipative of asph_math.h)
            const T vs = PAPER ? w0 * y0 + w1 * y1 + w2 * y2 : vg;
            const T vei = w0 * (I(G, l) * y0 + I(G + 1, l) * y1 + I(G + 2, l) * y2) +
                w1 * (I(G + 3, l) * y0 + I(G + 4, l) * y1 + I(G + 5, l) * y2) +
                w2 * (I(G + 6, l) * y0 + I(G + 7, l) * y1 + I(G + 8, l) * y2);
            const T vej = w0 * (J(G, l) * y0 + J(G + 1, l) * y1 + J(G + 2, l) * y2) +
                w1 * (J(G + 3, l) * y0 + J(G + 4, l) * y1 + J(G + 5, l) * y2) +
                w2 * (J(G + 6, l) * y0 + J(G + 7, l) * y1 + J(G + 8, l) * y2);
            // mu = v.eta / (|eta|^2 + eps^2) on both sides with one division
            const T di = e2i + eps2, dj = e2j + eps2, dij = T(1.0) / (di * dj);
            T mui = vei * dj * dij, muj = vej * di * dij;
            if (!PAPER) mui = -std::fabs(mui), muj = -std::fabs(muj);
            const T cij = T(0.5) * (I(C, l) + J(C, l));
            const T Pv = T(0.5) * ((-aPi * cij * mui + bPi * mui * mui) * irhoi +
                                   (-aPi * cij * muj + bPi * muj * muj) * irhoj);
            const T Pi = (PAPER ? vs < T(0.0) : vs > T(0.0)) ? Pv : T(0.0);
            // A = sr_i + sr_j - Pi I (symmetric), Ag = A g
            const T Axx = I(SR, l) + J(SR, l) - Pi, Ayy = I(SR + 1, l) + J(SR + 1, l) - Pi,
                    Azz = I(SR + 2, l) + J(SR + 2, l) - Pi;
            const T Axy = I(SR + 3, l) + J(SR + 3, l), Axz = I(SR + 4, l) + J(SR + 4, l),
                    Ayz = I(SR + 5, l) + J(SR + 5, l);
            const T Ag0 = Axx * gg0 + Axy * gg1 + Axz * gg2;
            const T Ag1 = Axy * gg0 + Ayy * gg1 + Ayz * gg2;
            const T Ag2 = Axz * gg0 + Ayz * gg1 + Azz * gg2;
            const T vAg = w0 * Ag0 + w1 * Ag1 + w2 * Ag2;
            // i side: eq. 2, eq. 1 (sign erratum), eq. 3 (Pi sign erratum), eq. 5
            // (mixed: the pair's force m_i m_j A g itself, so that j gets exactly minus
            // what i gets; double keeps m_i for the end, as the results have always been)
            ib[AF][l] += (MIX ? mi * mjm : mjm) * Ag0;
            ib[AF + 1][l] += (MIX ? mi * mjm : mjm) * Ag1;
            ib[AF + 2][l] += (MIX ? mi * mjm : mjm) * Ag2;
            // (sums of [ADRHO, AV) as offsets from ADRHO: QU = du, QL = L)
            TQ *__restrict iq = ibq + l;
            iq[0] += mjm * vg;
            iq[QU * P] += T(-0.5) * mjm * vAg;
            const T cL = -J(MRHO, l);
            iq[QL * P] += cL * w0 * gg0, iq[(QL + 1) * P] += cL * w0 * gg1;
            iq[(QL + 2) * P] += cL * w0 * gg2, iq[(QL + 3) * P] += cL * w1 * gg0;
            iq[(QL + 4) * P] += cL * w1 * gg1, iq[(QL + 5) * P] += cL * w1 * gg2;
            iq[(QL + 6) * P] += cL * w2 * gg0, iq[(QL + 7) * P] += cL * w2 * gg1;
            iq[(QL + 8) * P] += cL * w2 * gg2;
            // j side (masked lanes add zeros; a ghost j without newton gets nothing,
            // its own rank computes the pair again)
            const T mm = mjm * mi;
            const T jw = (NEWTON || !ghost) ? T(1.0) : T(0.0);
            // viscous heating of the pair, m_i du_i + m_j du_j from the Pi term alone:
            // mm Pi vg / 2 on each side (the j side only where this rank adds it)
            lsum[2][l] += (T(0.5) + T(0.5) * jw) * mm * Pi * vg;
            double *__restrict jd = jdl + l;
            TQ *__restrict jq = jql + l;    // jq[(k - ADRHO) * P]: j sum k in [ADRHO, AV)
            jd[AF * P] -= jw * mm * Ag0;
            jd[(AF + 1) * P] -= jw * mm * Ag1;
            jd[(AF + 2) * P] -= jw * mm * Ag2;
            jq[0] += jw * mi * vg;
            jq[QU * P] += jw * T(-0.5) * mi * vAg;
            const T c0 = -jw * mrhoi * w0, c1 = -jw * mrhoi * w1, c2 = -jw * mrhoi * w2;
            jq[QL * P] += c0 * gg0, jq[(QL + 1) * P] += c0 * gg1;
            jq[(QL + 2) * P] += c0 * gg2, jq[(QL + 3) * P] += c1 * gg0;
            jq[(QL + 4) * P] += c1 * gg1, jq[(QL + 5) * P] += c1 * gg2;
            jq[(QL + 6) * P] += c2 * gg0, jq[(QL + 7) * P] += c2 * gg1;
            jq[(QL + 8) * P] += c2 * gg2;
            if constexpr (VIRIAL) {
              // r (x) f of the pair, f = m_i m_j Ag on i; half to each side (the i side
              // times m_i below), the j side where this rank adds it (ev_tally_xyz)
              const T v0 = y0 * Ag0, v1 = y1 * Ag1, v2 = y2 * Ag2, v3 = y0 * Ag1,
                      v4 = y0 * Ag2, v5 = y1 * Ag2;
              const T hi_ = T(0.5) * mjm, hj = T(0.5) * jw * mm;
              ib[AV][l] += hi_ * v0, ib[AV + 1][l] += hi_ * v1, ib[AV + 2][l] += hi_ * v2;
              ib[AV + 3][l] += hi_ * v3, ib[AV + 4][l] += hi_ * v4, ib[AV + 5][l] += hi_ * v5;
              jd[AV * P] += hj * v0, jd[(AV + 1) * P] += hj * v1;
              jd[(AV + 2) * P] += hj * v2, jd[(AV + 3) * P] += hj * v3;
              jd[(AV + 4) * P] += hj * v4, jd[(AV + 5) * P] += hj * v5;
            }
          }
        }
        if constexpr (R > 1) {    // the j sums of the passes into the cluster's lanes
          auto fold = [&](int k) {
#pragma omp simd
            for (int l = 0; l < W; ++l) ab[k * W + l] += jt[k][l] + jt[k][W + l];
          };
          for (int k = 0; k < ADRHO; ++k) fold(k);
          for (int k = QA; k < NA; ++k) fold(k);
        }
        if constexpr (MIX)
          for (int k = 0; k < NJQ; ++k)
#pragma omp simd
            for (int l = 0; l < W; ++l) {
              // (R > 1: the two halves added in float first, one convert instead of two)
              if constexpr (R > 1)
                ab[(ADRHO + k) * W + l] += (double) (jtq[k][l] + jtq[k][W + l]);
              else
                ab[(ADRHO + k) * W + l] += (double) jtq[k][l];
            }
        if constexpr (MIX)
          if ((q - qb) % QFLUSH == QFLUSH - 1 || q == qe - 1) {
            for (; qrun != 0; qrun &= qrun - 1) {
              const int p = __builtin_ctz(qrun) / R;
              for (int k = 0; k < NJQ; ++k)
                for (int l = 0; l < P; ++l) {
                  ia[p][ADRHO + k][l] += (double) iaq[p][k][l];
                  iaq[p][k][l] = T(0.0);
                }
            }
          }
      }
      // the i side, summed over the lanes (force = m a: init_style insists on units
      // where ftm2v = 1)
      double *ai = acc + (std::size_t) A * NACC * W;
      for (int a = 0; a < na; ++a) {
        const double mi = pa[M * W + a];
        const int p = a / R, h = a % R;
        for (int k = 0; k < NA; ++k) {
          double sum = 0.0;
          for (int l = 0; l < W; ++l) sum += ia[p][k][h * W + l];
          ai[k * W + a] += ((k < ADRHO && !MIX) || k >= AV ? mi : 1.0) * sum;
        }
      }
    }
    double sum[3] = {0.0, 0.0, 0.0};
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < P; ++l) sum[k] += lsum[k][l];
    cnt.cut += sum[0];
    cnt.kernel += sum[1];
    cnt.visc += sum[2];
  }

}    // namespace pairkernel
}    // namespace asphtribo

#endif
