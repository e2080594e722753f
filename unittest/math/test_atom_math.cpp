// Unit tests of the scalar per-atom math (asph_atom_math.h) that fix asph and pair_style
// asph's stress rate use, against the Eigen forms of asph_math.h, the reference. dG/dt and
// the Jaumann rate keep Eigen's order of operations, so they must agree to the last bit
// where the compiler fuses no multiply-add (x86-64's default target); where it may
// (__FP_FAST_FMA: aarch64, x86-64 with FMA), the two fuse different products and agree
// to round-off of the terms. The shortest axis is a different algorithm (cyclic Jacobi
// rotations against Eigen's solver) and agrees to round-off. Each test states the bug it
// catches.

#include "asph_atom_math.h"
#include "asph_math.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace asphtribo::math;
namespace at = asphtribo::atommath;

namespace {

std::mt19937 &rng()
{
  static std::mt19937 g(2718);
  return g;
}

double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng()); }

Mat3 random_matrix(double scale)
{
  Mat3 A;
  for (int k = 0; k < 9; ++k) A(k / 3, k % 3) = uni(-scale, scale);
  return A;
}

// an SPD G of the package's range: T^T diag T with random axes and angles
Mat3 random_G()
{
  return shape_G(uni(0.05, 2.0), uni(0.05, 2.0), uni(0.05, 2.0), uni(-180, 180), uni(-90, 90),
                 uni(-180, 180));
}

// out equals ref to the last bit, or, where multiply-adds may be fused, to round-off of
// the terms' scale
void expect_same(double out, double ref, double scale, int n, int k)
{
#ifdef __FP_FAST_FMA
  EXPECT_LE(std::fabs(out - ref), 1e-14 * scale) << "sample " << n << " entry " << k;
#else
  (void) scale;
  EXPECT_EQ(out, ref) << "sample " << n << " entry " << k;
#endif
}

}    // namespace

// catches a changed term, sign or index of eq. 4-6, or a changed order of the sums (which
// would move fix asph's results off their reference logs in the last bits)
TEST(AtomMath, DGdtEqualsEigen)
{
  for (int n = 0; n < 2000; ++n) {
    const Mat3 G = random_G(), L = random_matrix(n % 2 ? 1.0 : 1e-3);
    double g[9], l[9], ref[9], out[9];
    store_mat9(G, g);
    store_mat9(L, l);
    store_mat9(dGdt(G, L), ref);
    at::dGdt(g, l, out);
    for (int k = 0; k < 9; ++k) expect_same(out[k], ref[k], G.norm() * L.norm(), n, k);
  }
}

// catches a changed term or sign of eq. 14-16 (the deviator, the spin terms, Voigt order)
TEST(AtomMath, JaumannEqualsEigen)
{
  for (int n = 0; n < 2000; ++n) {
    const Mat3 L = random_matrix(1.0), A = random_matrix(3.0);
    const Mat3 S = 0.5 * (A + A.transpose());
    const double mu = uni(0.1, 50.0);
    double s[6], l[9], ref[6], out[6];
    store_sym6(S, s);
    store_mat9(L, l);
    store_sym6(jaumann_dSdt(load_sym6(s), L, mu), ref);
    at::jaumann_dSdt(s, l, mu, out);
    for (int k = 0; k < 6; ++k) expect_same(out[k], ref[k], (S.norm() + mu) * L.norm(), n, k);
  }
}

// catches the wrong eigenvalue (the smallest or middle one instead of the largest), a
// rotation that does not converge, or a lost symmetrisation of G
TEST(AtomMath, ShortestAxisMatchesEigenSolver)
{
  for (int n = 0; n < 5000; ++n) {
    const Mat3 G = random_G();
    double g[9];
    store_mat9(G, g);
    Eigen::SelfAdjointEigenSolver<Mat3> es(symmetrize(G), Eigen::EigenvaluesOnly);
    const double ref = 1.0 / es.eigenvalues()(2);
    ASSERT_NEAR(at::shortest_axis(g), ref, 1e-12 * ref) << "sample " << n;
  }
}

// analytic cases: the axes of asph_shape's G11 G22 G33 whatever the angles, exact for a
// diagonal G, and degenerate spectra (spheres, prolate and oblate spheroids)
TEST(AtomMath, ShortestAxisAnalytic)
{
  double g[9];
  store_mat9(shape_G(0.5, 0.5, 0.5, 0, 0, 0), g);
  EXPECT_EQ(at::shortest_axis(g), 2.0);
  store_mat9(shape_G(0.25, 4.0, 1.0, 0, 0, 0), g);
  EXPECT_EQ(at::shortest_axis(g), 0.25);
  const double cases[][3] = {{0.25, 4.0, 1.0}, {2.0, 2.0, 0.5}, {0.5, 0.5, 2.0},
                             {1.0, 1.0, 1.0}, {1.0, 1.0 + 1e-9, 1.0}};
  for (const auto &c : cases) {
    const double lmax = std::fmax(c[0], std::fmax(c[1], c[2]));
    for (int n = 0; n < 50; ++n) {
      store_mat9(shape_G(c[0], c[1], c[2], uni(-180, 180), uni(-90, 90), uni(-180, 180)), g);
      EXPECT_NEAR(at::shortest_axis(g), 1.0 / lmax, 1e-13 / lmax)
          << c[0] << " " << c[1] << " " << c[2];
    }
  }
}
