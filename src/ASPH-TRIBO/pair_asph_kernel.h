/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: the hot loop of pair_style asph, over cluster pairs.

   The same arithmetic as the Eigen helpers of asph_math.h (kernel_side,
   kernel_pair, visc_Pi_pair[_dissipative], pair_tensor, pair_accel, pair_drho,
   pair_du, pair_velgrad), written out so that the compiler vectorises it. Atoms
   are grouped into clusters of W spatially close atoms of one type
   (pair_asph_cluster.h); a cluster's per-atom records are stored field by field
   (structure of arrays, W lanes per field), so one i atom against one j cluster
   is one pass of W lanes with contiguous loads and no gathers, and the j-side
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
#include <initializer_list>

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
    int nlanes;              // W
  };

  alignas(64) constexpr double LANE[W] = {0, 1, 2, 3, 4, 5, 6, 7};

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
  // the cutoff tests and the ghost rule stay in double, as do all the sums)

  template <int NEWTON, int PAPER, bool VIRIAL, typename T = double>
  inline __attribute__((always_inline)) void
  cluster_loop(const Setup &s, int lo, int hi, double *__restrict acc, Counts &cnt)
  {
    constexpr int NA = VIRIAL ? NACC : AV;    // the accumulators this loop writes
    const T aW = s.alpha_W, ec2 = s.etacut2, eps2 = s.eps2;
    const T aPi = s.alpha_Pi, bPi = s.beta_Pi;
    const T *const tdata = blocks<T>(s);
    constexpr bool MIX = sizeof(T) < sizeof(double);
    // pair counts as doubles (exact: integers far below 2^53), as unconditional adds of
    // a selected 0/1/2, which the file's -fno-trapping-math lets GCC if-convert; 64-bit
    // integer counts would need a 64-bit integer select, which SSE2 lacks, so the
    // baseline loop would not be vectorised
    double ncut = 0.0, nkernel = 0.0;
    // viscous heating: an unconditional FP sum (masked lanes add exact zeros: gg = 0)
    double qvisc = 0.0;
    // the lane count from memory (= W): with the constant, GCC unrolls the lane loop
    // completely before it would vectorise it (AVX2, SSE2)
    const int nl = s.nlanes;

    for (int A = lo; A < hi; ++A) {
      const double *__restrict pa = s.cdata + (std::size_t) A * NF * W;
      const T *__restrict pat = tdata + (std::size_t) A * NF * W;
      const double *cutsqa = s.cutsq[s.ctype[A]];
      const int qb = s.first[A], qe = s.first[A + 1];
      const int na = s.nvalid[A];
      // i-side sums of each atom of A, per lane: the atoms of A run over one j
      // cluster after the other, so each j block is read from memory once per A
      // (with the paper's kernel the j blocks of one atom do not fit in L2)
      alignas(64) double ia[W][NA][W];
      for (int a = 0; a < W; ++a)
        for (int k = 0; k < NA; ++k)
          for (int l = 0; l < W; ++l) ia[a][k][l] = 0.0;

      for (int q = qb; q < qe; ++q) {
        const int B = s.jc[q];
        const double *__restrict pb = s.cdata + (std::size_t) B * NF * W;
        const T *__restrict pbt = tdata + (std::size_t) B * NF * W;
        double *__restrict ab = acc + (std::size_t) B * NACC * W;
        const double cs = cutsqa[s.ctype[B]];
        const bool self = B == A, ghost = B >= s.nclocal;
        const bool rule = NEWTON && s.jrule[q];    // the per-lane rule for ghosts
        const double wcount = (NEWTON || !ghost) ? 2.0 : 1.0;

        for (int a = 0; a < na; ++a) {
          const double xi0 = pa[X * W + a], xi1 = pa[(X + 1) * W + a], xi2 = pa[(X + 2) * W + a];
          const T vi0 = pat[V * W + a], vi1 = pat[(V + 1) * W + a], vi2 = pat[(V + 2) * W + a];
          const T mi = pat[M * W + a], irhoi = pat[IRHO * W + a], ci = pat[C * W + a];
          const T mrhoi = pat[MRHO * W + a], wni = pat[WN * W + a];
          const T Mi0 = pat[GG * W + a], Mi1 = pat[(GG + 1) * W + a],
                  Mi2 = pat[(GG + 2) * W + a], Mi3 = pat[(GG + 3) * W + a],
                  Mi4 = pat[(GG + 4) * W + a], Mi5 = pat[(GG + 5) * W + a];
          T Gi[9], sri[6];
          for (int k = 0; k < 9; ++k) Gi[k] = pat[(G + k) * W + a];
          for (int k = 0; k < 6; ++k) sri[k] = pat[(SR + k) * W + a];
          double(&ib)[NA][W] = ia[a];
          // the self pair's upper triangle, compared in doubles: an int lane test
          // would make GCC pick 16 lanes (int width) for an 8-lane loop, i.e. none
          const double lmin = self ? a + 0.5 : -1.0;
          // skip an i atom that no lane of B can reach (the bounding box is this
          // step's), or, under the ghost rule, that lies above all of B in x
          {
            const double *bx = s.cbox + (std::size_t) 6 * B;
            // (ternaries, not std::fmax: that is a call into libm here)
            const double d0 = xi0 < bx[0] ? bx[0] - xi0 : (xi0 > bx[3] ? xi0 - bx[3] : 0.0);
            const double d1 = xi1 < bx[1] ? bx[1] - xi1 : (xi1 > bx[4] ? xi1 - bx[4] : 0.0);
            const double d2 = xi2 < bx[2] ? bx[2] - xi2 : (xi2 > bx[5] ? xi2 - bx[5] : 0.0);
            if (!(d0 * d0 + d1 * d1 + d2 * d2 < cs)) continue;
            if (rule && xi0 > bx[3]) continue;
          }

#pragma omp simd reduction(+ : ncut, nkernel, qvisc)
          for (int l = 0; l < nl; ++l) {
            const double xj0 = pb[X * W + l], xj1 = pb[(X + 1) * W + l], xj2 = pb[(X + 2) * W + l];
            const double x0 = xi0 - xj0, x1 = xi1 - xj1, x2 = xi2 - xj2;
            const double rsq = x0 * x0 + x1 * x1 + x2 * x2;
            // bitwise & and |, not && and ||: no branches in the loop body
            const bool above =
                (xj0 > xi0) | ((xj0 == xi0) & ((xj1 > xi1) | ((xj1 == xi1) & (xj2 >= xi2))));
            const bool m = (rsq < cs) & (LANE[l] > lmin) & (!rule | above);
            const T y0 = x0, y1 = x1, y2 = x2;    // the separation in T
            // |G r|^2 and G^T G r, both sides
            const T mi0 = Mi0 * y0 + Mi3 * y1 + Mi4 * y2;
            const T mi1 = Mi3 * y0 + Mi1 * y1 + Mi5 * y2;
            const T mi2 = Mi4 * y0 + Mi5 * y1 + Mi2 * y2;
            const T e2i = y0 * mi0 + y1 * mi1 + y2 * mi2;
            const T *mj = pbt + GG * W;
            const T mj0 = mj[l] * y0 + mj[3 * W + l] * y1 + mj[4 * W + l] * y2;
            const T mj1 = mj[3 * W + l] * y0 + mj[W + l] * y1 + mj[5 * W + l] * y2;
            const T mj2 = mj[4 * W + l] * y0 + mj[5 * W + l] * y1 + mj[2 * W + l] * y2;
            const T e2j = y0 * mj0 + y1 * mj1 + y2 * mj2;
            const bool ini = m & (e2i <= ec2), inj = m & (e2j <= ec2);    // ordered: SSE2 has no vector "unordered >="
            ncut += m ? wcount : 0.0;
            nkernel += (ini | inj) ? wcount : 0.0;
            // gradW = -4 alpha W |eta|^2 G^T G r on each side (kernel_side of asph_math.h)
            const T ei = T(-4.0) * aW * wni * math::exp_nonpos(-aW * e2i * e2i) * e2i;
            const T ej =
                T(-4.0) * aW * pbt[WN * W + l] * math::exp_nonpos(-aW * e2j * e2j) * e2j;
            const T wi = ini ? ei : T(0.0), wj = inj ? ej : T(0.0);
            const T gg0 = T(0.5) * (wi * mi0 + wj * mj0);
            const T gg1 = T(0.5) * (wi * mi1 + wj * mj1);
            const T gg2 = T(0.5) * (wi * mi2 + wj * mj2);
            const T w0 = vi0 - pbt[V * W + l], w1 = vi1 - pbt[(V + 1) * W + l],
                    w2 = vi2 - pbt[(V + 2) * W + l];
            const T mjm = pbt[M * W + l], irhoj = pbt[IRHO * W + l];
            const T vg = w0 * gg0 + w1 * gg1 + w2 * gg2;
            // eq. 12 (visc_Pi_pair / visc_Pi_pair_dissipative of asph_math.h)
            const T vs = PAPER ? w0 * y0 + w1 * y1 + w2 * y2 : vg;
            const T *g = pbt + G * W;
            const T vei = w0 * (Gi[0] * y0 + Gi[1] * y1 + Gi[2] * y2) +
                w1 * (Gi[3] * y0 + Gi[4] * y1 + Gi[5] * y2) +
                w2 * (Gi[6] * y0 + Gi[7] * y1 + Gi[8] * y2);
            const T vej = w0 * (g[l] * y0 + g[W + l] * y1 + g[2 * W + l] * y2) +
                w1 * (g[3 * W + l] * y0 + g[4 * W + l] * y1 + g[5 * W + l] * y2) +
                w2 * (g[6 * W + l] * y0 + g[7 * W + l] * y1 + g[8 * W + l] * y2);
            // mu = v.eta / (|eta|^2 + eps^2) on both sides with one division
            const T di = e2i + eps2, dj = e2j + eps2, dij = T(1.0) / (di * dj);
            T mui = vei * dj * dij, muj = vej * di * dij;
            if (!PAPER) mui = -std::fabs(mui), muj = -std::fabs(muj);
            const T cij = T(0.5) * (ci + pbt[C * W + l]);
            const T Pv = T(0.5) * ((-aPi * cij * mui + bPi * mui * mui) * irhoi +
                                   (-aPi * cij * muj + bPi * muj * muj) * irhoj);
            const T Pi = (PAPER ? vs < T(0.0) : vs > T(0.0)) ? Pv : T(0.0);
            // A = sr_i + sr_j - Pi I (symmetric), Ag = A g
            const T *srj = pbt + SR * W;
            const T Axx = sri[0] + srj[l] - Pi, Ayy = sri[1] + srj[W + l] - Pi,
                    Azz = sri[2] + srj[2 * W + l] - Pi;
            const T Axy = sri[3] + srj[3 * W + l], Axz = sri[4] + srj[4 * W + l],
                    Ayz = sri[5] + srj[5 * W + l];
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
            ib[ADRHO][l] += mjm * vg;
            ib[ADU][l] += T(-0.5) * mjm * vAg;
            const T cL = -pbt[MRHO * W + l];
            ib[AL][l] += cL * w0 * gg0, ib[AL + 1][l] += cL * w0 * gg1;
            ib[AL + 2][l] += cL * w0 * gg2, ib[AL + 3][l] += cL * w1 * gg0;
            ib[AL + 4][l] += cL * w1 * gg1, ib[AL + 5][l] += cL * w1 * gg2;
            ib[AL + 6][l] += cL * w2 * gg0, ib[AL + 7][l] += cL * w2 * gg1;
            ib[AL + 8][l] += cL * w2 * gg2;
            // j side (masked lanes add zeros; a ghost j without newton gets nothing,
            // its own rank computes the pair again)
            const T mm = mjm * mi;
            const T jw = (NEWTON || !ghost) ? T(1.0) : T(0.0);
            // viscous heating of the pair, m_i du_i + m_j du_j from the Pi term alone:
            // mm Pi vg / 2 on each side (the j side only where this rank adds it)
            qvisc += (T(0.5) + T(0.5) * jw) * mm * Pi * vg;
            ab[AF * W + l] -= jw * mm * Ag0;
            ab[(AF + 1) * W + l] -= jw * mm * Ag1;
            ab[(AF + 2) * W + l] -= jw * mm * Ag2;
            ab[ADRHO * W + l] += jw * mi * vg;
            ab[ADU * W + l] += jw * T(-0.5) * mi * vAg;
            const T c0 = -jw * mrhoi * w0, c1 = -jw * mrhoi * w1, c2 = -jw * mrhoi * w2;
            ab[AL * W + l] += c0 * gg0, ab[(AL + 1) * W + l] += c0 * gg1;
            ab[(AL + 2) * W + l] += c0 * gg2, ab[(AL + 3) * W + l] += c1 * gg0;
            ab[(AL + 4) * W + l] += c1 * gg1, ab[(AL + 5) * W + l] += c1 * gg2;
            ab[(AL + 6) * W + l] += c2 * gg0, ab[(AL + 7) * W + l] += c2 * gg1;
            ab[(AL + 8) * W + l] += c2 * gg2;
            if constexpr (VIRIAL) {
              // r (x) f of the pair, f = m_i m_j Ag on i; half to each side (the i side
              // times m_i below), the j side where this rank adds it (ev_tally_xyz)
              const T v0 = y0 * Ag0, v1 = y1 * Ag1, v2 = y2 * Ag2, v3 = y0 * Ag1,
                      v4 = y0 * Ag2, v5 = y1 * Ag2;
              const T hi_ = T(0.5) * mjm, hj = T(0.5) * jw * mm;
              ib[AV][l] += hi_ * v0, ib[AV + 1][l] += hi_ * v1, ib[AV + 2][l] += hi_ * v2;
              ib[AV + 3][l] += hi_ * v3, ib[AV + 4][l] += hi_ * v4, ib[AV + 5][l] += hi_ * v5;
              ab[AV * W + l] += hj * v0, ab[(AV + 1) * W + l] += hj * v1;
              ab[(AV + 2) * W + l] += hj * v2, ab[(AV + 3) * W + l] += hj * v3;
              ab[(AV + 4) * W + l] += hj * v4, ab[(AV + 5) * W + l] += hj * v5;
            }
          }
        }
      }
      // the i side, summed over the lanes (force = m a: init_style insists on units
      // where ftm2v = 1)
      double *ai = acc + (std::size_t) A * NACC * W;
      for (int a = 0; a < na; ++a) {
        const double mi = pa[M * W + a];
        for (int k = 0; k < NA; ++k) {
          double sum = 0.0;
          for (int l = 0; l < W; ++l) sum += ia[a][k][l];
          ai[k * W + a] += ((k < ADRHO && !MIX) || k >= AV ? mi : 1.0) * sum;
        }
      }
    }
    cnt.cut += ncut;
    cnt.kernel += nkernel;
    cnt.visc += qvisc;
  }

}    // namespace pairkernel
}    // namespace asphtribo

#endif
