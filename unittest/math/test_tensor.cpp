// Unit tests of the tensor math of ASPH-TRIBO: layout, orientation (eq. 7-9), G evolution
// (eq. 4-6), Jaumann stress rate (eq. 14-16), EOS and viscosity (eq. 12-13), pair rates
// (eq. 1-3). No LAMMPS: asph_math.h and the pair reference (asph_pair_reference.h) only.
// Each test states the bug it catches.

#include "asph_pair_math.h"
#include "asph_pair_reference.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <random>

using namespace asphtribo::math;

namespace {

std::mt19937 &rng()
{
  static std::mt19937 g(12345);
  return g;
}

double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng()); }

Mat3 random_matrix(double scale)
{
  Mat3 A;
  for (int k = 0; k < 9; ++k) A(k / 3, k % 3) = uni(-scale, scale);
  return A;
}

Mat3 random_spd()
{
  const Mat3 A = random_matrix(0.3);
  return A.transpose() * A + 0.05 * Mat3::Identity();
}

Mat3 random_sym_traceless(double scale)
{
  Mat3 S = symmetrize(random_matrix(scale));
  return S - (S.trace() / 3.0) * Mat3::Identity();
}

// exp(A) by scaling and squaring of a Taylor series (independent of the code under test)
Mat3 expm(const Mat3 &A)
{
  int k = 0;
  while (A.norm() / std::ldexp(1.0, k) > 0.25) ++k;
  const Mat3 B = A / std::ldexp(1.0, k);
  Mat3 E = Mat3::Identity(), term = Mat3::Identity();
  for (int n = 1; n < 20; ++n) {
    term = term * B / n;
    E += term;
  }
  for (int i = 0; i < k; ++i) E = E * E;
  return E;
}

// classical RK4 of dX/dt = f(X) over [0, t] in n steps
Mat3 rk4(const std::function<Mat3(const Mat3 &)> &f, Mat3 X, double t, int n)
{
  const double h = t / n;
  for (int s = 0; s < n; ++s) {
    const Mat3 k1 = f(X), k2 = f(X + 0.5 * h * k1), k3 = f(X + 0.5 * h * k2), k4 = f(X + h * k3);
    X += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return X;
}

double max_abs(const Mat3 &A) { return A.cwiseAbs().maxCoeff(); }

// eq. 9 exactly as printed: element (3,1) with sin(theta) where cos(theta) belongs
Mat3 rotation_T_as_printed(double phi, double psi, double theta)
{
  Mat3 T = rotation_T(phi, psi, theta);
  T(2, 0) = std::sin(theta) * std::sin(psi) * std::cos(phi) + std::sin(theta) * std::sin(phi);
  return T;
}

// passive (frame) rotations about x, y, z
Mat3 Rx(double t)
{
  return (Mat3() << 1, 0, 0, 0, std::cos(t), std::sin(t), 0, -std::sin(t), std::cos(t)).finished();
}
Mat3 Ry(double t)
{
  return (Mat3() << std::cos(t), 0, -std::sin(t), 0, 1, 0, std::sin(t), 0, std::cos(t)).finished();
}
Mat3 Rz(double t)
{
  return (Mat3() << std::cos(t), std::sin(t), 0, -std::sin(t), std::cos(t), 0, 0, 0, 1).finished();
}

constexpr double DEG = kPi / 180.0;

}    // namespace

// ---------------------------------------------------------------- layout

// Catches a column-major G or a Voigt order other than xx yy zz xy xz yz.
TEST(Layout, RoundTripAndOrder)
{
  const double g[9] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  const Mat3 G = load_mat9(g);
  EXPECT_EQ(G(0, 1), 2.0);
  EXPECT_EQ(G(1, 0), 4.0);
  EXPECT_EQ(G(2, 1), 8.0);
  double g2[9];
  store_mat9(G, g2);
  for (int k = 0; k < 9; ++k) EXPECT_EQ(g2[k], g[k]);
  const double s[6] = {1, 2, 3, 4, 5, 6};    // xx yy zz xy xz yz
  const Mat3 S = load_sym6(s);
  EXPECT_EQ(S(0, 1), 4.0);
  EXPECT_EQ(S(2, 0), 5.0);
  EXPECT_EQ(S(1, 2), 6.0);
  EXPECT_EQ(S(2, 2), 3.0);
  double s2[6];
  store_sym6(S, s2);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(s2[k], s[k]);
}

// Catches a wrong min eigenvalue (max instead of min) or an SPD test that accepts indefinite G.
TEST(Layout, SpdHelpers)
{
  const Mat3 G = shape_G(0.2, 0.2, 0.05, 10, 20, 30);
  EXPECT_NEAR(min_eigenvalue(G), 0.05, 1e-14);
  EXPECT_TRUE(is_spd(G));
  EXPECT_FALSE(is_spd(shape_G(0.2, -0.01, 0.05, 10, 20, 30)));
  Mat3 A = G;
  A(0, 1) += 0.1;
  EXPECT_FALSE(is_spd(A));
  EXPECT_TRUE(symmetrize(A).isApprox(symmetrize(A).transpose()));
}

// The kernel-reach check's test (pair_style asph): lambda_min(G) > c without an eigen
// solve, against the eigenvalues, on either side of lambda_min. Catches a wrong sign
// or minor in the shifted Sylvester test (a reach past the cutoff not reported).
TEST(Layout, MinEigenvalueAbove)
{
  for (double f = -170; f <= 180; f += 40)
    for (double t = -80; t <= 90; t += 30) {
      const Mat3 G = shape_G(0.3, 0.7, 0.45, f, 20, t);
      const double lmin = min_eigenvalue(G);
      double g[9];
      store_mat9(G, g);
      EXPECT_TRUE(asphtribo::pairmath::min_eigenvalue_above(g, lmin * (1 - 1e-9)));
      EXPECT_FALSE(asphtribo::pairmath::min_eigenvalue_above(g, lmin * (1 + 1e-9)));
      EXPECT_TRUE(asphtribo::pairmath::min_eigenvalue_above(g, 0.0));
      EXPECT_FALSE(asphtribo::pairmath::min_eigenvalue_above(g, 0.8));
    }
}

// ---------------------------------------------------------------- orientation (eq. 7-9)

// T (with the erratum) is a rotation at every angle. Catches any typo in eq. 9's elements.
TEST(Rotation, OrthogonalAtManyAngles)
{
  for (double f = -180; f <= 180; f += 25)
    for (double p = -90; p <= 90; p += 20)
      for (double t = -180; t <= 180; t += 35) {
        const Mat3 T = rotation_T_deg(f, p, t);
        EXPECT_LT(max_abs(T * T.transpose() - Mat3::Identity()), 1e-14);
        EXPECT_NEAR(T.determinant(), 1.0, 1e-14);
      }
  const Mat3 T = rotation_T_deg(10, 25, 60);
  EXPECT_LT(max_abs(T * T.transpose() - Mat3::Identity()), 1e-15);
}

// Pins the erratum: eq. 9 as printed is not orthogonal at (10, 25, 60) deg
// (max |T T^T - I| = 0.136); the typo hides at (45, 45, 45) and whenever psi = 0 (the
// paper's (0, 0, +-30/60)), but not at the paper's (-45, -45, -45).
TEST(Rotation, PrintedElement31IsNotOrthogonal)
{
  auto defect = [](double f, double p, double t) {
    const Mat3 T = rotation_T_as_printed(f * DEG, p * DEG, t * DEG);
    return max_abs(T * T.transpose() - Mat3::Identity());
  };
  EXPECT_NEAR(defect(10, 25, 60), 0.136, 1e-3);
  EXPECT_LT(defect(45, 45, 45), 1e-15);
  EXPECT_LT(defect(0, 0, 30), 1e-15);
  EXPECT_GT(defect(-45, -45, -45), 0.1);
  EXPECT_GT(max_abs(rotation_T_deg(10, 25, 60) - rotation_T_as_printed(10 * DEG, 25 * DEG, 60 * DEG)),
            0.1);
}

// With the fix, T = Rx(theta) Ry(psi) Rz(phi) (passive rotations): phi about z, theta
// about x. Catches an angle-order mix-up in the implementation or in the documentation.
TEST(Rotation, EqualsPassiveRxRyRz)
{
  for (auto a : {std::array<double, 3>{10, 25, 60}, {-45, -45, -45}, {0, 0, 30}, {70, -80, 130}}) {
    const double f = a[0] * DEG, p = a[1] * DEG, t = a[2] * DEG;
    EXPECT_LT(max_abs(rotation_T(f, p, t) - Rx(t) * Ry(p) * Rz(f)), 1e-15);
  }
  // pure phi turns the kernel about z: its first axis (row 0 of T) moves in the xy plane
  const Mat3 T = rotation_T_deg(30, 0, 0);
  EXPECT_NEAR(T(0, 2), 0.0, 1e-15);
  EXPECT_NEAR(T(0, 0), std::cos(30 * DEG), 1e-15);
}

// shape_G = T^T diag(G11, G22, G33) T has eigenvalues (G11, G22, G33) with eigenvector k
// = row k of T, and is diagonal at zero angles. Catches T G T^T for T^T G T.
TEST(Rotation, ShapeGEigenstructure)
{
  const Mat3 G = shape_G(0.2, 0.3, 0.05, 10, 25, 60);
  const Mat3 T = rotation_T_deg(10, 25, 60);
  const Vec3 gk(0.2, 0.3, 0.05);
  for (int k = 0; k < 3; ++k) {
    const Vec3 axis = T.row(k).transpose();
    EXPECT_LT((G * axis - gk(k) * axis).norm(), 1e-15);
  }
  EXPECT_TRUE(G.isApprox(G.transpose(), 0.0));
  EXPECT_LT(max_abs(shape_G(0.2, 0.2, 0.1, 0, 0, 0) - Vec3(0.2, 0.2, 0.1).asDiagonal().toDenseMatrix()),
            1e-17);
}

// ---------------------------------------------------------------- G evolution (eq. 4-6)

// The paper's closed forms for Gamma_12, Gamma_31, Gamma_23 equal the direct solve of
// Gamma G + G Gamma = G L - L^T G. Catches any typo in gamma_a..gamma_e or in the eq. 6 layout.
TEST(GammaG, ClosedFormEqualsDirectSolve)
{
  for (int t = 0; t < 200; ++t) {
    const Mat3 G = random_spd(), L = random_matrix(1.0);
    const Mat3 Gc = gamma_closed_form(G, L), Gs = gamma_solve(G, L);
    EXPECT_LT(max_abs(Gc - Gs), 1e-12 * (1.0 + max_abs(Gs)));
    EXPECT_LT(max_abs(Gc + Gc.transpose()), 1e-15);    // antisymmetric
    EXPECT_LT(max_abs(Gc * G + G * Gc - (G * L - L.transpose() * G)), 1e-13);
  }
}

// dG/dt is symmetric to round-off for SPD G and arbitrary L; without Gamma it is not.
// Catches a Gamma of the wrong sign or a G L / L G mix-up.
TEST(GammaG, DGdtIsSymmetric)
{
  for (int t = 0; t < 100; ++t) {
    const Mat3 G = random_spd(), L = random_matrix(1.0);
    const Mat3 D = dGdt(G, L);
    EXPECT_LT(max_abs(D - D.transpose()), 1e-14 * (1.0 + max_abs(D)));
    EXPECT_GT(max_abs((G * L) - (G * L).transpose()), 1e-3);    // the Gamma G term matters
  }
}

// Uniform compression along z (L = diag(0, 0, -a)) with diagonal G: dG33/dt = +a G33, and
// RK4 of dG/dt gives G33(t) = G33(0) exp(a t), other entries fixed. Catches the sign of -G L
// (the kernel must shrink in z under compression).
TEST(GammaG, UniformCompressionGrowsG33)
{
  const double a = 0.8;
  const Mat3 L = Vec3(0.0, 0.0, -a).asDiagonal();
  const Mat3 G0 = Vec3(0.2, 0.2, 0.05).asDiagonal();
  const Mat3 D = dGdt(G0, L);
  EXPECT_NEAR(D(2, 2), a * 0.05, 1e-16);
  EXPECT_LT(max_abs(D - Vec3(0, 0, a * 0.05).asDiagonal().toDenseMatrix()), 1e-16);
  const double t = 1.5;
  const Mat3 G = rk4([&](const Mat3 &X) { return dGdt(X, L); }, G0, t, 400);
  EXPECT_NEAR(G(2, 2), 0.05 * std::exp(a * t), 1e-10);
  EXPECT_NEAR(G(0, 0), 0.2, 1e-15);
  EXPECT_NEAR(G(1, 1), 0.2, 1e-15);
}

// Under any constant L the kernel ellipsoid is carried by the flow: r^T G^2 r is conserved
// along r(t) = F r0, F = exp(L t), so G(t) = sqrt(F^-T G0^2 F^-1) (the SPD root). Catches a
// wrong -G L (vs -L G or -L^T G) and any Gamma that lets G leave the symmetric matrices.
TEST(GammaG, IntegratedGFollowsTheFlow)
{
  for (int trial = 0; trial < 5; ++trial) {
    const Mat3 G0 = random_spd(), L = random_matrix(0.5);
    const double t = 1.0;
    const Mat3 G = rk4([&](const Mat3 &X) { return dGdt(X, L); }, G0, t, 2000);
    const Mat3 Fi = expm(-L * t);
    const Mat3 M = Fi.transpose() * G0 * G0 * Fi;
    const Mat3 Gref = Eigen::SelfAdjointEigenSolver<Mat3>(symmetrize(M)).operatorSqrt();
    EXPECT_LT(max_abs(G - Gref), 1e-9 * max_abs(Gref));
    EXPECT_GT(min_eigenvalue(G), 0.0);
  }
}

// ---------------------------------------------------------------- Jaumann rate (eq. 14-16)

// A rigid rotation L = R (antisymmetric) rotates a pre-stress: S(t) = Q S0 Q^T, Q = exp(R t),
// invariants unchanged. Catches a vanishing (R S - R S) or reversed (S R - R S) rotation term,
// and an elastic term fed with L instead of eps_dot (mu_s is large here).
TEST(Jaumann, RigidRotationRotatesStress)
{
  const Mat3 S0 = random_sym_traceless(1.0);
  const Vec3 w(0.4, -0.7, 0.9);
  Mat3 R;
  R << 0, -w(2), w(1), w(2), 0, -w(0), -w(1), w(0), 0;
  const double mu_s = 4.691e7, t = 1.3;
  const Mat3 S = rk4([&](const Mat3 &X) { return jaumann_dSdt(X, R, mu_s); }, S0, t, 2000);
  const Mat3 Q = expm(R * t);
  const Mat3 Sref = Q * S0 * Q.transpose();
  ASSERT_GT(max_abs(Sref - S0), 0.1);    // the rotation is not trivial for this S0
  EXPECT_LT(max_abs(S - Sref), 1e-10);
  EXPECT_NEAR((S * S).trace(), (S0 * S0).trace(), 1e-10);
  EXPECT_NEAR(S.determinant(), S0.determinant(), 1e-10);
}

// dS/dt is symmetric and traceless for any L, and for pure shear from S = 0 equals
// 2 mu_s eps_dot. Catches a missing deviatoric projection or a factor 2.
TEST(Jaumann, SymmetricTracelessAndElastic)
{
  for (int t = 0; t < 50; ++t) {
    const Mat3 L = random_matrix(1.0), S = random_sym_traceless(2.0);
    const Mat3 D = jaumann_dSdt(S, L, 3.0);
    EXPECT_LT(max_abs(D - D.transpose()), 1e-14);
    EXPECT_NEAR(D.trace(), 0.0, 1e-14);
  }
  Mat3 L = Mat3::Zero();
  L(0, 1) = 0.6;    // simple shear dv_x/dy
  const Mat3 D = jaumann_dSdt(Mat3::Zero(), L, 2.0);
  EXPECT_NEAR(D(0, 1), 2.0 * 2.0 * 0.3, 1e-15);
  EXPECT_NEAR(D(1, 0), 2.0 * 2.0 * 0.3, 1e-15);
  const Mat3 C = Vec3(0.1, 0.1, 0.1).asDiagonal();    // isotropic expansion: no deviatoric rate
  EXPECT_LT(max_abs(jaumann_dSdt(Mat3::Zero(), C, 2.0)), 1e-16);
}

// ---------------------------------------------------------------- EOS and viscosity (eq. 12-13)

// p = (h_cr - 1) rho u, c^2 = h_cr (h_cr - 1) u, and c = 0 (not NaN) at u = 0 or u < 0.
// Catches sqrt of a negative and a wrong (h_cr - 1) factor.
TEST(Eos, PressureAndSoundSpeed)
{
  const double h = 1.4, rho = 2.648;
  EXPECT_EQ(eos_pressure(h, rho, 0.0), 0.0);
  EXPECT_EQ(eos_sound_speed(h, rho, 0.0), 0.0);
  EXPECT_EQ(eos_sound_speed(h, rho, eos_pressure(h, rho, -1.0)), 0.0);
  for (double u : {1e-3, 1.0, 250.0}) {
    const double p = eos_pressure(h, rho, u), c = eos_sound_speed(h, rho, p);
    EXPECT_DOUBLE_EQ(p, 0.4 * rho * u);
    EXPECT_NEAR(c * c, h * (h - 1.0) * u, 1e-12 * u);
  }
}

namespace {
const ViscParams VISC{2.0, 5.0, 0.01};    // paper: alpha_Pi = 2, beta_Pi = 5; eps = 0.01
}

// Pi_ij = 0 when separating (v_ij . r_ij >= 0). Catches an inverted switch.
TEST(Viscosity, ZeroWhenSeparating)
{
  const Mat3 G = shape_G(0.2, 0.2, 0.05, 10, 25, 60);
  for (int t = 0; t < 100; ++t) {
    const Vec3 r = 10.0 * Vec3::Random(), v = 50.0 * Vec3::Random();
    const Vec3 vs = v.dot(r) >= 0 ? v : Vec3(-v);
    EXPECT_EQ(visc_Pi_pair(VISC, vs, r, G * r, G * r, 10.0, 20.0, 2.6, 2.7), 0.0);
  }
}

// Isotropic G: on approach mu_i < 0, so Pi_ij > 0 for every sample. Catches a sign error in
// mu or in the -alpha_Pi c mu term.
TEST(Viscosity, PositiveOnApproachIsotropic)
{
  const Mat3 Gi = Mat3::Identity() / 5.0, Gj = Mat3::Identity() / 7.0;
  for (int t = 0; t < 200; ++t) {
    const Vec3 r = 10.0 * Vec3::Random(), v = 50.0 * Vec3::Random();
    const Vec3 va = v.dot(r) < 0 ? v : Vec3(-v);
    if (std::fabs(va.dot(r)) < 1e-9) continue;
    EXPECT_LT(visc_mu(va, Gi * r, VISC.eps), 0.0);
    EXPECT_GT(visc_Pi_pair(VISC, va, r, Gi * r, Gj * r, 10.0, 20.0, 2.6, 2.7), 0.0);
  }
}

// FINDING (eq. 12 as printed, documented not hidden): for anisotropic G the switch
// (v_ij . r_ij < 0) and mu_i (v_ij . G_i r_ij) can disagree in sign. With the paper's
// shape G = diag(0.2, 0.2, 0.05), r = (1, 0, 1), v_ij = (1, 0, -2): v.r = -1 (approach)
// but v.G r = +0.1, so mu_i > 0 and, while alpha_Pi c mu > beta_Pi mu^2, Pi_ij < 0.
TEST(Viscosity, AnisotropicCanBeNegativeOnApproach)
{
  const Mat3 G = Vec3(0.2, 0.2, 0.05).asDiagonal();
  const Vec3 r(1.0, 0.0, 1.0), v(1.0, 0.0, -2.0);
  ASSERT_LT(v.dot(r), 0.0);
  EXPECT_GT(visc_mu(v, G * r, VISC.eps), 0.0);
  EXPECT_LT(visc_Pi_pair(VISC, v, r, G * r, G * r, 100.0, 100.0, 2.648, 2.648), 0.0);
}

// FINDING: even with Pi_ij > 0 the viscous force acts along grad W ~ -G^2 r, not along r, and
// can do positive work. G = diag(0.2, 0.2, 0.05), r = (1, 0, 1), v_ij = (1, 0, -8): v.r < 0,
// v.G r < 0 (Pi_ij > 0), but v.G^2 r > 0, so the pair's viscous terms lower u and raise the
// kinetic energy (exactly, as the pair conserves E). Isotropic G never does this
// (PairRates.ViscosityDissipatesIsotropic).
TEST(Viscosity, AnisotropicPositivePiCanDoPositiveWork)
{
  const Mat3 G = Vec3(0.2, 0.2, 0.05).asDiagonal();
  const KernelParams k = kernel_params(0.1);
  const Vec3 r(1.0, 0.0, 1.0), vij(1.0, 0.0, -8.0);
  const double rho = 2.648, m = 1.061;
  const double Pi = visc_Pi_pair(VISC, vij, r, G * r, G * r, 100.0, 100.0, rho, rho);
  ASSERT_GT(Pi, 0.0);
  const KernelSide s = kernel_side(k, G, G.determinant(), r);
  const Vec3 g = kernel_pair(s, s).gradW;
  const Mat3 A = pair_tensor(Mat3::Zero(), Mat3::Zero(), Pi);    // viscosity only
  const double du_pair = m * pair_du(m, vij, A, g) * 2.0;    // m_i du_i + m_j du_j, equal halves
  EXPECT_LT(du_pair, 0.0);
}

// The dissipative form (the package's default): for random anisotropic G_i != G_j,
// random r and v, Pi_ij >= 0 and the viscous heating of the pair, 1/2 m Pi v_ij.grad_i W_ij,
// is never negative; on the two counter-examples above it heats. Catches a form that only
// moves the switch (no -|mu|) or only takes -|mu| (old switch).
TEST(Viscosity, DissipativeFormAlwaysHeats)
{
  const KernelParams k = kernel_params(0.1);
  int active = 0;
  for (int t = 0; t < 2000; ++t) {
    const Mat3 Gi = shape_G(0.2, 0.2, 0.05, 360.0 * t / 2000, 37.0 * t, 11.0 * t);
    const Mat3 Gj = shape_G(0.3, 0.15, 0.08, 13.0 * t, 360.0 * t / 2000, 7.0 * t);
    const Vec3 r = 8.0 * Vec3::Random(), v = 50.0 * Vec3::Random();
    const KernelSide si = kernel_side(k, Gi, Gi.determinant(), r);
    const KernelSide sj = kernel_side(k, Gj, Gj.determinant(), r);
    const Vec3 g = kernel_pair(si, sj).gradW;
    const double Pi = visc_Pi_pair_dissipative(VISC, v, g, si.eta, sj.eta, 10.0, 20.0, 2.6, 2.7);
    EXPECT_GE(Pi, 0.0);
    EXPECT_GE(Pi * v.dot(g), 0.0);
    if (Pi > 0.0) ++active;
  }
  EXPECT_GT(active, 500);    // not vacuous: about half the samples approach
  const Mat3 G = Vec3(0.2, 0.2, 0.05).asDiagonal();
  for (const Vec3 &v : {Vec3(1.0, 0.0, -2.0), Vec3(1.0, 0.0, -8.0)}) {
    const Vec3 r(1.0, 0.0, 1.0);
    const KernelSide s = kernel_side(k, G, G.determinant(), r);
    const Vec3 g = kernel_pair(s, s).gradW;
    const double Pi = visc_Pi_pair_dissipative(VISC, v, g, G * r, G * r, 100.0, 100.0, 2.648, 2.648);
    EXPECT_GE(Pi * v.dot(g), 0.0);
  }
}

// Isotropic G: the dissipative form equals the printed eq. 12 (with the -Pi erratum).
TEST(Viscosity, DissipativeFormEqualsPaperForIsotropicG)
{
  const KernelParams k = kernel_params(0.1);
  const Mat3 Gi = Mat3::Identity() / 5.0, Gj = Mat3::Identity() / 7.0;
  for (int t = 0; t < 200; ++t) {
    const Vec3 r = 10.0 * Vec3::Random(), v = 50.0 * Vec3::Random();
    const KernelSide si = kernel_side(k, Gi, Gi.determinant(), r);
    const KernelSide sj = kernel_side(k, Gj, Gj.determinant(), r);
    const Vec3 g = kernel_pair(si, sj).gradW;
    const double paper = visc_Pi_pair(VISC, v, r, si.eta, sj.eta, 10.0, 20.0, 2.6, 2.7);
    const double diss = visc_Pi_pair_dissipative(VISC, v, g, si.eta, sj.eta, 10.0, 20.0, 2.6, 2.7);
    EXPECT_NEAR(diss, paper, 1e-12 * (1.0 + std::fabs(paper)));
  }
}

// ---------------------------------------------------------------- pair rates (eq. 1-3)

namespace {
struct State {
  double m, rho, u;
  Vec3 x, v;
  Mat3 G, S;
};

struct Rates {
  Vec3 dv;
  double du, drho;
  Mat3 L;
};

State random_state()
{
  State s;
  s.m = uni(0.5, 2.0);
  s.rho = uni(2.0, 3.0);
  s.u = uni(10.0, 100.0);
  s.x = 3.0 * Vec3::Random();
  s.v = 20.0 * Vec3::Random();
  s.G = random_spd();
  s.S = random_sym_traceless(50.0);
  return s;
}

// the rates on particle a from its partner b, computed from a's side only
Rates pair_rates(const State &a, const State &b, double h_cr, const ViscParams &q)
{
  const KernelParams k = kernel_params(0.1);
  const Vec3 r = a.x - b.x, vab = a.v - b.v;
  const KernelSide sa = kernel_side(k, a.G, a.G.determinant(), r);
  const KernelSide sb = kernel_side(k, b.G, b.G.determinant(), r);
  const Vec3 g = kernel_pair(sa, sb).gradW;
  const double pa = eos_pressure(h_cr, a.rho, a.u), pb = eos_pressure(h_cr, b.rho, b.u);
  const double Pi = visc_Pi_pair(q, vab, r, sa.eta, sb.eta, eos_sound_speed(h_cr, a.rho, pa),
                                 eos_sound_speed(h_cr, b.rho, pb), a.rho, b.rho);
  const Mat3 A = pair_tensor(stress_over_rho2(pa, a.S, a.rho), stress_over_rho2(pb, b.S, b.rho), Pi);
  return {pair_accel(b.m, A, g), pair_du(b.m, vab, A, g), pair_drho(b.m, vab, g),
          pair_velgrad(b.m, b.rho, vab, g)};
}
}    // namespace

// One pair with arbitrary states (approaching, so viscosity is on): m_i dv_i + m_j dv_j = 0
// and m_i du_i + m_j du_j + m_i v_i.dv_i + m_j v_j.dv_j = 0. Catches an energy equation whose
// Pi sign or 1/2 differs from the momentum equation's, or a non-antisymmetric gradient.
TEST(PairRates, ConserveMomentumAndEnergy)
{
  int approaching = 0;
  for (int t = 0; t < 100; ++t) {
    const State i = random_state(), j = random_state();
    const Rates ri = pair_rates(i, j, 1.4, VISC), rj = pair_rates(j, i, 1.4, VISC);
    if ((i.v - j.v).dot(i.x - j.x) < 0) ++approaching;
    const Vec3 P = i.m * ri.dv + j.m * rj.dv;
    const double scale = i.m * ri.dv.norm() * (i.v.norm() + j.v.norm()) + 1e-300;
    EXPECT_LT(P.norm(), 1e-13 * i.m * ri.dv.norm());
    const double dE = i.m * ri.du + j.m * rj.du + i.m * i.v.dot(ri.dv) + j.m * j.v.dot(rj.dv);
    EXPECT_LT(std::fabs(dE), 1e-13 * scale);
  }
  EXPECT_GT(approaching, 20);
}

// The j-side from the documented identities (same g with a sign flip) equals the j-side
// computed from scratch. Catches a wrong identity that a pair loop would inherit.
TEST(PairRates, JSideIdentities)
{
  const State i = random_state(), j = random_state();
  const KernelParams k = kernel_params(0.1);
  const Vec3 r = i.x - j.x, vij = i.v - j.v;
  const Vec3 g = kernel_pair(kernel_side(k, i.G, i.G.determinant(), r),
                             kernel_side(k, j.G, j.G.determinant(), r)).gradW;
  const Mat3 A = pair_tensor(stress_over_rho2(3.0, i.S, i.rho), stress_over_rho2(5.0, j.S, j.rho), 0.7);
  const Vec3 gj = kernel_pair(kernel_side(k, j.G, j.G.determinant(), -r),
                              kernel_side(k, i.G, i.G.determinant(), -r)).gradW;
  EXPECT_LT((pair_accel(i.m, A, gj) - (-pair_accel(i.m, A, g))).norm(), 1e-14 * g.norm() * max_abs(A) * i.m);
  EXPECT_NEAR(pair_drho(i.m, -vij, gj), pair_drho(i.m, vij, g), 1e-14 * std::fabs(pair_drho(i.m, vij, g)));
  EXPECT_NEAR(pair_du(i.m, -vij, A, gj), pair_du(i.m, vij, A, g), 1e-14 * std::fabs(pair_du(i.m, vij, A, g)));
  EXPECT_LT(max_abs(pair_velgrad(i.m, i.rho, -vij, gj) - (-(i.m / i.rho) * vij * g.transpose())),
            1e-14 * max_abs(pair_velgrad(i.m, i.rho, vij, g)));
}

// Isotropic G, no stress, approaching pair: viscosity turns kinetic energy into u
// (m_i du_i + m_j du_j > 0, kinetic rate < 0). Catches the printed "+Pi_ij" of eq. 2-3.
TEST(PairRates, ViscosityDissipatesIsotropic)
{
  for (int t = 0; t < 100; ++t) {
    State i = random_state(), j = random_state();
    i.G = Mat3::Identity() / uni(2.0, 6.0);
    j.G = Mat3::Identity() / uni(2.0, 6.0);
    i.S.setZero();
    j.S.setZero();
    i.u = j.u = 0.0;    // p = 0: only viscosity; c = 0 leaves the beta_Pi term
    if ((i.v - j.v).dot(i.x - j.x) >= 0) j.v = 2.0 * i.v - j.v;    // reflect to approach
    ViscParams q = VISC;
    const Rates ri = pair_rates(i, j, 1.4, q), rj = pair_rates(j, i, 1.4, q);
    const double dU = i.m * ri.du + j.m * rj.du;
    const double dK = i.m * i.v.dot(ri.dv) + j.m * j.v.dot(rj.dv);
    EXPECT_GT(dU, 0.0);
    EXPECT_LT(dK, 0.0);
  }
}
