/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: pointwise math of the adaptive SPH model (no LAMMPS, no state).

   Equation numbers are those of Le Van Sang, Sugimura, Washizu, "Friction of
   the microscale silica ... adaptive smoothed particle hydrodynamics"; the
   errata are those listed in doc/model.md (section 13).

   Tensor layout (the only place it is written down):
     G  full 3x3, row-major, double[9]:   G[3*a + b] = G^ab
     S  symmetric, Voigt, double[6]:      xx yy zz xy xz yz
   Only load_/store_ helpers below touch these arrays.
------------------------------------------------------------------------- */

#ifndef ASPHTRIBO_ASPH_MATH_H
#define ASPHTRIBO_ASPH_MATH_H

#include <Eigen/Dense>
#include <cmath>

namespace asphtribo {
namespace math {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;    // M_PI is not standard C++

// ---------------------------------------------------------------- layout

inline Mat3 load_mat9(const double *g)
{
  Mat3 G;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) G(a, b) = g[3 * a + b];
  return G;
}

inline void store_mat9(const Mat3 &G, double *g)
{
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) g[3 * a + b] = G(a, b);
}

inline Mat3 load_sym6(const double *s)
{
  Mat3 S;
  S << s[0], s[3], s[4],
       s[3], s[1], s[5],
       s[4], s[5], s[2];
  return S;
}

// stores the symmetric part, so a round-off asymmetry of S is not kept
inline void store_sym6(const Mat3 &S, double *s)
{
  s[0] = S(0, 0);
  s[1] = S(1, 1);
  s[2] = S(2, 2);
  s[3] = 0.5 * (S(0, 1) + S(1, 0));
  s[4] = 0.5 * (S(0, 2) + S(2, 0));
  s[5] = 0.5 * (S(1, 2) + S(2, 1));
}

inline Vec3 load_vec3(const double *x) { return Vec3(x[0], x[1], x[2]); }

inline Mat3 symmetrize(const Mat3 &A) { return 0.5 * (A + A.transpose()); }

// smallest eigenvalue of the symmetric part; > 0 iff G is SPD
inline double min_eigenvalue(const Mat3 &G)
{
  Eigen::SelfAdjointEigenSolver<Mat3> es(symmetrize(G), Eigen::EigenvaluesOnly);
  return es.eigenvalues()(0);    // ascending order
}

inline bool is_spd(const Mat3 &G)
{
  return G.isApprox(G.transpose(), 1e-12) && symmetrize(G).llt().info() == Eigen::Success;
}

// ---------------------------------------------------------------- kernel (eq. 10, 11)

// alpha_W^(3/4) / (pi Gamma(3/4)): 4 pi int eta^2 exp(-alpha eta^4) deta = pi alpha^(-3/4) Gamma(3/4)
inline double kernel_norm(double alpha_W)
{
  return std::pow(alpha_W, 0.75) / (kPi * std::tgamma(0.75));
}

// |eta| at which W/W(0) = ratio: exp(-alpha eta^4) = ratio (1e-6 -> 3.43 for alpha_W = 0.1)
inline double default_eta_cut(double alpha_W, double ratio = 1.0e-6)
{
  return std::pow(std::log(1.0 / ratio) / alpha_W, 0.25);
}

// largest real-space semi-axis of the ellipsoid |G r| < eta_cut (G SPD)
inline double cutoff_semi_axis(const Mat3 &G, double eta_cut)
{
  return eta_cut / min_eigenvalue(G);
}

struct KernelParams {
  double alpha_W;    // eq. 10 exponent parameter (paper: 0.1)
  double norm;       // kernel_norm(alpha_W)
  double eta_cut;    // truncation radius in eta space
};

inline KernelParams kernel_params(double alpha_W, double eta_cut)
{
  return {alpha_W, kernel_norm(alpha_W), eta_cut};
}

inline KernelParams kernel_params(double alpha_W)
{
  return kernel_params(alpha_W, default_eta_cut(alpha_W));
}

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

// ---------------------------------------------------------------- EOS (eq. 12 text, doc/model.md section 4)

inline double eos_pressure(double h_cr, double rho, double u) { return (h_cr - 1.0) * rho * u; }

// max(0, .) keeps c real at u = 0 (the paper gives no initial u) and for u < 0
inline double eos_sound_speed(double h_cr, double rho, double p)
{
  return std::sqrt(std::fmax(0.0, h_cr * p / rho));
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

// ---------------------------------------------------------------- deviatoric stress (eq. 14-16)

inline Mat3 strain_rate(const Mat3 &L) { return 0.5 * (L + L.transpose()); }    // eq. 15
inline Mat3 spin(const Mat3 &L) { return 0.5 * (L - L.transpose()); }           // eq. 16

// eq. 14: S^ag R^bg + S^gb R^ag = (S R^T + R S)^ab = (R S - S R)^ab  (Jaumann rate)
inline Mat3 jaumann_dSdt(const Mat3 &S, const Mat3 &L, double mu_s)
{
  const Mat3 e = strain_rate(L), R = spin(L);
  return 2.0 * mu_s * (e - (e.trace() / 3.0) * Mat3::Identity()) + R * S - S * R;
}

// ---------------------------------------------------------------- initial shape (eq. 7-9)

// eq. 9 with the erratum T(3,1) = cos(theta) sin(psi) cos(phi) + sin(theta) sin(phi)
// (printed: sin(theta) ...; not orthogonal). Then T = Rx(theta) Ry(psi) Rz(phi) with
// passive (frame) rotations Rz(t) = [[c, s, 0], [-s, c, 0], [0, 0, 1]] etc.: phi turns
// about z and theta about x, the reverse of the paper's words. Row k of T is the
// k-th principal axis of the kernel in the lab frame.
inline Mat3 rotation_T(double phi, double psi, double theta)
{
  const double cf = std::cos(phi), sf = std::sin(phi);
  const double cp = std::cos(psi), sp = std::sin(psi);
  const double ct = std::cos(theta), st = std::sin(theta);
  Mat3 T;
  T << cp * cf, cp * sf, -sp,
       st * sp * cf - ct * sf, st * sp * sf + ct * cf, cp * st,
       ct * sp * cf + st * sf, ct * sp * sf - st * cf, cp * ct;
  return T;
}

inline Mat3 rotation_T_deg(double phi_deg, double psi_deg, double theta_deg)
{
  const double d = kPi / 180.0;
  return rotation_T(phi_deg * d, psi_deg * d, theta_deg * d);
}

// eq. 8: G(real) = T^T diag(G11, G22, G33) T, angles in degrees, the paper's tuple order
inline Mat3 shape_G(double G11, double G22, double G33, double phi_deg, double psi_deg,
                    double theta_deg)
{
  const Mat3 T = rotation_T_deg(phi_deg, psi_deg, theta_deg);
  return symmetrize(T.transpose() * Vec3(G11, G22, G33).asDiagonal() * T);
}

// ---------------------------------------------------------------- G evolution (eq. 4-6)
//
// dG/dt = Gamma G - G L (eq. 4; the paper's sigma^G is L, eq. 5). Gamma antisymmetric
// with Gamma G + G Gamma = G L - L^T G, which is what keeps dG/dt symmetric.

// eq. 6 layout in terms of the paper's three scalars
inline Mat3 gamma_matrix(double g12, double g31, double g23)
{
  Mat3 Gm;
  Gm << 0.0, g12, -g31,
        -g12, 0.0, g23,
        g31, -g23, 0.0;
  return Gm;
}

// the paper's closed forms (eq. 6 and below), indices 1-based as printed
inline Mat3 gamma_closed_form(const Mat3 &G, const Mat3 &L)
{
  const double G11 = G(0, 0), G22 = G(1, 1), G33 = G(2, 2);
  const double G21 = G(1, 0), G31 = G(2, 0), G32 = G(2, 1);
  auto s = [&L](int a, int b) { return L(a - 1, b - 1); };
  const double ga = (G11 + G22) * (G22 + G33) - G31 * G31;
  const double gb = (G22 + G33) * G32 + G21 * G31;
  const double gc = (G11 + G33) * (G22 + G33) - G21 * G21;
  // bracket shared by gamma_d, gamma_e and Gamma_23
  const double K = G21 * s(1, 3) + G22 * s(2, 3) - G32 * (s(2, 2) - s(3, 3)) - G31 * s(1, 2) -
      G33 * s(3, 2);
  const double gd = (G22 + G33) *
          (G11 * s(1, 2) - G21 * (s(1, 1) - s(2, 2)) + G31 * s(3, 2) - G22 * s(2, 1) -
           G32 * s(3, 1)) + G31 * K;
  const double ge = (G22 + G33) *
          (G11 * s(1, 3) + G21 * s(2, 3) - G31 * (s(1, 1) - s(3, 3)) - G32 * s(2, 1) -
           G33 * s(3, 1)) - G21 * K;
  const double den = ga * gc - gb * gb;
  const double g12 = (gc * gd - gb * ge) / den;
  const double g31 = (gb * gd - ga * ge) / den;
  const double g23 = (G31 * g12 + G21 * g31 + K) / (G22 + G33);
  return gamma_matrix(g12, g31, g23);
}

// the same Gamma from a direct solve: the map X -> X G + G X is linear on antisymmetric
// X; its upper off-diagonal entries (01, 02, 12) give 3 equations for (g12, g31, g23)
inline Mat3 gamma_solve(const Mat3 &G, const Mat3 &L)
{
  const Mat3 rhs = G * L - L.transpose() * G;
  auto upper = [](const Mat3 &X) { return Vec3(X(0, 1), X(0, 2), X(1, 2)); };
  Mat3 M;
  for (int k = 0; k < 3; ++k) {
    const Mat3 X = gamma_matrix(k == 0 ? 1.0 : 0.0, k == 1 ? 1.0 : 0.0, k == 2 ? 1.0 : 0.0);
    M.col(k) = upper(X * G + G * X);
  }
  const Vec3 g = M.partialPivLu().solve(upper(rhs));
  return gamma_matrix(g(0), g(1), g(2));
}

// eq. 4, with the closed-form Gamma (equal to gamma_solve: test GammaG.ClosedFormEqualsDirectSolve)
inline Mat3 dGdt(const Mat3 &G, const Mat3 &L) { return gamma_closed_form(G, L) * G - G * L; }

}    // namespace math
}    // namespace asphtribo

#endif
