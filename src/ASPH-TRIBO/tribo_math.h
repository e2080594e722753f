/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: the tribology formulas of the paper (eq. 17-19, 22), as pure
   functions of plain numbers: no LAMMPS, no state. Used by fix tribo/spring,
   fix tribo/damp, fix tribo/contact and compute tribo/friction.
------------------------------------------------------------------------- */

#ifndef ASPHTRIBO_TRIBO_MATH_H
#define ASPHTRIBO_TRIBO_MATH_H

#include <cmath>

namespace asphtribo {
namespace tribo {

  // Explicit damping force (`fix tribo/damp ... integrate force`) in velocity Verlet:
  // the force from the half-step velocity is applied for dt, so per step
  // (v - V) <- (1 - gamma dt) (v - V). That is a monotone decay for gamma dt < 1,
  // a sign-flipping one for 1 <= gamma dt < 2, and divergent for gamma dt >= 2.
  static constexpr double DAMP_FORCE_MONOTONE = 1.0;
  static constexpr double DAMP_FORCE_STABLE = 2.0;

  /* Eq. 18, Prandtl-Tomlinson spring of one atom to its moving anchor
     x0 + (shift, 0, 0), shift = V t:  F = K (x0 + V t - x, y0 - y, z0 - z).
     xu is the unwrapped position; on[a] = 0 leaves component a without spring.
     Returns the spring energy 1/2 K |d|^2 of the active components. */
  inline double spring_force(double K, const double x0[3], double shift, const double xu[3],
                             const int on[3], double f[3])
  {
    const double anchor[3] = {x0[0] + shift, x0[1], x0[2]};
    double e = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double d = on[a] ? anchor[a] - xu[a] : 0.0;
      f[a] = K * d;
      e += 0.5 * K * d * d;
    }
    return e;
  }

  /* Eq. 19, contact spring on atom i from atom j, del = x_i - x_j, r = |del| > 0:
       F_i^a = -K_a (r - rcut) del^a / r   for r < rcut, else 0,
     repulsive (along +del) since r - rcut < 0. Returns the energy in
     per-component form, sum_a 1/2 K_a (rcut - r)^2 (del^a / r)^2: three springs
     along the components of the overlap vector (rcut - r) del / r. For
     K_x = K_y = K_z = K it is 1/2 K (r - rcut)^2, whose gradient F is; for unequal
     K_a the force is not conservative and this is bookkeeping only. */
  inline double contact_force(const double K[3], double rcut, const double del[3], double r,
                              double f[3])
  {
    if (!(r < rcut)) {
      f[0] = f[1] = f[2] = 0.0;
      return 0.0;
    }
    const double s = (rcut - r) / r;    // -(r - rcut)/r > 0
    double e = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double overlap = s * del[a];
      f[a] = K[a] * overlap;
      e += 0.5 * K[a] * overlap * overlap;
    }
    return e;
  }

  /* Eq. 17 as a flow, dv/dt = -gamma (v - V), solved exactly over one step:
     v <- V + (v - V) exp(-gamma dt); decay = exp(-gamma dt). */
  inline double damp_exact(double v, double V, double decay)
  {
    return V + (v - V) * decay;
  }

  // Eq. 17 as a force: F = -m gamma (v - V) (mass * velocity / time units)
  inline double damp_force(double m, double gamma, double v, double V)
  {
    return -m * gamma * (v - V);
  }

  // Eq. 22, mu = F_fri / F_nor, defined as 0 where F_nor = 0 (no load, no contact)
  inline double friction_coefficient(double f_fri, double f_nor)
  {
    return f_nor != 0.0 ? f_fri / f_nor : 0.0;
  }

}    // namespace tribo
}    // namespace asphtribo

#endif
