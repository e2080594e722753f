/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: the hot loop of pair_style asph, in plain scalars.

   The same arithmetic as the Eigen helpers of asph_math.h (kernel_side,
   kernel_pair, visc_Pi_pair[_dissipative], pair_tensor, pair_accel, pair_drho,
   pair_du, pair_velgrad), written out on a packed per-atom record so that one
   pair touches one contiguous block of the j atom and nothing of the i atom is
   recomputed. The physics tests (unittest/physics) pin it against those helpers
   and the reference pair sum; see doc/performance.md for what it costs.

   Accumulation: each thread writes into its own buffer of NACC doubles per atom
   (owned + ghost), i and j side alike, so the i loop can be split among threads
   with a half list; the buffers are summed in thread order afterwards.
------------------------------------------------------------------------- */

#ifndef ASPHTRIBO_PAIR_ASPH_KERNEL_H
#define ASPHTRIBO_PAIR_ASPH_KERNEL_H

#include "lmptype.h"    // NEIGHMASK

#include <cmath>

namespace asphtribo {
namespace pairkernel {

  // packed per-atom record (doubles)
  enum {
    G = 0,        // 9, row-major G
    WN = 9,       // kernel_norm(alpha_W) det G
    SR = 10,      // 6, sigma/rho^2, Voigt xx yy zz xy xz yz
    C = 16,       // sound speed
    RHO = 17,     //
    M = 18,       // mass
    MRHO = 19,    // mass / rho
    X = 20,       // 3
    V = 23,       // 3, vest
    GG = 26,      // 6, G^T G (Voigt): |G r|^2 = r.(G^T G r), grad from G^T G r
    STRIDE = 32
  };
  // per-atom accumulators of a thread
  enum { AF = 0, ADRHO = 3, ADU = 4, AL = 5, NACC = 14 };

  inline void pack_atom(double *rec, const double *x, const double *v, const double *g,
                        double wn, const double *sr, double c, double rho, double m)
  {
    for (int k = 0; k < 9; ++k) rec[G + k] = g[k];
    rec[WN] = wn;
    for (int k = 0; k < 6; ++k) rec[SR + k] = sr[k];
    rec[C] = c;
    rec[RHO] = rho;
    rec[M] = m;
    rec[MRHO] = m / rho;
    for (int a = 0; a < 3; ++a) rec[X + a] = x[a], rec[V + a] = v[a];
    // G^T G, Voigt xx yy zz xy xz yz
    const int ab[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
    for (int k = 0; k < 6; ++k) {
      const int a = ab[k][0], b = ab[k][1];
      rec[GG + k] = g[a] * g[b] + g[3 + a] * g[3 + b] + g[6 + a] * g[6 + b];
    }
  }

  struct Setup {
    double alpha_W, etacut2, alpha_Pi, beta_Pi, eps2;
    const double *packed;
    const int *type;
    double **cutsq;
    int nlocal;
    const int *ilist, *numneigh;
    int **firstneigh;
  };

  struct Counts {
    double cut, kernel;
  };

  // one side of the kernel (kernel_side of asph_math.h): with M = G^T G,
  // |eta|^2 = |G r|^2 = r.M r and gradW = -4 alpha W |eta|^2 G^T eta = -4 alpha W |eta|^2 M r
  // (equal up to round-off); eta = G r itself only for the viscosity
  struct Side {
    double e2, gw[3];
    bool in;
  };

  inline void side(const Setup &s, const double *__restrict rec, const double r[3], Side &o)
  {
    const double *m = rec + GG;
    const double mr0 = m[0] * r[0] + m[3] * r[1] + m[4] * r[2];
    const double mr1 = m[3] * r[0] + m[1] * r[1] + m[5] * r[2];
    const double mr2 = m[4] * r[0] + m[5] * r[1] + m[2] * r[2];
    o.e2 = r[0] * mr0 + r[1] * mr1 + r[2] * mr2;
    o.in = !(o.e2 > s.etacut2);
    o.gw[0] = mr0, o.gw[1] = mr1, o.gw[2] = mr2;
  }

  inline void side_grad(const Setup &s, const double *__restrict rec, Side &o)
  {
    const double pre = o.in ? -4.0 * s.alpha_W * rec[WN] * std::exp(-s.alpha_W * o.e2 * o.e2) * o.e2
                            : 0.0;
    o.gw[0] *= pre;
    o.gw[1] *= pre;
    o.gw[2] *= pre;
  }

  // v . (G r)
  inline double v_eta(const double *__restrict rec, const double r[3], const double v[3])
  {
    const double *g = rec + G;
    return v[0] * (g[0] * r[0] + g[1] * r[1] + g[2] * r[2]) +
        v[1] * (g[3] * r[0] + g[4] * r[1] + g[5] * r[2]) +
        v[2] * (g[6] * r[0] + g[7] * r[1] + g[8] * r[2]);
  }

  // the loop over ilist[lo, hi): NEWTON = newton_pair, PAPER = visc paper; tally:
  // the pair style, for ev_tally_xyz (single-threaded calls only), or nullptr
  template <int NEWTON, int PAPER, class Tally>
  void pair_loop(const Setup &s, int lo, int hi, double *__restrict acc, Counts &cnt,
                 Tally *tally)
  {
    const double *__restrict pk = s.packed;
    const int nlocal = s.nlocal;
    double ncut = 0.0, nkernel = 0.0;
    for (int ii = lo; ii < hi; ++ii) {
      const int i = s.ilist[ii];
      const double *__restrict ri = pk + (size_t) i * STRIDE;
      const int itype = s.type[i];
      const double *cutsqi = s.cutsq[itype];
      const double xi0 = ri[X], xi1 = ri[X + 1], xi2 = ri[X + 2];
      const double vi0 = ri[V], vi1 = ri[V + 1], vi2 = ri[V + 2];
      const double mi = ri[M], rhoi = ri[RHO], ci = ri[C], mrhoi = ri[MRHO];
      const double *sri = ri + SR;
      double a0 = 0.0, a1 = 0.0, a2 = 0.0, drhoi = 0.0, dui = 0.0;
      double Li[9] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
      const int *jlist = s.firstneigh[i];
      const int jnum = s.numneigh[i];

      for (int jj = 0; jj < jnum; ++jj) {
        const int j = jlist[jj] & NEIGHMASK;
        const double *__restrict rj = pk + (size_t) j * STRIDE;
        const double r[3] = {xi0 - rj[X], xi1 - rj[X + 1], xi2 - rj[X + 2]};
        const double rsq = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        if (rsq >= cutsqi[s.type[j]]) continue;
        const bool jside = NEWTON || j < nlocal;
        const double w = jside ? 2.0 : 1.0;
        ncut += w;

        Side si, sj;
        side(s, ri, r, si);
        side(s, rj, r, sj);
        if (!si.in && !sj.in) continue;    // both W = 0 (early rejection)
        nkernel += w;
        side_grad(s, ri, si);
        side_grad(s, rj, sj);
        const double g[3] = {0.5 * (si.gw[0] + sj.gw[0]), 0.5 * (si.gw[1] + sj.gw[1]),
                             0.5 * (si.gw[2] + sj.gw[2])};
        const double v[3] = {vi0 - rj[V], vi1 - rj[V + 1], vi2 - rj[V + 2]};
        const double mj = rj[M], rhoj = rj[RHO];

        // eq. 12 (visc_Pi_pair / visc_Pi_pair_dissipative of asph_math.h)
        double Pi = 0.0;
        const double vs = PAPER ? v[0] * r[0] + v[1] * r[1] + v[2] * r[2]
                                : v[0] * g[0] + v[1] * g[1] + v[2] * g[2];
        if (PAPER ? vs < 0.0 : vs > 0.0) {
          const double cij = 0.5 * (ci + rj[C]);
          double mui = v_eta(ri, r, v) / (si.e2 + s.eps2);
          double muj = v_eta(rj, r, v) / (sj.e2 + s.eps2);
          if (!PAPER) mui = -std::fabs(mui), muj = -std::fabs(muj);
          Pi = 0.5 * ((-s.alpha_Pi * cij * mui + s.beta_Pi * mui * mui) / rhoi +
                      (-s.alpha_Pi * cij * muj + s.beta_Pi * muj * muj) / rhoj);
        }
        // A = sr_i + sr_j - Pi I (symmetric), Ag = A g
        const double *srj = rj + SR;
        const double Axx = sri[0] + srj[0] - Pi, Ayy = sri[1] + srj[1] - Pi,
                     Azz = sri[2] + srj[2] - Pi;
        const double Axy = sri[3] + srj[3], Axz = sri[4] + srj[4], Ayz = sri[5] + srj[5];
        const double Ag0 = Axx * g[0] + Axy * g[1] + Axz * g[2];
        const double Ag1 = Axy * g[0] + Ayy * g[1] + Ayz * g[2];
        const double Ag2 = Axz * g[0] + Ayz * g[1] + Azz * g[2];
        const double vg = v[0] * g[0] + v[1] * g[1] + v[2] * g[2];
        const double vAg = v[0] * Ag0 + v[1] * Ag1 + v[2] * Ag2;

        a0 += mj * Ag0;
        a1 += mj * Ag1;
        a2 += mj * Ag2;
        drhoi += mj * vg;               // eq. 1, sign erratum
        dui += -0.5 * mj * vAg;         // eq. 3, Pi sign erratum
        // eq. 5: L^ab += (m_j/rho_j) (v_j - v_i)^a g^b; P = -(v_ij (x) g), shared with j
        double P[9];
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) P[3 * a + b] = -v[a] * g[b];
        const double cLi = rj[MRHO];
        for (int k = 0; k < 9; ++k) Li[k] += cLi * P[k];

        if (jside) {
          double *__restrict aj = acc + (size_t) j * NACC;
          const double mm = mj * mi;
          aj[AF] -= mm * Ag0;
          aj[AF + 1] -= mm * Ag1;
          aj[AF + 2] -= mm * Ag2;
          aj[ADRHO] += mi * vg;
          aj[ADU] += -0.5 * mi * vAg;
          for (int k = 0; k < 9; ++k) aj[AL + k] += mrhoi * P[k];
        }
        if (tally) {
          const double mm = mi * mj;
          tally->tally_xyz(i, j, nlocal, NEWTON, mm * Ag0, mm * Ag1, mm * Ag2, r[0], r[1], r[2]);
        }
      }
      // force = m a (init_style insists on units where ftm2v = 1)
      double *__restrict ai = acc + (size_t) i * NACC;
      ai[AF] += mi * a0;
      ai[AF + 1] += mi * a1;
      ai[AF + 2] += mi * a2;
      ai[ADRHO] += drhoi;
      ai[ADU] += dui;
      for (int k = 0; k < 9; ++k) ai[AL + k] += Li[k];
    }
    cnt.cut = ncut;
    cnt.kernel = nkernel;
  }


  // The same loop, blocked for SIMD: the j within the cutoff of one i are collected in
  // blocks of NB; pass A (vectorised) gives |G r|^2 and G^T G r of both sides, the
  // exps are scalar, pass B (vectorised, i-side sums as SIMD reductions, so in another
  // order: round-off) does the rest and stores the j-side terms, which a scalar pass
  // scatters. Pairs outside both kernels get g = 0 and so add exact zeros.
  constexpr int NB = 64;

  template <int NEWTON, int PAPER>
  void pair_loop_simd(const Setup &s, int lo, int hi, double *__restrict acc, Counts &cnt)
  {
    const double *__restrict pk = s.packed;
    const int nlocal = s.nlocal;
    const double aW = s.alpha_W, ec2 = s.etacut2, eps2 = s.eps2;
    const double aPi = s.alpha_Pi, bPi = s.beta_Pi;
    double ncut = 0.0, nkernel = 0.0;
    alignas(64) int jb[NB];
    alignas(64) double r0[NB], r1[NB], r2[NB];
    alignas(64) double e2i[NB], e2j[NB], mi0[NB], mi1[NB], mi2[NB], mj0[NB], mj1[NB], mj2[NB];
    alignas(64) double wi[NB], wj[NB];
    alignas(64) double o0[NB], o1[NB], o2[NB], od[NB], ou[NB];      // j-side f, drho, du
    alignas(64) double v0[NB], v1[NB], v2[NB], g0[NB], g1[NB], g2[NB];

    for (int ii = lo; ii < hi; ++ii) {
      const int i = s.ilist[ii];
      const double *__restrict ri = pk + (size_t) i * STRIDE;
      const double *cutsqi = s.cutsq[s.type[i]];
      const double xi0 = ri[X], xi1 = ri[X + 1], xi2 = ri[X + 2];
      const double vi0 = ri[V], vi1 = ri[V + 1], vi2 = ri[V + 2];
      const double mi = ri[M], rhoi = ri[RHO], ci = ri[C], mrhoi = ri[MRHO], wni = ri[WN];
      const double Mi0 = ri[GG], Mi1 = ri[GG + 1], Mi2 = ri[GG + 2], Mi3 = ri[GG + 3],
                   Mi4 = ri[GG + 4], Mi5 = ri[GG + 5];
      const double Gi[9] = {ri[G], ri[G + 1], ri[G + 2], ri[G + 3], ri[G + 4],
                            ri[G + 5], ri[G + 6], ri[G + 7], ri[G + 8]};
      const double sri[6] = {ri[SR], ri[SR + 1], ri[SR + 2], ri[SR + 3], ri[SR + 4], ri[SR + 5]};
      double a0 = 0.0, a1 = 0.0, a2 = 0.0, drhoi = 0.0, dui = 0.0;
      double L0 = 0.0, L1 = 0.0, L2 = 0.0, L3 = 0.0, L4 = 0.0, L5 = 0.0, L6 = 0.0, L7 = 0.0,
             L8 = 0.0;
      const int *jlist = s.firstneigh[i];
      const int jnum = s.numneigh[i];

      int jj = 0;
      while (jj < jnum) {
        // collect a block of j within the cutoff
        int n = 0;
        for (; jj < jnum && n < NB; ++jj) {
          const int j = jlist[jj] & NEIGHMASK;
          const double *rj = pk + (size_t) j * STRIDE;
          const double d0 = xi0 - rj[X], d1 = xi1 - rj[X + 1], d2 = xi2 - rj[X + 2];
          if (d0 * d0 + d1 * d1 + d2 * d2 >= cutsqi[s.type[j]]) continue;
          jb[n] = j;
          r0[n] = d0, r1[n] = d1, r2[n] = d2;
          ++n;
        }
        if (!n) break;

        // pass A: r.M r and M r for both sides
#pragma omp simd
        for (int k = 0; k < n; ++k) {
          const double *rj = pk + (size_t) jb[k] * STRIDE;
          const double x0 = r0[k], x1 = r1[k], x2 = r2[k];
          double m0 = Mi0 * x0 + Mi3 * x1 + Mi4 * x2;
          double m1 = Mi3 * x0 + Mi1 * x1 + Mi5 * x2;
          double m2 = Mi4 * x0 + Mi5 * x1 + Mi2 * x2;
          mi0[k] = m0, mi1[k] = m1, mi2[k] = m2;
          e2i[k] = x0 * m0 + x1 * m1 + x2 * m2;
          const double *mj = rj + GG;
          m0 = mj[0] * x0 + mj[3] * x1 + mj[4] * x2;
          m1 = mj[3] * x0 + mj[1] * x1 + mj[5] * x2;
          m2 = mj[4] * x0 + mj[5] * x1 + mj[2] * x2;
          mj0[k] = m0, mj1[k] = m1, mj2[k] = m2;
          e2j[k] = x0 * m0 + x1 * m1 + x2 * m2;
        }
        // the kernels (scalar exp); pre-factors -4 alpha W |eta|^2
        for (int k = 0; k < n; ++k) {
          const int j = jb[k];
          const double w = (NEWTON || j < nlocal) ? 2.0 : 1.0;
          ncut += w;
          const bool ini = !(e2i[k] > ec2), inj = !(e2j[k] > ec2);
          if (ini || inj) nkernel += w;
          wi[k] = ini ? -4.0 * aW * wni * std::exp(-aW * e2i[k] * e2i[k]) * e2i[k] : 0.0;
          wj[k] = inj ? -4.0 * aW * pk[(size_t) j * STRIDE + WN] * std::exp(-aW * e2j[k] * e2j[k]) *
                  e2j[k] : 0.0;
        }
        // pass B: everything else
#pragma omp simd reduction(+ : a0, a1, a2, drhoi, dui, L0, L1, L2, L3, L4, L5, L6, L7, L8)
        for (int k = 0; k < n; ++k) {
          const double *rj = pk + (size_t) jb[k] * STRIDE;
          const double x0 = r0[k], x1 = r1[k], x2 = r2[k];
          const double gg0 = 0.5 * (wi[k] * mi0[k] + wj[k] * mj0[k]);
          const double gg1 = 0.5 * (wi[k] * mi1[k] + wj[k] * mj1[k]);
          const double gg2 = 0.5 * (wi[k] * mi2[k] + wj[k] * mj2[k]);
          const double w0 = vi0 - rj[V], w1 = vi1 - rj[V + 1], w2 = vi2 - rj[V + 2];
          const double mj = rj[M], rhoj = rj[RHO];
          const double vs = PAPER ? w0 * x0 + w1 * x1 + w2 * x2 : w0 * gg0 + w1 * gg1 + w2 * gg2;
          const double *g = rj + G;
          const double vei = w0 * (Gi[0] * x0 + Gi[1] * x1 + Gi[2] * x2) +
              w1 * (Gi[3] * x0 + Gi[4] * x1 + Gi[5] * x2) +
              w2 * (Gi[6] * x0 + Gi[7] * x1 + Gi[8] * x2);
          const double vej = w0 * (g[0] * x0 + g[1] * x1 + g[2] * x2) +
              w1 * (g[3] * x0 + g[4] * x1 + g[5] * x2) + w2 * (g[6] * x0 + g[7] * x1 + g[8] * x2);
          double mui = vei / (e2i[k] + eps2), muj = vej / (e2j[k] + eps2);
          if (!PAPER) mui = -std::fabs(mui), muj = -std::fabs(muj);
          const double cij = 0.5 * (ci + rj[C]);
          const double Pv = 0.5 * ((-aPi * cij * mui + bPi * mui * mui) / rhoi +
                                   (-aPi * cij * muj + bPi * muj * muj) / rhoj);
          const double Pi = (PAPER ? vs < 0.0 : vs > 0.0) ? Pv : 0.0;
          const double *srj = rj + SR;
          const double Axx = sri[0] + srj[0] - Pi, Ayy = sri[1] + srj[1] - Pi,
                       Azz = sri[2] + srj[2] - Pi;
          const double Axy = sri[3] + srj[3], Axz = sri[4] + srj[4], Ayz = sri[5] + srj[5];
          const double Ag0 = Axx * gg0 + Axy * gg1 + Axz * gg2;
          const double Ag1 = Axy * gg0 + Ayy * gg1 + Ayz * gg2;
          const double Ag2 = Axz * gg0 + Ayz * gg1 + Azz * gg2;
          const double vg = w0 * gg0 + w1 * gg1 + w2 * gg2;
          const double vAg = w0 * Ag0 + w1 * Ag1 + w2 * Ag2;
          a0 += mj * Ag0;
          a1 += mj * Ag1;
          a2 += mj * Ag2;
          drhoi += mj * vg;
          dui += -0.5 * mj * vAg;
          const double cL = -rj[MRHO];
          L0 += cL * w0 * gg0, L1 += cL * w0 * gg1, L2 += cL * w0 * gg2;
          L3 += cL * w1 * gg0, L4 += cL * w1 * gg1, L5 += cL * w1 * gg2;
          L6 += cL * w2 * gg0, L7 += cL * w2 * gg1, L8 += cL * w2 * gg2;
          const double mm = mj * mi;
          o0[k] = mm * Ag0, o1[k] = mm * Ag1, o2[k] = mm * Ag2;
          od[k] = mi * vg;
          ou[k] = -0.5 * mi * vAg;
          v0[k] = w0, v1[k] = w1, v2[k] = w2;
          g0[k] = gg0, g1[k] = gg1, g2[k] = gg2;
        }
        // scatter of the j side
        for (int k = 0; k < n; ++k) {
          const int j = jb[k];
          if (!(NEWTON || j < nlocal)) continue;
          double *__restrict aj = acc + (size_t) j * NACC;
          aj[AF] -= o0[k];
          aj[AF + 1] -= o1[k];
          aj[AF + 2] -= o2[k];
          aj[ADRHO] += od[k];
          aj[ADU] += ou[k];
          const double c0 = -mrhoi * v0[k], c1 = -mrhoi * v1[k], c2 = -mrhoi * v2[k];
          aj[AL] += c0 * g0[k], aj[AL + 1] += c0 * g1[k], aj[AL + 2] += c0 * g2[k];
          aj[AL + 3] += c1 * g0[k], aj[AL + 4] += c1 * g1[k], aj[AL + 5] += c1 * g2[k];
          aj[AL + 6] += c2 * g0[k], aj[AL + 7] += c2 * g1[k], aj[AL + 8] += c2 * g2[k];
        }
      }
      double *__restrict ai = acc + (size_t) i * NACC;
      ai[AF] += mi * a0;
      ai[AF + 1] += mi * a1;
      ai[AF + 2] += mi * a2;
      ai[ADRHO] += drhoi;
      ai[ADU] += dui;
      ai[AL] += L0, ai[AL + 1] += L1, ai[AL + 2] += L2, ai[AL + 3] += L3, ai[AL + 4] += L4;
      ai[AL + 5] += L5, ai[AL + 6] += L6, ai[AL + 7] += L7, ai[AL + 8] += L8;
    }
    cnt.cut = ncut;
    cnt.kernel = nkernel;
  }

}    // namespace pairkernel
}    // namespace asphtribo

#endif
