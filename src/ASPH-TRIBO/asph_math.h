/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: pointwise math of the adaptive SPH model (no LAMMPS, no state).

   Equation numbers are those of Le Van Sang, Sugimura, Washizu, "Friction of
   the microscale silica ... adaptive smoothed particle hydrodynamics"; the
   errata are those listed in doc/model.md (section 13).

   The terms of a pair (kernel on both sides, viscosity, pair rates) are in
   asph_pair_eval.h, in scalars for the vectorised pair loop; the unit tests
   check them against an Eigen reference (unittest/math/asph_pair_reference.h).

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

// ---------------------------------------------------------------- EOS (eq. 12 text, doc/model.md section 4)

inline double eos_pressure(double h_cr, double rho, double u) { return (h_cr - 1.0) * rho * u; }

// max(0, .) keeps c real at u = 0 (the paper gives no initial u) and for u < 0
inline double eos_sound_speed(double h_cr, double rho, double p)
{
  return std::sqrt(std::fmax(0.0, h_cr * p / rho));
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
