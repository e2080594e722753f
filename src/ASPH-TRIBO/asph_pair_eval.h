/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: the physics of one pair of pair_style asph, in scalars (no
   LAMMPS, no Eigen), for the vectorised pair loop (pair_asph_loop.h).

   pair_eval() takes the separation r = x_i - x_j and the per-atom values of
   both atoms (a Side each) and returns the pair's terms (Terms): the kernel on
   both sides (eq. 10, 11) and its pair average (sec. 2.1), g = grad_i W_ij, the
   artificial viscosity Pi_ij (eq. 12, printed or dissipative form), A_ij =
   sigma_i/rho_i^2 + sigma_j/rho_j^2 - Pi_ij I (eq. 2, 13) applied to g, and the
   products the rates are made of. A_ij is the same for (i,j) and (j,i) and g
   changes sign, so the rates of both atoms follow by the partner's mass:
     dv_i/dt   += m_j Ag          dv_j/dt   -= m_i Ag          (eq. 2)
     drho_i/dt += m_j vg          drho_j/dt += m_i vg          (eq. 1)
     du_i/dt   += -1/2 m_j vAg    du_j/dt   += -1/2 m_i vAg    (eq. 3)
     L_i^ab    += -(m_j/rho_j) v^a g^b     L_j^ab += -(m_i/rho_i) v^a g^b   (eq. 5)
   with v = v_i - v_j; viscous heating 1/2 m_i m_j Pi vg on each side. The
   caller multiplies by the masses and sums (the pair loop: in the order its
   results have always had, e.g. (-(m_j/rho_j) v^a) g^b, and m_i of the double
   i sums at the end). The unit tests compare pair_eval, pair by pair, with the
   Eigen reference (unittest/math/asph_pair_reference.h).

   Masked pairs: with in = false (the loop's lanes out of the cutoff, the self
   pair's lower triangle, a ghost pair of the other rank, padding) both kernel
   sides are 0, and g, Ag, vg and vAg are exact zeros, so the caller adds every
   lane's terms unconditionally.

   The arithmetic is in the order of the loop's results: reordering it changes
   them in the last bits (and which products the compiler fuses into FMAs).
------------------------------------------------------------------------- */

#ifndef ASPHTRIBO_ASPH_PAIR_EVAL_H
#define ASPHTRIBO_ASPH_PAIR_EVAL_H

#include "asph_vexp.h"

#include <cmath>

namespace asphtribo {
namespace paireval {

  // the viscosity form (pair_style asph visc): eq. 12 as printed, or the dissipative
  // form of doc/pair_asph.md ("Artificial viscosity")
  enum class Visc { dissipative, paper };

  // the per-atom values of one atom of the pair, in T. pair_eval reads an atom through
  // these accessors only: the pair loop passes a view of its cluster block with the
  // same accessors instead (pairloop::LaneSide), so that each load stays where its
  // value is used (loaded up front, the values would take registers through the pair)
  template <typename T> struct Side {
    T gg_[6];    // G^T G, Voigt xx yy zz xy xz yz: |G r|^2 = r.(G^T G r), grad from G^T G r
    T g_[9];     // G, row-major
    T wn_;       // kernel_norm(alpha_W) det G: W(G r) = wn exp(-alpha_W |G r|^4)
    T sr_[6];    // sigma/rho^2, Voigt
    T c_;        // sound speed
    T irho_;     // 1 / rho
    T v_[3];     // velocity
    T gg(int k) const { return gg_[k]; }
    T g(int k) const { return g_[k]; }
    T wn() const { return wn_; }
    T sr(int k) const { return sr_[k]; }
    T c() const { return c_; }
    T irho() const { return irho_; }
    T v(int k) const { return v_[k]; }
  };

  template <typename T> struct Params {
    T alpha_W;    // eq. 10
    T etacut2;    // eta_cut^2: the kernel is 0 beyond |G r| = eta_cut
    T alpha_Pi, beta_Pi, eps2;    // eq. 12, eps2 = eps^2
  };

  // the terms of one pair (symbols of the header comment)
  template <typename T> struct Terms {
    bool kernel;    // in, and |G r| <= eta_cut on i's or on j's side
    T W;            // W_ij (the pair loop does not use it)
    T g[3];         // grad_i W_ij
    T v[3];         // v_ij = v_i - v_j
    T Pi;           // Pi_ij
    T Ag[3];        // A_ij g
    T vg;           // v_ij . g
    T vAg;          // v_ij . A_ij g
  };

  template <typename T, Visc VISC, class SideI = Side<T>, class SideJ = Side<T>>
  inline __attribute__((always_inline)) Terms<T>
  pair_eval(bool in, T y0, T y1, T y2, const SideI &i, const SideJ &j, const Params<T> &p)
  {
    constexpr bool PAPER = VISC == Visc::paper;
    Terms<T> t;
    // |G r|^2 and G^T G r, both sides
    const T mi0 = i.gg(0) * y0 + i.gg(3) * y1 + i.gg(4) * y2;
    const T mi1 = i.gg(3) * y0 + i.gg(1) * y1 + i.gg(5) * y2;
    const T mi2 = i.gg(4) * y0 + i.gg(5) * y1 + i.gg(2) * y2;
    const T e2i = y0 * mi0 + y1 * mi1 + y2 * mi2;
    const T mj0 = j.gg(0) * y0 + j.gg(3) * y1 + j.gg(4) * y2;
    const T mj1 = j.gg(3) * y0 + j.gg(1) * y1 + j.gg(5) * y2;
    const T mj2 = j.gg(4) * y0 + j.gg(5) * y1 + j.gg(2) * y2;
    const T e2j = y0 * mj0 + y1 * mj1 + y2 * mj2;
    // (ordered compares: SSE2 has no vector "unordered >=")
    const bool ini = in & (e2i <= p.etacut2), inj = in & (e2j <= p.etacut2);
    t.kernel = ini | inj;
    // W and gradW = -4 alpha W |eta|^2 G^T G r on each side (eq. 10, 11)
    const T xi = math::exp_nonpos(-p.alpha_W * e2i * e2i);
    const T xj = math::exp_nonpos(-p.alpha_W * e2j * e2j);
    const T Wi = i.wn() * xi, Wj = j.wn() * xj;
    t.W = T(0.5) * ((ini ? Wi : T(0.0)) + (inj ? Wj : T(0.0)));
    const T ei = T(-4.0) * p.alpha_W * i.wn() * xi * e2i;
    const T ej = T(-4.0) * p.alpha_W * j.wn() * xj * e2j;
    const T wi = ini ? ei : T(0.0), wj = inj ? ej : T(0.0);
    const T gg0 = T(0.5) * (wi * mi0 + wj * mj0);
    const T gg1 = T(0.5) * (wi * mi1 + wj * mj1);
    const T gg2 = T(0.5) * (wi * mi2 + wj * mj2);
    const T w0 = i.v(0) - j.v(0), w1 = i.v(1) - j.v(1), w2 = i.v(2) - j.v(2);
    const T vg = w0 * gg0 + w1 * gg1 + w2 * gg2;
    // eq. 12: the switch on v.r (printed) or v.g (dissipative); mu from v.eta, eta = G r
    const T vs = PAPER ? w0 * y0 + w1 * y1 + w2 * y2 : vg;
    const T vei = w0 * (i.g(0) * y0 + i.g(1) * y1 + i.g(2) * y2) +
        w1 * (i.g(3) * y0 + i.g(4) * y1 + i.g(5) * y2) +
        w2 * (i.g(6) * y0 + i.g(7) * y1 + i.g(8) * y2);
    const T vej = w0 * (j.g(0) * y0 + j.g(1) * y1 + j.g(2) * y2) +
        w1 * (j.g(3) * y0 + j.g(4) * y1 + j.g(5) * y2) +
        w2 * (j.g(6) * y0 + j.g(7) * y1 + j.g(8) * y2);
    // mu = v.eta / (|eta|^2 + eps^2) on both sides with one division
    const T di = e2i + p.eps2, dj = e2j + p.eps2, dij = T(1.0) / (di * dj);
    T mui = vei * dj * dij, muj = vej * di * dij;
    if (!PAPER) mui = -std::fabs(mui), muj = -std::fabs(muj);
    const T cij = T(0.5) * (i.c() + j.c());
    const T Pv = T(0.5) * ((-p.alpha_Pi * cij * mui + p.beta_Pi * mui * mui) * i.irho() +
                           (-p.alpha_Pi * cij * muj + p.beta_Pi * muj * muj) * j.irho());
    const T Pi = (PAPER ? vs < T(0.0) : vs > T(0.0)) ? Pv : T(0.0);
    // A = sr_i + sr_j - Pi I (symmetric), Ag = A g
    const T Axx = i.sr(0) + j.sr(0) - Pi, Ayy = i.sr(1) + j.sr(1) - Pi,
            Azz = i.sr(2) + j.sr(2) - Pi;
    const T Axy = i.sr(3) + j.sr(3), Axz = i.sr(4) + j.sr(4), Ayz = i.sr(5) + j.sr(5);
    const T Ag0 = Axx * gg0 + Axy * gg1 + Axz * gg2;
    const T Ag1 = Axy * gg0 + Ayy * gg1 + Ayz * gg2;
    const T Ag2 = Axz * gg0 + Ayz * gg1 + Azz * gg2;
    t.g[0] = gg0, t.g[1] = gg1, t.g[2] = gg2;
    t.v[0] = w0, t.v[1] = w1, t.v[2] = w2;
    t.Pi = Pi;
    t.Ag[0] = Ag0, t.Ag[1] = Ag1, t.Ag[2] = Ag2;
    t.vg = vg;
    t.vAg = w0 * Ag0 + w1 * Ag1 + w2 * Ag2;
    return t;
  }

}    // namespace paireval
}    // namespace asphtribo

#endif
