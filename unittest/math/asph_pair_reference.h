/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO unit tests: the Eigen reference of the pair terms (kernel, artificial
   viscosity, pair rates), one formula a function, as the paper writes them.

   The package computes these terms in src/ASPH-TRIBO/asph_pair_eval.h (scalars, in
   the order the vectorised pair loop needs); the tests compare that evaluator and
   the pair loop with the functions here (test_pair_eval.cpp, test_cluster_loop.cpp)
   and check these against the paper's equations (test_kernel.cpp, test_tensor.cpp).
   Equation numbers and errata as in src/ASPH-TRIBO/asph_math.h, whose layout,
   kernel parameters and EOS they use.
------------------------------------------------------------------------- */

#ifndef ASPHTRIBO_ASPH_PAIR_REFERENCE_H
#define ASPHTRIBO_ASPH_PAIR_REFERENCE_H

#include "asph_math.h"

#include <cmath>

namespace asphtribo {
namespace math {

// ---------------------------------------------------------------- kernel (eq. 10, 11)

// eq. 10 with eta2 = |eta|^2, so |eta|^4 = eta2^2
inline double W(double eta2, double detG, double alpha_W, double norm)
{
  return norm * detG * std::exp(-alpha_W * eta2 * eta2);
}

// one side of the pair kernel: W(G r_ij) and its gradient with respect to x_i
struct KernelSide {
  double W, eta2;
  Vec3 eta, gradW;
};

inline KernelSide kernel_side(const KernelParams &k, const Mat3 &G, double detG, const Vec3 &rij)
{
  KernelSide s;
  s.eta = G * rij;
  s.eta2 = s.eta.squaredNorm();
  if (s.eta2 > k.eta_cut * k.eta_cut) {
    s.W = 0.0;
    s.gradW.setZero();
    return s;
  }
  s.W = W(s.eta2, detG, k.alpha_W, k.norm);
  // eq. 11: d/dx_i exp(-a |G r|^4) = -4 a |eta|^2 G^T eta exp(...); the print's G eta is equal (G = G^T)
  s.gradW = (-4.0 * k.alpha_W * s.W * s.eta2) * (G.transpose() * s.eta);
  return s;
}

// Pair average (sec. 2.1; the print's grad W_ij drops a "W"):
//   W_ij = (W(G_i r_ij) + W(G_j r_ij))/2, grad_i W_ij = (grad_i W(G_i r_ij) + grad_i W(G_j r_ij))/2.
// W is even in r, so W_ji = W_ij and grad_j W_ji = -grad_i W_ij: the j-side of a pair
// uses the same gradW with the opposite sign (pairwise momentum conservation).
struct KernelPair {
  double W;
  Vec3 gradW;    // grad_i W_ij
};

inline KernelPair kernel_pair(const KernelSide &si, const KernelSide &sj)
{
  return {0.5 * (si.W + sj.W), 0.5 * (si.gradW + sj.gradW)};
}

// ---------------------------------------------------------------- artificial viscosity (eq. 12)
//
// Pi_i >= 0 needs mu_i <= 0. The switch tests v_ij.r_ij < 0, but mu_i uses
// v_ij.eta_i = v_ij^T G_i r_ij, and the viscous work in the pair goes with
// v_ij . grad_i W_ij ~ -v_ij^T (G_i^2 + G_j^2 weighted) r_ij. For isotropic G all
// three have one sign and the viscosity is dissipative; for anisotropic G they can
// disagree (Pi_ij < 0 on approach, or Pi_ij > 0 doing positive work). Implemented as
// printed; tests Viscosity.Anisotropic* (test_tensor.cpp) pin both cases.

struct ViscParams {
  double alpha_Pi;    // paper: 2
  double beta_Pi;     // paper: 5
  double eps;         // the paper's "very small parameter" (doc/model.md section 4: default 0.01)
};

inline double visc_mu(const Vec3 &vij, const Vec3 &eta, double eps)
{
  return vij.dot(eta) / (eta.squaredNorm() + eps * eps);
}

// eq. 12 with c_i replaced by c_ij = (c_i + c_j)/2 (as the paper says below eq. 12)
inline double visc_Pi_side(const ViscParams &q, double mu, double cij, double rho)
{
  return (-q.alpha_Pi * cij * mu + q.beta_Pi * mu * mu) / rho;
}

// Pi_ij = (Pi_i + Pi_j)/2, zero unless approaching (v_ij . r_ij < 0); eta_j = G_j r_ij
inline double visc_Pi_pair(const ViscParams &q, const Vec3 &vij, const Vec3 &rij,
                           const Vec3 &eta_i, const Vec3 &eta_j, double ci, double cj,
                           double rhoi, double rhoj)
{
  if (vij.dot(rij) >= 0.0) return 0.0;
  const double cij = 0.5 * (ci + cj);
  return 0.5 * (visc_Pi_side(q, visc_mu(vij, eta_i, q.eps), cij, rhoi) +
                visc_Pi_side(q, visc_mu(vij, eta_j, q.eps), cij, rhoj));
}

// ASPH-TRIBO erratum (doc/pair_asph.md, "Artificial viscosity"): with anisotropic G the
// printed switch (v_ij.r_ij < 0) and mu_i (from v_ij.G_i r_ij) need not share the sign of
// the viscous work, which goes with v_ij.grad_i W_ij; Pi_ij can then be < 0 on approach, or
// > 0 while moving energy from u back to kinetic energy. This form switches on
// v_ij.g > 0 (g = grad_i W_ij: approach in the kernel's own metric) and uses -|mu_i|, so
// Pi_ij >= 0 and the viscous heating 1/2 m Pi_ij v_ij.g >= 0 for every pair. For isotropic
// G (g antiparallel to r_ij) it equals the printed eq. 12.
inline double visc_Pi_pair_dissipative(const ViscParams &q, const Vec3 &vij, const Vec3 &g,
                                       const Vec3 &eta_i, const Vec3 &eta_j, double ci,
                                       double cj, double rhoi, double rhoj)
{
  if (vij.dot(g) <= 0.0) return 0.0;
  const double cij = 0.5 * (ci + cj);
  return 0.5 * (visc_Pi_side(q, -std::fabs(visc_mu(vij, eta_i, q.eps)), cij, rhoi) +
                visc_Pi_side(q, -std::fabs(visc_mu(vij, eta_j, q.eps)), cij, rhoj));
}

// ---------------------------------------------------------------- pair rates (eq. 1-3, 5, 15-16)
//
// With A_ij = sigma_i/rho_i^2 + sigma_j/rho_j^2 - Pi_ij I (symmetric, and the same for
// (i,j) and (j,i)), g = grad_i W_ij, v_ij = v_i - v_j, the j-side terms follow from the
// i-side calls with (m_j, rho_j) -> (m_i, rho_i) and
//   accel_j = -m_i A g,   drho_j = m_i v_ij.g,   du_j = -1/2 m_i v_ij.A g,
//   L_j = -(m_i/rho_i) v_ij (x) g,
// i.e. pair_accel changes sign and the other three keep their form.

// sigma/rho^2 with sigma = -p I + S (eq. 13)
inline Mat3 stress_over_rho2(double p, const Mat3 &S, double rho)
{
  return (S - p * Mat3::Identity()) / (rho * rho);
}

// eq. 2 with the erratum -Pi_ij (the print's +Pi_ij is anti-dissipative)
inline Mat3 pair_tensor(const Mat3 &sr_i, const Mat3 &sr_j, double Pi_ij)
{
  return sr_i + sr_j - Pi_ij * Mat3::Identity();
}

// dv_i/dt contribution, eq. 2
inline Vec3 pair_accel(double mj, const Mat3 &A, const Vec3 &g) { return mj * (A * g); }

// drho_i/dt contribution, eq. 1 with the sign erratum: (v_i - v_j), not (v_j - v_i)
inline double pair_drho(double mj, const Vec3 &vij, const Vec3 &g) { return mj * vij.dot(g); }

// du_i/dt contribution, eq. 3 with the Pi sign erratum; -1/2 (v_i - v_j) = +1/2 (v_j - v_i)
inline double pair_du(double mj, const Vec3 &vij, const Mat3 &A, const Vec3 &g)
{
  return -0.5 * mj * vij.dot(A * g);
}

// velocity gradient L^ab += (m_j/rho_j) (v_j - v_i)^a g^b  (eq. 5 text, 15, 16)
inline Mat3 pair_velgrad(double mj, double rhoj, const Vec3 &vij, const Vec3 &g)
{
  return (-mj / rhoj) * (vij * g.transpose());
}

}    // namespace math
}    // namespace asphtribo

#endif
