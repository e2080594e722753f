/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: the per-atom math of fix asph and of pair_style asph's stress
   rate, in plain scalars (no Eigen, no LAMMPS, no state): dG/dt of eq. 4-6,
   the Jaumann stress rate of eq. 14-16 and the shortest kernel axis that the
   CFL step uses. Layout as in asph_math.h: G and L full 3x3 row-major
   double[9], S Voigt double[6] (xx yy zz xy xz yz). The Eigen forms of
   asph_math.h stay the reference: unittest/math/test_atom_math.cpp checks
   these functions against them.
------------------------------------------------------------------------- */

#ifndef ASPHTRIBO_ASPH_ATOM_MATH_H
#define ASPHTRIBO_ASPH_ATOM_MATH_H

#include <cmath>

namespace asphtribo {
namespace atommath {

  // (A B)_ab for row-major 3x3 A, B. Rows 0 and 1 are summed as (a0 b0 + a1 b1) + a2 b2,
  // row 2 as a0 b0 + (a1 b1 + a2 b2): the order of Eigen's fixed 3x3 product with
  // two-double packets (the package's default x86-64 build), so that the results equal
  // those of asph_math.h's Eigen forms bit for bit (unittest/math/test_atom_math.cpp)
  inline double prod_ab(const double *A, const double *B, int a, int b)
  {
    const double *r = A + 3 * a;
    if (a < 2) return r[0] * B[b] + r[1] * B[3 + b] + r[2] * B[6 + b];
    return r[0] * B[b] + (r[1] * B[3 + b] + r[2] * B[6 + b]);
  }

  // eq. 4-6: dG/dt = Gamma G - G L with the antisymmetric Gamma of the paper's closed
  // forms (asph_math.h, gamma_closed_form); G, L and out row-major double[9]
  inline void dGdt(const double *G, const double *L, double *out)
  {
    const double G11 = G[0], G22 = G[4], G33 = G[8];
    const double G21 = G[3], G31 = G[6], G32 = G[7];
    // s(a, b) = L(a-1, b-1), the paper's 1-based indices
    const double s11 = L[0], s12 = L[1], s13 = L[2];
    const double s21 = L[3], s22 = L[4], s23 = L[5];
    const double s31 = L[6], s32 = L[7], s33 = L[8];
    const double ga = (G11 + G22) * (G22 + G33) - G31 * G31;
    const double gb = (G22 + G33) * G32 + G21 * G31;
    const double gc = (G11 + G33) * (G22 + G33) - G21 * G21;
    // bracket shared by gamma_d, gamma_e and Gamma_23
    const double K = G21 * s13 + G22 * s23 - G32 * (s22 - s33) - G31 * s12 - G33 * s32;
    const double gd =
        (G22 + G33) * (G11 * s12 - G21 * (s11 - s22) + G31 * s32 - G22 * s21 - G32 * s31) +
        G31 * K;
    const double ge =
        (G22 + G33) * (G11 * s13 + G21 * s23 - G31 * (s11 - s33) - G32 * s21 - G33 * s31) -
        G21 * K;
    const double den = ga * gc - gb * gb;
    const double g12 = (gc * gd - gb * ge) / den;
    const double g31 = (gb * gd - ga * ge) / den;
    const double g23 = (G31 * g12 + G21 * g31 + K) / (G22 + G33);
    // eq. 6 layout
    const double Gm[9] = {0.0, g12, -g31, -g12, 0.0, g23, g31, -g23, 0.0};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) out[3 * a + b] = prod_ab(Gm, G, a, b) - prod_ab(G, L, a, b);
  }

  // eq. 14-16: dS/dt = 2 mu_s (e - tr(e)/3 I) + R S - S R with the strain rate
  // e = (L + L^T)/2 and the spin R = (L - L^T)/2; S and out Voigt double[6], L
  // row-major double[9]. out holds the symmetric part, as asph_math.h's store_sym6.
  inline void jaumann_dSdt(const double *S6, const double *L, double mu_s, double *out)
  {
    const double S[9] = {S6[0], S6[3], S6[4], S6[3], S6[1], S6[5], S6[4], S6[5], S6[2]};
    double e[9], R[9];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        e[3 * a + b] = 0.5 * (L[3 * a + b] + L[3 * b + a]);
        R[3 * a + b] = 0.5 * (L[3 * a + b] - L[3 * b + a]);
      }
    const double third_tr = (e[0] + (e[4] + e[8])) / 3.0, two_mu = 2.0 * mu_s;
    double d[9];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const double dev = e[3 * a + b] - (a == b ? third_tr : 0.0);
        d[3 * a + b] = two_mu * dev + prod_ab(R, S, a, b) - prod_ab(S, R, a, b);
      }
    out[0] = d[0];
    out[1] = d[4];
    out[2] = d[8];
    out[3] = 0.5 * (d[1] + d[3]);
    out[4] = 0.5 * (d[2] + d[6]);
    out[5] = 0.5 * (d[5] + d[7]);
  }

  // largest eigenvalue of the symmetric part of a 3x3 row-major g, by cyclic Jacobi
  // rotations (accurate to round-off also for repeated eigenvalues, where the closed form
  // of the cubic loses half the digits); exact for a diagonal g
  inline double max_sym_eigenvalue(const double *g)
  {
    double a[3][3] = {{g[0], 0.5 * (g[1] + g[3]), 0.5 * (g[2] + g[6])},
                      {0.0, g[4], 0.5 * (g[5] + g[7])},
                      {0.0, 0.0, g[8]}};    // upper triangle used
    for (int sweep = 0; sweep < 50; ++sweep) {
      const double off = std::fabs(a[0][1]) + std::fabs(a[0][2]) + std::fabs(a[1][2]);
      if (off == 0.0) break;
      for (int p = 0; p < 2; ++p)
        for (int q = p + 1; q < 3; ++q) {
          const double apq = a[p][q];
          if (apq == 0.0) continue;
          // rotation that zeroes a[p][q] (Numerical Recipes' form, the smaller angle)
          const double theta = (a[q][q] - a[p][p]) / (2.0 * apq);
          const double t = (theta >= 0.0 ? 1.0 : -1.0) /
              (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
          const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
          a[p][p] -= t * apq;
          a[q][q] += t * apq;
          a[p][q] = 0.0;
          const int r = 3 - p - q;    // the third index
          double &apr = p < r ? a[p][r] : a[r][p];
          double &aqr = q < r ? a[q][r] : a[r][q];
          const double xp = apr, xq = aqr;
          apr = c * xp - s * xq;
          aqr = s * xp + c * xq;
        }
    }
    return std::fmax(a[0][0], std::fmax(a[1][1], a[2][2]));
  }

  // shortest kernel axis h_min = 1/lambda_max(G): the length the CFL condition uses
  inline double shortest_axis(const double *g) { return 1.0 / max_sym_eigenvalue(g); }

}    // namespace atommath
}    // namespace asphtribo

#endif
