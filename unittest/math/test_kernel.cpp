// Unit tests of the ASPH kernel (eq. 10, 11) and of the SPH sums built on it (eq. 1, 5, 15).
// No LAMMPS: asph_math.h and the pair reference (asph_pair_reference.h) only. Each test
// states the bug it catches.

#include "asph_pair_reference.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

using namespace asphtribo::math;

namespace {

constexpr double ALPHA_W = 0.1;      // paper, sec. 2.2
constexpr double SPACING = 0.737;    // ~ |l_a| of the paper's coarse-grained cell, um

// calls f(r_ij) for every site j of a simple cubic lattice of spacing a around site i
// (r_ij = x_i - x_j), self included, out to the kernel's truncation ellipsoid
void lattice_loop(double a, double semi_axis, const std::function<void(const Vec3 &)> &f)
{
  const int n = static_cast<int>(std::ceil(semi_axis / a)) + 1;
  for (int ix = -n; ix <= n; ++ix)
    for (int iy = -n; iy <= n; ++iy)
      for (int iz = -n; iz <= n; ++iz) f(Vec3(-a * ix, -a * iy, -a * iz));
}

Mat3 paper_rotated_G() { return shape_G(0.2, 0.2, 0.1, 10.0, 25.0, 60.0); }
Mat3 other_G() { return shape_G(0.3, 0.15, 0.12, 45.0, -45.0, 30.0); }

double W_of(const KernelParams &k, const Mat3 &G, const Vec3 &r)
{
  return kernel_side(k, G, G.determinant(), r).W;
}

}    // namespace

// Catches a wrong normalisation constant (Gamma(1/4) for Gamma(3/4), a^(1/4) for a^(3/4), ...).
TEST(KernelNorm, RadialIntegralIsOne)
{
  for (double alpha : {0.1, 0.5, 2.0}) {
    const double norm = kernel_norm(alpha), emax = default_eta_cut(alpha, 1e-30);
    const int n = 20000;
    const double h = emax / n;
    double sum = 0.0;    // midpoint rule of 4 pi int eta^2 W deta with det G = 1
    for (int k = 0; k < n; ++k) {
      const double e = (k + 0.5) * h;
      sum += 4.0 * kPi * e * e * W(e * e, 1.0, alpha, norm) * h;
    }
    EXPECT_NEAR(sum, 1.0, 1e-9) << "alpha_W = " << alpha;
  }
}

// Catches a missing or inverted det(G) factor, or eta = G^T r / G^-1 r mix-ups, for a
// rotated anisotropic G whose axes are not lattice-aligned.
TEST(KernelNorm, RealSpaceIntegralRotatedAnisotropic)
{
  const Mat3 G = shape_G(0.3, 0.15, 0.6, 30.0, -20.0, 70.0);
  const KernelParams k = kernel_params(ALPHA_W);
  const double h = 0.5, detG = G.determinant();
  double sum = 0.0;
  lattice_loop(h, cutoff_semi_axis(G, k.eta_cut), [&](const Vec3 &r) {
    sum += h * h * h * kernel_side(k, G, detG, r).W;
  });
  EXPECT_NEAR(sum, 1.0, 1e-5);
}

// sum_j V_j W(G r_ij) = 1 at a bulk site of the paper-like lattice (spacing 0.737 um,
// G = (0.2, 0.2, 0.1)/um rotated by (10, 25, 60) deg). Catches a normalisation or det(G) error.
TEST(KernelLattice, SumIsOneOnPaperLattice)
{
  const Mat3 G = paper_rotated_G();
  const KernelParams k = kernel_params(ALPHA_W);
  const double V = std::pow(SPACING, 3), detG = G.determinant();
  double sum = 0.0;
  lattice_loop(SPACING, cutoff_semi_axis(G, k.eta_cut),
               [&](const Vec3 &r) { sum += V * kernel_side(k, G, detG, r).W; });
  EXPECT_NEAR(sum, 1.0, 1e-3);
}

// The pair-averaged kernel with G_i != G_j also sums to one. Catches an average that is
// not (W_i + W_j)/2 or that uses G_i for both sides.
TEST(KernelLattice, PairAveragedSumIsOne)
{
  const Mat3 Gi = paper_rotated_G(), Gj = other_G();
  const KernelParams k = kernel_params(ALPHA_W);
  const double V = std::pow(SPACING, 3), di = Gi.determinant(), dj = Gj.determinant();
  const double semi = std::max(cutoff_semi_axis(Gi, k.eta_cut), cutoff_semi_axis(Gj, k.eta_cut));
  double sum = 0.0;
  lattice_loop(SPACING, semi, [&](const Vec3 &r) {
    sum += V * kernel_pair(kernel_side(k, Gi, di, r), kernel_side(k, Gj, dj, r)).W;
  });
  EXPECT_NEAR(sum, 1.0, 1e-3);
}

// grad_i W against central differences in x_i (r_ij = x_i - x_j), one side and the pair
// average. Catches G eta for G^T eta with non-symmetric use, a missing |eta|^2, a factor 4,
// or a gradient with respect to x_j (sign).
TEST(KernelGradient, MatchesFiniteDifference)
{
  const Mat3 Gi = paper_rotated_G(), Gj = other_G();
  const KernelParams k = kernel_params(ALPHA_W);
  const double di = Gi.determinant(), dj = Gj.determinant(), h = 1e-4;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-12.0, 12.0);
  int checked = 0;
  for (int t = 0; t < 50; ++t) {
    const Vec3 r(U(rng), U(rng), U(rng));
    const KernelSide si = kernel_side(k, Gi, di, r), sj = kernel_side(k, Gj, dj, r);
    if (si.eta2 < 0.05 || si.eta2 > 9.0 || sj.eta2 > 9.0) continue;    // stay off the cut
    const Vec3 g1 = si.gradW, g2 = kernel_pair(si, sj).gradW;
    Vec3 fd1, fd2;
    for (int a = 0; a < 3; ++a) {
      Vec3 dr = Vec3::Zero();
      dr(a) = h;
      fd1(a) = (W_of(k, Gi, r + dr) - W_of(k, Gi, r - dr)) / (2 * h);
      fd2(a) = 0.5 * (W_of(k, Gi, r + dr) + W_of(k, Gj, r + dr) - W_of(k, Gi, r - dr) -
                      W_of(k, Gj, r - dr)) / (2 * h);
    }
    EXPECT_LT((g1 - fd1).norm(), 1e-6 * g1.norm());
    EXPECT_LT((g2 - fd2).norm(), 1e-6 * g2.norm());
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

// Evaluating the pair from j's side (r_ji = -r_ij) gives W_ji = W_ij and
// grad_j W_ji = -grad_i W_ij. Catches a kernel that is not even in r (pairwise momentum).
TEST(KernelGradient, PairSymmetry)
{
  const Mat3 Gi = paper_rotated_G(), Gj = other_G();
  const KernelParams k = kernel_params(ALPHA_W);
  const double di = Gi.determinant(), dj = Gj.determinant();
  const Vec3 rij(2.0, -3.5, 4.0);
  const KernelPair ij = kernel_pair(kernel_side(k, Gi, di, rij), kernel_side(k, Gj, dj, rij));
  const KernelPair ji = kernel_pair(kernel_side(k, Gj, dj, -rij), kernel_side(k, Gi, di, -rij));
  ASSERT_GT(ij.W, 0.0);
  EXPECT_DOUBLE_EQ(ij.W, ji.W);
  EXPECT_LT((ij.gradW + ji.gradW).norm(), 1e-15 * ij.gradW.norm());
}

// Truncation at |eta| = eta_cut, the default eta_cut (W/W(0) = 1e-6) and the largest
// real-space semi-axis eta_cut/lambda_min(G). Catches a cut on |eta|^2 vs |eta|, or a
// semi-axis from lambda_max (which would make the neighbour cutoff far too short).
TEST(KernelTruncation, CutoffAndSemiAxis)
{
  const double ec = default_eta_cut(ALPHA_W);
  EXPECT_NEAR(ec, 3.428, 1e-3);
  EXPECT_NEAR(std::exp(-ALPHA_W * std::pow(ec, 4)), 1e-6, 1e-12);
  const KernelParams k = kernel_params(ALPHA_W);
  const Mat3 G = shape_G(0.2, 0.2, 0.05, 0.0, 0.0, 0.0);    // the paper's flatter shape
  const double semi = cutoff_semi_axis(G, ec);
  EXPECT_NEAR(semi, ec / 0.05, 1e-12);    // ~68.6 um along z (doc/model.md section 2)
  const double detG = G.determinant();
  const Vec3 ez(0.0, 0.0, 1.0);
  EXPECT_GT(kernel_side(k, G, detG, (semi * 0.999) * ez).W, 0.0);
  const KernelSide out = kernel_side(k, G, detG, (semi * 1.001) * ez);
  EXPECT_EQ(out.W, 0.0);
  EXPECT_EQ(out.gradW.norm(), 0.0);
  const Mat3 Gr = paper_rotated_G();    // rotated: the semi-axis is along the smallest eigenvector
  Eigen::SelfAdjointEigenSolver<Mat3> es(Gr);
  EXPECT_NEAR(cutoff_semi_axis(Gr, ec), ec / 0.1, 1e-10);
  EXPECT_GT(kernel_side(k, Gr, Gr.determinant(), 0.999 * ec / 0.1 * es.eigenvectors().col(0)).W, 0.0);
}

// G = I/h gives W(|r|) only. Catches anisotropy leaking into the isotropic limit.
TEST(KernelSymmetry, IsotropicLimit)
{
  const double hl = 4.0;
  const Mat3 G = Mat3::Identity() / hl;
  const KernelParams k = kernel_params(ALPHA_W);
  std::mt19937 rng(3);
  std::normal_distribution<double> N(0.0, 1.0);
  for (double rr : {0.5, 3.0, 8.0}) {
    const KernelSide ref = kernel_side(k, G, G.determinant(), Vec3(rr, 0.0, 0.0));
    for (int t = 0; t < 20; ++t) {
      const Vec3 n = Vec3(N(rng), N(rng), N(rng)).normalized();
      const KernelSide s = kernel_side(k, G, G.determinant(), rr * n);
      EXPECT_NEAR(s.W, ref.W, 1e-14 * ref.W);
      // gradient is radial: -|grad| r_hat
      EXPECT_LT((s.gradW + ref.gradW.norm() * n).norm(), 1e-12 * ref.gradW.norm());
    }
  }
}

// W(Q G Q^T, Q r) = W(G, r) and grad rotates with Q. Catches G^T vs G or transposed
// products in eta or in the gradient.
TEST(KernelSymmetry, RotationInvariance)
{
  const Mat3 G = shape_G(0.3, 0.15, 0.6, 30.0, -20.0, 70.0);
  const Mat3 Q = rotation_T_deg(-40.0, 15.0, 100.0);
  const Mat3 Gq = Q * G * Q.transpose();
  const KernelParams k = kernel_params(ALPHA_W);
  const Vec3 r(1.3, -2.1, 0.7);
  const KernelSide s = kernel_side(k, G, G.determinant(), r);
  const KernelSide sq = kernel_side(k, Gq, Gq.determinant(), Q * r);
  ASSERT_GT(s.W, 0.0);
  EXPECT_NEAR(sq.W, s.W, 1e-13 * s.W);
  EXPECT_LT((sq.gradW - Q * s.gradW).norm(), 1e-12 * s.gradW.norm());
}

namespace {
// An affine field v = A x summed with the pair kernel (G_i for site i, G_j for all others).
struct AffineSums {
  Mat3 L = Mat3::Zero();
  double drho = 0.0;
};

AffineSums affine_sums(const Mat3 &A, double rho)
{
  const Mat3 Gi = paper_rotated_G(), Gj = other_G();
  const KernelParams k = kernel_params(ALPHA_W);
  const double V = std::pow(SPACING, 3), m = rho * V, di = Gi.determinant(), dj = Gj.determinant();
  const double semi = std::max(cutoff_semi_axis(Gi, k.eta_cut), cutoff_semi_axis(Gj, k.eta_cut));
  const Vec3 xi(0.3, -0.2, 0.1);
  const Vec3 vi = A * xi;
  AffineSums out;
  lattice_loop(SPACING, semi, [&](const Vec3 &r) {
    const Vec3 vij = vi - A * (xi - r);    // v_i - v_j
    const Vec3 g = kernel_pair(kernel_side(k, Gi, di, r), kernel_side(k, Gj, dj, r)).gradW;
    out.L += pair_velgrad(m, rho, vij, g);
    out.drho += pair_drho(m, vij, g);
  });
  return out;
}

const Mat3 &affine_A()
{
  static const Mat3 A = (Mat3() << 0.3, -0.2, 0.1, 0.05, -0.4, 0.25, -0.15, 0.2, -0.6).finished();
  return A;
}

constexpr double AFFINE_RHO = 2.648;    // silica, pg/um^3

const AffineSums &affine_sums_cached()
{
  static const AffineSums s = affine_sums(affine_A(), AFFINE_RHO);
  return s;
}
}    // namespace

// sum_j (m_j/rho_j)(v_j - v_i) (x) grad_i W_ij = A in the bulk (eq. 5, 15, 16): the exact
// gradient of a linear field. Catches (v_i - v_j), a transposed outer product, or m_j/rho_i.
TEST(SphSums, VelocityGradientOfAffineField)
{
  const Mat3 &A = affine_A();
  const AffineSums &s = affine_sums_cached();
  EXPECT_LT((s.L - A).cwiseAbs().maxCoeff(), 1e-3 * A.cwiseAbs().maxCoeff()) << s.L;
}

// drho_i/dt = sum_j m_j (v_i - v_j).grad_i W_ij = -rho tr(A): compression raises rho.
// Catches the sign error of the printed eq. 1.
TEST(SphSums, ContinuityCompressionRaisesDensity)
{
  const double rho = AFFINE_RHO;
  const Mat3 &A = affine_A();
  ASSERT_LT(A.trace(), 0.0);    // net compression
  const AffineSums &s = affine_sums_cached();
  EXPECT_GT(s.drho, 0.0);
  EXPECT_NEAR(s.drho, -rho * A.trace(), 1e-3 * rho * std::fabs(A.trace()));
}
