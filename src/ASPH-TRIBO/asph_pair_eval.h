/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: the physics of one pair of pair_style asph, in scalars (no
   LAMMPS, no Eigen, nothing from std::), for the vectorised pair loop
   (pair_asph_loop.h), which only loads, masks and adds what this file returns.

   - One atom: prepare_side() makes the record a pair reads of an atom (Side:
     G, G^T G, the kernel's normalisation times det G, sigma/rho^2, c, 1/rho, m,
     m/rho, v; the fields enum), pad_side() that of a padding lane.
   - One pair: pair_eval() takes the separation r = x_i - x_j and both atoms'
     records and returns the pair's terms (Terms): the kernel on both sides
     (eq. 10, 11) and its pair average (sec. 2.1), g = grad_i W_ij, the artificial
     viscosity Pi_ij (eq. 12, printed or dissipative form), A_ij =
     sigma_i/rho_i^2 + sigma_j/rho_j^2 - Pi_ij I (eq. 2, 13) applied to g, v.g
     and v.A g.
   - Its rates: pair_rates() turns the terms into the pair's share of the
     accumulators (the rates enum) of both atoms, with their masses and signs,
     and hands each to a sink (the loop's sums, or Rates).
     A_ij is the same for (i,j) and (j,i) and g changes sign, so, with v = v_i - v_j,
       f_i       = m_i m_j A g         f_j       = -f_i                  (eq. 2)
       drho_i/dt = m_j v.g             drho_j/dt = m_i v.g               (eq. 1)
       du_i/dt   = -1/2 m_j v.A g      du_j/dt   = -1/2 m_i v.A g        (eq. 3)
       L_i^ab    = -(m_j/rho_j) v^a g^b   L_j^ab = -(m_i/rho_i) v^a g^b  (eq. 5)
       virial    = 1/2 r (x) f_i on each atom (as LAMMPS' ev_tally_xyz)
     and the viscous heating m_i du_i + m_j du_j of the Pi term, m_i m_j Pi v.g.
   The unit tests compare pair_eval and pair_rates, pair by pair, with the Eigen
   reference (unittest/math/asph_pair_reference.h).

   Masked pairs: with in = false (the loop's lanes out of the cutoff, the self
   pair's lower triangle, a ghost pair of the other rank, padding) both kernel
   sides are 0, g is an exact zero and so is every rate, so the loop adds every
   lane's rates unconditionally.

   Every function here is ASPH_PAIR_FN (asph_pair_fn.h). The arithmetic is in
   the order of the loop's results: reordering it changes them in the last bits
   (and which products the compiler fuses into FMAs).
------------------------------------------------------------------------- */

#ifndef ASPHTRIBO_ASPH_PAIR_EVAL_H
#define ASPHTRIBO_ASPH_PAIR_EVAL_H

#include "asph_pair_fn.h"
#include "asph_vexp.h"

namespace asphtribo {
namespace paireval {

  // the viscosity form (pair_style asph visc): eq. 12 as printed, or the dissipative
  // form of doc/pair_asph.md ("Artificial viscosity")
  enum class Visc { dissipative, paper };

  // ---------------------------------------------------------------- one atom

  // the fields of an atom's record, each one value (a row of lanes in the loop's
  // cluster blocks, which add the position after them)
  enum {
    G = 0,        // 9, G row-major
    WN = 9,       // kernel_norm(alpha_W) det G: W(G r) = wn exp(-alpha_W |G r|^4)
    SR = 10,      // 6, sigma/rho^2, Voigt xx yy zz xy xz yz
    C = 16,       // sound speed
    IRHO = 17,    // 1 / rho
    M = 18,       // mass
    MRHO = 19,    // mass / rho
    V = 20,       // 3, velocity
    GG = 23,      // 6, G^T G (Voigt): |G r|^2 = r.(G^T G r), grad from G^T G r
    NSIDE = 29
  };

  // how the pair reads an atom: the accessors of any record D with D::f(k), its field k
  // (Side below; the pair loop's view of a lane of its blocks, pairloop::LaneSide, so
  // that each load stays where its value is used)
  template <class D, typename T> struct Fields {
    ASPH_PAIR_FN T gg(int k) const { return rec().f(GG + k); }
    ASPH_PAIR_FN T g(int k) const { return rec().f(G + k); }
    ASPH_PAIR_FN T wn() const { return rec().f(WN); }
    ASPH_PAIR_FN T sr(int k) const { return rec().f(SR + k); }
    ASPH_PAIR_FN T c() const { return rec().f(C); }
    ASPH_PAIR_FN T irho() const { return rec().f(IRHO); }
    ASPH_PAIR_FN T m() const { return rec().f(M); }
    ASPH_PAIR_FN T mrho() const { return rec().f(MRHO); }
    ASPH_PAIR_FN T v(int k) const { return rec().f(V + k); }
    ASPH_PAIR_FN const D &rec() const { return static_cast<const D &>(*this); }
  };

  // one atom's record, in T
  template <typename T> struct Side : Fields<Side<T>, T> {
    T field[NSIDE];
    ASPH_PAIR_FN T f(int k) const { return field[k]; }
  };

  // the record of an atom from its per-atom values: G (row-major), det G, the kernel's
  // normalisation kernel_norm(alpha_W), sigma/rho^2 (Voigt), c, rho, m, v
  ASPH_PAIR_FN Side<double> prepare_side(const double *g, double detG, double norm,
                                         const double *sr, double c, double rho, double m,
                                         const double *v)
  {
    Side<double> s;
    for (int k = 0; k < 9; ++k) s.field[G + k] = g[k];
    s.field[WN] = norm * detG;
    for (int k = 0; k < 6; ++k) s.field[SR + k] = sr[k];
    s.field[C] = c;
    s.field[IRHO] = 1.0 / rho;
    s.field[M] = m;
    s.field[MRHO] = m / rho;
    for (int a = 0; a < 3; ++a) s.field[V + a] = v[a];
    // G^T G, Voigt xx yy zz xy xz yz: (G^T G)_ab = sum_k G_ka G_kb
    const int ab[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
    for (int k = 0; k < 6; ++k) {
      const int a = ab[k][0], b = ab[k][1];
      s.field[GG + k] = g[a] * g[b] + g[3 + a] * g[3 + b] + g[6 + a] * g[6 + b];
    }
    return s;
  }

  // a padding lane's record: finite (a pair with it stays finite), W = 0, G = I; the
  // loop puts it far outside every cutoff, so its pairs are masked
  ASPH_PAIR_FN Side<double> pad_side()
  {
    const double id[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, zero[6] = {0, 0, 0, 0, 0, 0};
    return prepare_side(id, 0.0, 0.0, zero, 1.0, 1.0, 1.0, zero);
  }

  // ---------------------------------------------------------------- one pair

  template <typename T> struct Params {
    T alpha_W;    // eq. 10
    T etacut2;    // eta_cut^2: the kernel is 0 beyond |G r| = eta_cut
    T alpha_Pi, beta_Pi, eps2;    // eq. 12, eps2 = eps^2
  };

  // the terms of one pair (symbols of the header comment)
  template <typename T> struct Terms {
    bool kernel;    // in, and |G r| <= eta_cut on i's or on j's side
    T W;            // W_ij (no rate uses it)
    T g[3];         // grad_i W_ij
    T v[3];         // v_ij = v_i - v_j
    T Pi;           // Pi_ij
    T Ag[3];        // A_ij g
    T vg;           // v_ij . g
    T vAg;          // v_ij . A_ij g
  };

  template <typename T, Visc VISC, class SideI, class SideJ>
  ASPH_PAIR_FN Terms<T> pair_eval(bool in, T y0, T y1, T y2, const SideI &i, const SideJ &j,
                                  const Params<T> &p)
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
    if (!PAPER) mui = -math::abs_of(mui), muj = -math::abs_of(muj);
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

  // ---------------------------------------------------------------- its rates

  // the accumulators of an atom, the rates a pair adds to. The loop sums those in
  // [ADRHO, AV) in T over a few pairs first (precision mixed), the others in double
  // pair by pair (so that f_j is exactly -f_i); the virial last (only the loop with
  // the per-pair virial sums [AV, NACC))
  enum {
    AF = 0,       // 3, force (eq. 2; m dv/dt)
    ADRHO = 3,    // drho/dt (eq. 1)
    ADU = 4,      // du/dt (eq. 3)
    AL = 5,       // 9, velocity gradient L, row-major (eq. 5)
    AV = 14,      // 6, per-atom virial, Voigt xx yy zz xy xz yz
    NACC = 20
  };

  // pair_rates hands each rate to a sink as it is made (in the order the pair loop adds
  // them, so that each value is added and dropped early): add.add_i(k, x) adds x to
  // accumulator k of atom i, add.add_j(k, x) to that of j, add.sub_j(k, x) subtracts it
  // from that of j, add.add_heat(x) the viscous heating; add.add_i_mi(k, mi, x) adds
  // m_i x to i's (a sink that sums one atom i's pairs may multiply by m_i once, at the
  // end). Sink::SHARED_FORCE: the force is made once for both atoms, so that j gets
  // exactly minus what i gets (the float sums of precision mixed, where f_i is converted
  // to double once); otherwise each side's force is its own product, which the compiler
  // fuses into its sum. Rates is the sink that keeps them (the unit tests); the loop's
  // sink adds them to its sums (pairloop::LaneSums).
  template <typename T> struct Rates {
    T i[NACC];    // atom i's share, by accumulator
    T j[NACC];    // atom j's, times wj
    T heat;       // viscous heating of the sides weighted in: (1 + wj)/2 m_i m_j Pi v.g
    static constexpr bool SHARED_FORCE = true;
    ASPH_PAIR_FN void add_i(int k, T x) { i[k] = x; }
    ASPH_PAIR_FN void add_i_mi(int k, T mi, T x) { i[k] = mi * x; }
    ASPH_PAIR_FN void add_j(int k, T x) { j[k] = x; }
    ASPH_PAIR_FN void sub_j(int k, T x) { j[k] = -x; }
    ASPH_PAIR_FN void add_heat(T x) { heat = x; }
  };

  // the rates of both atoms (header comment) of the pair with terms t (pair_eval) and
  // separation y, into the sink add; wj weighs j's side (the loop: 0 where j is a ghost
  // whose own rank adds this pair to it, newton off; otherwise 1)
  template <typename T, class SideI, class SideJ, class Sink>
  ASPH_PAIR_FN void pair_rates(const Terms<T> &t, T y0, T y1, T y2, const SideI &i,
                               const SideJ &j, T wj, Sink &add)
  {
    // (each value is made where it is first used: one made early stays live, in a
    // register or on the stack, until then)
    const T mi = i.m(), mj = j.m();
    // i: eq. 2, eq. 1 (sign erratum), eq. 3 (Pi sign erratum), eq. 5
    if (Sink::SHARED_FORCE)
      add.add_i(AF, mj * mi * t.Ag[0]), add.add_i(AF + 1, mj * mi * t.Ag[1]),
          add.add_i(AF + 2, mj * mi * t.Ag[2]);
    else
      add.add_i_mi(AF, mi, mj * t.Ag[0]), add.add_i_mi(AF + 1, mi, mj * t.Ag[1]),
          add.add_i_mi(AF + 2, mi, mj * t.Ag[2]);
    add.add_i(ADRHO, mj * t.vg);
    add.add_i(ADU, T(-0.5) * mj * t.vAg);
    const T cLi = -j.mrho();
    const T ci0 = cLi * t.v[0], ci1 = cLi * t.v[1], ci2 = cLi * t.v[2];
    add.add_i(AL, ci0 * t.g[0]), add.add_i(AL + 1, ci0 * t.g[1]), add.add_i(AL + 2, ci0 * t.g[2]);
    add.add_i(AL + 3, ci1 * t.g[0]), add.add_i(AL + 4, ci1 * t.g[1]), add.add_i(AL + 5, ci1 * t.g[2]);
    add.add_i(AL + 6, ci2 * t.g[0]), add.add_i(AL + 7, ci2 * t.g[1]), add.add_i(AL + 8, ci2 * t.g[2]);
    // m_i du_i + m_j du_j from the Pi term: 1/2 m_i m_j Pi v.g on each side
    const T mm = mj * mi;
    add.add_heat((T(0.5) + T(0.5) * wj) * mm * t.Pi * t.vg);
    // j: the same with the masses swapped, the force with the opposite sign
    const T wmm = wj * mm;
    if (Sink::SHARED_FORCE)    // (i's value again: f_j = -f_i exactly)
      add.sub_j(AF, wj * (mm * t.Ag[0])), add.sub_j(AF + 1, wj * (mm * t.Ag[1])),
          add.sub_j(AF + 2, wj * (mm * t.Ag[2]));
    else
      add.sub_j(AF, wmm * t.Ag[0]), add.sub_j(AF + 1, wmm * t.Ag[1]),
          add.sub_j(AF + 2, wmm * t.Ag[2]);
    add.add_j(ADRHO, wj * mi * t.vg);
    add.add_j(ADU, wj * T(-0.5) * mi * t.vAg);
    const T cLj = -wj * i.mrho();
    const T cj0 = cLj * t.v[0], cj1 = cLj * t.v[1], cj2 = cLj * t.v[2];
    add.add_j(AL, cj0 * t.g[0]), add.add_j(AL + 1, cj0 * t.g[1]), add.add_j(AL + 2, cj0 * t.g[2]);
    add.add_j(AL + 3, cj1 * t.g[0]), add.add_j(AL + 4, cj1 * t.g[1]), add.add_j(AL + 5, cj1 * t.g[2]);
    add.add_j(AL + 6, cj2 * t.g[0]), add.add_j(AL + 7, cj2 * t.g[1]), add.add_j(AL + 8, cj2 * t.g[2]);
    // the virial: r (x) f_i, Voigt, half to each side
    const T v0 = y0 * t.Ag[0], v1 = y1 * t.Ag[1], v2 = y2 * t.Ag[2], v3 = y0 * t.Ag[1],
            v4 = y0 * t.Ag[2], v5 = y1 * t.Ag[2];
    const T hi = T(0.5) * mj, hj = T(0.5) * wmm;
    add.add_i_mi(AV, mi, hi * v0), add.add_i_mi(AV + 1, mi, hi * v1);
    add.add_i_mi(AV + 2, mi, hi * v2), add.add_i_mi(AV + 3, mi, hi * v3);
    add.add_i_mi(AV + 4, mi, hi * v4), add.add_i_mi(AV + 5, mi, hi * v5);
    add.add_j(AV, hj * v0), add.add_j(AV + 1, hj * v1), add.add_j(AV + 2, hj * v2);
    add.add_j(AV + 3, hj * v3), add.add_j(AV + 4, hj * v4), add.add_j(AV + 5, hj * v5);
  }

}    // namespace paireval
}    // namespace asphtribo

#endif
