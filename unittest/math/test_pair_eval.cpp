// Unit test of the pair evaluator of pair_style asph (asph_pair_eval.h), pair by pair,
// against the Eigen reference (asph_pair_reference.h): an atom's record (prepare_side),
// the kernel and its gradient on both sides, the artificial viscosity in both forms,
// A_ij g, and the pair's rates of both atoms (pair_rates: f, drho, du, L, the virial
// and the viscous heating), in double and in float (precision mixed). No LAMMPS. Each
// test states the bug it catches.

#include "asph_pair_eval.h"
#include "asph_pair_reference.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace am = asphtribo::math;
namespace pe = asphtribo::paireval;
using am::Mat3;
using am::Vec3;

namespace {

constexpr double ALPHA_W = 0.1, H_CR = 1.4, A_PI = 2.0, B_PI = 5.0, EPS = 0.01;

// one atom of a pair: what the reference takes, and the evaluator's values from it
struct Atom {
  Mat3 G, sr;    // sr = sigma/rho^2
  Vec3 v;
  double rho, c, m;
};

Atom random_atom(std::mt19937 &gen)
{
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Atom a;
  const Mat3 Q =
      Eigen::AngleAxisd(3.0 * U(gen), Vec3(U(gen), U(gen), U(gen)).normalized()).toRotationMatrix();
  const Vec3 ev(0.2 + 0.1 * U(gen), 0.2 + 0.1 * U(gen), 0.15 + 0.1 * U(gen));
  a.G = am::symmetrize(Q.transpose() * ev.asDiagonal() * Q);
  a.rho = 2.2 * (1.0 + 0.05 * U(gen));
  const double p = am::eos_pressure(H_CR, a.rho, 10.0 * (1.0 + 0.5 * U(gen)));
  a.c = am::eos_sound_speed(H_CR, a.rho, p);
  Mat3 S;
  for (int k = 0; k < 9; ++k) S(k / 3, k % 3) = 5.0 * U(gen);
  a.sr = am::stress_over_rho2(p, am::symmetrize(S), a.rho);
  a.v = Vec3(U(gen), U(gen), U(gen));
  a.m = 1.0 + 0.2 * U(gen);
  return a;
}

const int VOIGT[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};

// the evaluator's record of an atom (prepare_side), rounded to T
template <typename T> pe::Side<T> side(const Atom &a, double norm)
{
  double g[9], sr[6], v[3];
  for (int k = 0; k < 9; ++k) g[k] = a.G(k / 3, k % 3);
  for (int k = 0; k < 6; ++k) sr[k] = a.sr(VOIGT[k][0], VOIGT[k][1]);
  for (int k = 0; k < 3; ++k) v[k] = a.v[k];
  const pe::Side<double> s = pe::prepare_side(g, a.G.determinant(), norm, sr, a.c, a.rho, a.m, v);
  pe::Side<T> t;
  for (int k = 0; k < pe::NSIDE; ++k) t.field[k] = T(s.field[k]);
  return t;
}

double abs_norm(const Mat3 &A, const Vec3 &g) { return (A.cwiseAbs() * g.cwiseAbs()).norm(); }

// |got - want| within tol of the scale of the term (the sum of the magnitudes it is
// made of, so that a cancellation does not ask float for more than it can give)
void expect_near_scaled(double got, double want, double scale, double tol, const char *what,
                        int pair)
{
  EXPECT_LE(std::fabs(got - want), tol * scale)
      << what << " of pair " << pair << ": " << got << " vs " << want << " (scale " << scale << ")";
}

// the sink of the double loop: each side's force its own product (no SHARED_FORCE)
template <typename T> struct OwnRates : pe::Rates<T> {
  static constexpr bool SHARED_FORCE = false;
};

template <typename T, pe::Visc VISC> void compare_pairs(double tol)
{
  constexpr bool PAPER = VISC == pe::Visc::paper;
  const am::KernelParams kp = am::kernel_params(ALPHA_W);
  const am::ViscParams vp = {A_PI, B_PI, EPS};
  const pe::Params<T> prm = {T(ALPHA_W), T(kp.eta_cut * kp.eta_cut), T(A_PI), T(B_PI),
                             T(EPS * EPS)};
  std::mt19937 gen(PAPER ? 31u : 32u);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int in_kernel = 0, one_side = 0, viscous = 0, skipped = 0;
  const int npairs = 2000;
  for (int n = 0; n < npairs; ++n) {
    const Atom i = random_atom(gen), j = random_atom(gen);
    // r out to beyond the longest semi-axis (eta_cut / 0.05), so that some pairs are
    // within one side's kernel only and some within none
    const Vec3 r = Vec3(U(gen), U(gen), U(gen)).normalized() * 40.0 * std::fabs(U(gen));
    const T y[3] = {T(r[0]), T(r[1]), T(r[2])};
    const Vec3 rt(y[0], y[1], y[2]);    // the separation the evaluator sees
    const am::KernelSide si = am::kernel_side(kp, i.G, i.G.determinant(), rt);
    const am::KernelSide sj = am::kernel_side(kp, j.G, j.G.determinant(), rt);
    const am::KernelPair k = am::kernel_pair(si, sj);
    const Vec3 vij = i.v - j.v;
    // near the viscosity switch, float's rounding of the inputs may switch otherwise
    const double vs = PAPER ? vij.dot(rt) : vij.dot(k.gradW);
    if (sizeof(T) < sizeof(double) && std::fabs(vs) < 1e-4 * vij.norm() * (PAPER ? rt.norm() : k.gradW.norm())) {
      ++skipped;
      continue;
    }
    const double Pi = PAPER ? am::visc_Pi_pair(vp, vij, rt, si.eta, sj.eta, i.c, j.c, i.rho, j.rho)
                            : am::visc_Pi_pair_dissipative(vp, vij, k.gradW, si.eta, sj.eta, i.c,
                                                           j.c, i.rho, j.rho);
    const Mat3 A = am::pair_tensor(i.sr, j.sr, Pi);

    const pe::Terms<T> t =
        pe::pair_eval<T, VISC>(true, y[0], y[1], y[2], side<T>(i, kp.norm), side<T>(j, kp.norm), prm);
    // its rates, both sides weighted in (wj = 1) and j's side off (wj = 0)
    pe::Rates<T> pr, pr0;
    pe::pair_rates(t, y[0], y[1], y[2], side<T>(i, kp.norm), side<T>(j, kp.norm), T(1.0), pr);
    pe::pair_rates(t, y[0], y[1], y[2], side<T>(i, kp.norm), side<T>(j, kp.norm), T(0.0), pr0);

    const bool ini = si.eta2 <= kp.eta_cut * kp.eta_cut, inj = sj.eta2 <= kp.eta_cut * kp.eta_cut;
    in_kernel += ini || inj;
    one_side += ini != inj;
    viscous += (ini || inj) && Pi != 0.0;
    // (a pair at the edge of a kernel may be in or out in float)
    const double edge = std::min(std::fabs(si.eta2 / (kp.eta_cut * kp.eta_cut) - 1.0),
                                 std::fabs(sj.eta2 / (kp.eta_cut * kp.eta_cut) - 1.0));
    if (sizeof(T) < sizeof(double) && edge < 1e-4) continue;
    EXPECT_EQ(t.kernel, ini || inj) << "pair " << n;
    if (!(ini || inj)) {
      EXPECT_EQ(t.W, T(0.0));
      for (int d = 0; d < 3; ++d) EXPECT_EQ(t.g[d], T(0.0)) << "pair " << n;
      EXPECT_EQ(t.Pi * t.vg, T(0.0));
      for (int q = 0; q < pe::NACC; ++q) EXPECT_EQ(pr.i[q] == T(0.0) && pr.j[q] == T(0.0), true) << q;
      EXPECT_EQ(pr.heat, T(0.0));
      continue;
    }

    const double sg = 0.5 * (si.gradW.norm() + sj.gradW.norm());
    expect_near_scaled(t.W, k.W, 0.5 * (si.W + sj.W), tol, "W_ij", n);
    for (int d = 0; d < 3; ++d) expect_near_scaled(t.g[d], k.gradW[d], sg, tol, "grad W", n);
    for (int d = 0; d < 3; ++d) EXPECT_EQ(t.v[d], T(i.v[d]) - T(j.v[d]));
    // Pi: scale from the magnitudes of its terms on both sides
    auto pi_scale = [&](const Vec3 &eta, double rho) {
      const double mu = std::fabs(am::visc_mu(vij, eta, EPS));
      return (A_PI * 0.5 * (i.c + j.c) * mu + B_PI * mu * mu) / rho;
    };
    const double sPi = 0.5 * (pi_scale(si.eta, i.rho) + pi_scale(sj.eta, j.rho));
    expect_near_scaled(t.Pi, Pi, sPi, tol, "Pi_ij", n);
    // A_ij g, scaled by |sr_i| + |sr_j| + |Pi| (entry-wise) times |g|
    const Mat3 Aabs = i.sr.cwiseAbs() + j.sr.cwiseAbs() + std::fabs(Pi) * Mat3::Identity();
    const double sAg = abs_norm(Aabs, k.gradW);
    for (int d = 0; d < 3; ++d) expect_near_scaled(t.Ag[d], (A * k.gradW)[d], sAg, tol, "A g", n);
    // the pair's rates of both atoms
    const double mm = i.m * j.m;
    const Vec3 fi = i.m * am::pair_accel(j.m, A, k.gradW);
    for (int d = 0; d < 3; ++d) {
      expect_near_scaled(pr.i[pe::AF + d], fi[d], mm * sAg, tol, "f_i", n);
      EXPECT_EQ(pr.j[pe::AF + d], -pr.i[pe::AF + d]) << "f_j = -f_i, pair " << n;
    }
    OwnRates<T> po;
    pe::pair_rates(t, y[0], y[1], y[2], side<T>(i, kp.norm), side<T>(j, kp.norm), T(1.0), po);
    for (int d = 0; d < 3; ++d) {
      expect_near_scaled(po.i[pe::AF + d], fi[d], mm * sAg, tol, "f_i, own product", n);
      expect_near_scaled(-po.j[pe::AF + d], fi[d], mm * sAg, tol, "-f_j, own product", n);
    }
    for (int q = pe::AF + 3; q < pe::NACC; ++q) {    // the other rates are the same
      EXPECT_EQ(po.i[q], pr.i[q]) << "i's rate " << q << ", pair " << n;
      EXPECT_EQ(po.j[q], pr.j[q]) << "j's rate " << q << ", pair " << n;
    }
    // v_ij's scale is |v_i| + |v_j|: the evaluator takes v_i and v_j rounded to T, and
    // their difference loses what the rounding left where they nearly cancel
    const Vec3 vabs = i.v.cwiseAbs() + j.v.cwiseAbs();
    const double sv = vabs.dot(k.gradW.cwiseAbs());
    expect_near_scaled(pr.i[pe::ADRHO], am::pair_drho(j.m, vij, k.gradW), j.m * sv, tol,
                       "drho_i/dt", n);
    expect_near_scaled(pr.j[pe::ADRHO], am::pair_drho(i.m, vij, k.gradW), i.m * sv, tol,
                       "drho_j/dt", n);
    const double svAg = (vabs.transpose() * Aabs * k.gradW.cwiseAbs())(0);
    expect_near_scaled(pr.i[pe::ADU], am::pair_du(j.m, vij, A, k.gradW), 0.5 * j.m * svAg, tol,
                       "du_i/dt", n);
    expect_near_scaled(pr.j[pe::ADU], am::pair_du(i.m, vij, A, k.gradW), 0.5 * i.m * svAg, tol,
                       "du_j/dt", n);
    const Mat3 Li = am::pair_velgrad(j.m, j.rho, vij, k.gradW);
    const Mat3 Lj = am::pair_velgrad(i.m, i.rho, vij, k.gradW);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const double s = vabs[a] * sg;
        expect_near_scaled(pr.i[pe::AL + 3 * a + b], Li(a, b), j.m / j.rho * s, tol, "L_i", n);
        expect_near_scaled(pr.j[pe::AL + 3 * a + b], Lj(a, b), i.m / i.rho * s, tol, "L_j", n);
      }
    // the virial: half of r (x) f_i on each atom
    for (int k6 = 0; k6 < 6; ++k6) {
      const int a = VOIGT[k6][0], b = VOIGT[k6][1];
      const double want = 0.5 * rt[a] * fi[b], scale = 0.5 * std::fabs(rt[a]) * mm * sAg;
      expect_near_scaled(pr.i[pe::AV + k6], want, scale, tol, "virial of i", n);
      expect_near_scaled(pr.j[pe::AV + k6], want, scale, tol, "virial of j", n);
    }
    // the viscous heating m_i du_i + m_j du_j of the Pi term
    expect_near_scaled(pr.heat, mm * Pi * vij.dot(k.gradW), mm * (std::fabs(Pi) + sPi) * sv, tol,
                       "viscous heating", n);
    // wj = 0: j's side nothing, i's the same, half the heating
    for (int q = 0; q < pe::NACC; ++q) {
      EXPECT_EQ(pr0.j[q], T(0.0)) << "rate " << q << " of j with wj = 0, pair " << n;
      EXPECT_EQ(pr0.i[q], pr.i[q]) << "rate " << q << " of i with wj = 0, pair " << n;
    }
    EXPECT_EQ(pr0.heat, T(0.5) * pr.heat);
  }
  // the sample covers both kernels, one side only, none, and both viscosity branches
  EXPECT_GT(in_kernel, npairs / 4);
  EXPECT_GT(one_side, npairs / 50);
  EXPECT_LT(in_kernel, npairs - npairs / 20);
  EXPECT_GT(viscous, in_kernel / 10);
  EXPECT_LT(viscous, in_kernel - in_kernel / 10);
  EXPECT_LT(skipped, npairs / 100);
}

}    // namespace

// Catches: any term of the evaluator (kernel side or its cut, gradient, mu, the
// viscosity switch or sign of either form, c_ij, the stress tensor, A g, v.g, v.A g)
// differing from the reference formula, in double to round-off.
TEST(PairEval, MatchesReferenceDoubleDissipative)
{
  compare_pairs<double, pe::Visc::dissipative>(1e-12);
}
TEST(PairEval, MatchesReferenceDoublePaper) { compare_pairs<double, pe::Visc::paper>(1e-12); }

// Catches: a term of the float evaluator (precision mixed) beyond float round-off: a
// constant or an intermediate that needs double, a float overflow or underflow in the
// kernel's exp.
TEST(PairEval, MatchesReferenceFloatDissipative)
{
  compare_pairs<float, pe::Visc::dissipative>(2e-5);
}
TEST(PairEval, MatchesReferenceFloatPaper) { compare_pairs<float, pe::Visc::paper>(2e-5); }

// Catches: a masked lane (in = false: out of the cutoff, the self pair's lower
// triangle, a ghost pair of the other rank) adding anything: the loop adds every
// lane's terms unconditionally.
TEST(PairEval, MaskedPairAddsExactZeros)
{
  const am::KernelParams kp = am::kernel_params(ALPHA_W);
  std::mt19937 gen(33u);
  const Atom i = random_atom(gen), j = random_atom(gen);
  for (int paper = 0; paper < 2; ++paper) {
    const pe::Params<double> prm = {ALPHA_W, kp.eta_cut * kp.eta_cut, A_PI, B_PI, EPS * EPS};
    const pe::Side<double> si = side<double>(i, kp.norm), sj = side<double>(j, kp.norm);
    const pe::Terms<double> t =
        paper ? pe::pair_eval<double, pe::Visc::paper>(false, 0.3, -0.2, 0.1, si, sj, prm)
              : pe::pair_eval<double, pe::Visc::dissipative>(false, 0.3, -0.2, 0.1, si, sj, prm);
    EXPECT_FALSE(t.kernel);
    EXPECT_EQ(t.W, 0.0);
    EXPECT_EQ(t.vg, 0.0);
    EXPECT_EQ(t.vAg, 0.0);
    for (int d = 0; d < 3; ++d) {
      EXPECT_EQ(t.g[d], 0.0);
      EXPECT_EQ(t.Ag[d], 0.0);
    }
    // (Pi itself may be > 0 in the printed form, whose switch is v.r: it multiplies g)
    if (!paper) {
      EXPECT_EQ(t.Pi, 0.0);
    }
    pe::Rates<double> r;
    pe::pair_rates(t, 0.3, -0.2, 0.1, si, sj, 1.0, r);
    for (int q = 0; q < pe::NACC; ++q) {
      EXPECT_EQ(r.i[q], 0.0) << q;
      EXPECT_EQ(r.j[q], 0.0) << q;
    }
    EXPECT_EQ(r.heat, 0.0);
  }
}

// Catches: an atom's record (prepare_side) with a wrong G^T G, normalisation, 1/rho or
// m/rho, a field in the wrong place, and a padding record that is not finite with W = 0
// (a padding lane's pairs must add exact zeros).
TEST(PairEval, PrepareSideAndPadding)
{
  const am::KernelParams kp = am::kernel_params(ALPHA_W);
  std::mt19937 gen(34u);
  const Atom a = random_atom(gen);
  const pe::Side<double> s = side<double>(a, kp.norm);
  const Mat3 gg = a.G.transpose() * a.G;
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(s.gg(k), gg(VOIGT[k][0], VOIGT[k][1]), 1e-15) << k;
    EXPECT_EQ(s.sr(k), a.sr(VOIGT[k][0], VOIGT[k][1])) << k;
  }
  for (int k = 0; k < 9; ++k) EXPECT_EQ(s.g(k), a.G(k / 3, k % 3)) << k;
  for (int k = 0; k < 3; ++k) EXPECT_EQ(s.v(k), a.v[k]) << k;
  EXPECT_DOUBLE_EQ(s.wn(), kp.norm * a.G.determinant());
  EXPECT_EQ(s.c(), a.c);
  EXPECT_DOUBLE_EQ(s.irho(), 1.0 / a.rho);
  EXPECT_EQ(s.m(), a.m);
  EXPECT_DOUBLE_EQ(s.mrho(), a.m / a.rho);
  const pe::Side<double> pad = pe::pad_side();
  EXPECT_EQ(pad.wn(), 0.0);
  for (int k = 0; k < pe::NSIDE; ++k) EXPECT_TRUE(std::isfinite(pad.f(k))) << k;
  for (int k = 0; k < 6; ++k) EXPECT_EQ(pad.gg(k), k < 3 ? 1.0 : 0.0) << k;
}
