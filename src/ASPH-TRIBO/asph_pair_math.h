/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: small pointwise helpers used by pair_style asph and fix asph
   beside asph_math.h (no LAMMPS, no state). Layout as in asph_math.h:
   G full 3x3 row-major double[9], S Voigt double[6].
------------------------------------------------------------------------- */

#ifndef ASPHTRIBO_ASPH_PAIR_MATH_H
#define ASPHTRIBO_ASPH_PAIR_MATH_H

#include "asph_math.h"
#include "asph_params.h"

#include <cmath>

namespace asphtribo {
namespace pairmath {

  using math::Mat3;
  using math::Vec3;

  // Sylvester's criterion on a symmetric 3x3 stored row-major: all leading
  // principal minors > 0. Cheaper than an eigen solve, for the per-step check.
  inline bool is_spd9(const double *g)
  {
    const double m1 = g[0];
    const double m2 = g[0] * g[4] - g[1] * g[3];
    const double m3 = g[0] * (g[4] * g[8] - g[5] * g[7]) - g[1] * (g[3] * g[8] - g[5] * g[6]) +
        g[2] * (g[3] * g[7] - g[4] * g[6]);
    return m1 > 0.0 && m2 > 0.0 && m3 > 0.0 && std::isfinite(m3);
  }

  // lambda_min(G) > c for a symmetric G: G - c I positive definite (Sylvester), so
  // eta_cut/lambda_min(G) < reach for c = eta_cut/reach, without an eigen solve (the
  // kernel-reach check of pair_style asph at every re-neighbouring)
  inline bool min_eigenvalue_above(const double *g, double c)
  {
    const double s[9] = {g[0] - c, g[1], g[2], g[3], g[4] - c, g[5], g[6], g[7], g[8] - c};
    return is_spd9(s);
  }

  // replace G by its symmetric part, in place (round-off of the update)
  inline void symmetrize9(double *g)
  {
    const double a = 0.5 * (g[1] + g[3]), b = 0.5 * (g[2] + g[6]), c = 0.5 * (g[5] + g[7]);
    g[1] = g[3] = a;
    g[2] = g[6] = b;
    g[5] = g[7] = c;
  }

  // sigma/rho^2 of eq. 13 in Voigt order, for the per-atom table of the pair loop
  inline void stress_over_rho2_sym6(double p, const double *S, double rho, double *out)
  {
    const double r2 = 1.0 / (rho * rho);
    for (int k = 0; k < 3; ++k) out[k] = (S[k] - p) * r2;
    for (int k = 3; k < 6; ++k) out[k] = S[k] * r2;
  }

  // CFL signal speed: bulk sound speed of the EOS and the elastic (longitudinal)
  // contribution of the shear modulus, c_sig^2 = c^2 + (4/3) mu_s / rho
  inline double signal_speed(double c, double mu_s, double rho)
  {
    return std::sqrt(c * c + (4.0 / 3.0) * mu_s / rho);
  }

}    // namespace pairmath
}    // namespace asphtribo

#endif
