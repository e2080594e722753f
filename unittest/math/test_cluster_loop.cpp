// Unit test of the vectorised pair loop of pair_style asph (pair_asph_loop.h) over
// the cluster list (pair_asph_cluster.cpp), without LAMMPS: the loop's f, drho/dt,
// du/dt, L and per-pair virial against a direct pair sum with the Eigen reference
// (asph_pair_reference.h). Runs each loop (isa avx512, avx2, baseline) that this CPU
// and build run, the others skipped; on aarch64 (tools/cross-test-aarch64.sh) that is
// the generic loop. Each test states the bug it catches.

#include "asph_pair_reference.h"
#include "asph_pair_math.h"
#include "pair_asph_cluster.h"
#include "pair_asph_dispatch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <tuple>
#include <vector>

namespace am = asphtribo::math;
namespace pk = asphtribo::pairloop;
using am::Mat3;
using am::Vec3;

namespace {

int loop_id = pk::LOOP_BASELINE;    // the loop under test (fixture ClusterLoop)

struct Atoms {
  int n;
  std::vector<double> x, v, g, s, rho, u, m;
};

// a jittered lattice (spacing 1) of anisotropic, rotated atoms with random S, rho, u, v
Atoms make_atoms(int nx, int ny, int nz, unsigned seed)
{
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Atoms a;
  a.n = nx * ny * nz;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double p[3] = {i + 0.2 * U(gen), j + 0.2 * U(gen), k + 0.2 * U(gen)};
        for (double c : p) a.x.push_back(c);
        for (int d = 0; d < 3; ++d) a.v.push_back(0.5 * U(gen));
        const Mat3 Q = Eigen::AngleAxisd(0.6 * U(gen), Vec3(U(gen), U(gen), 1.0).normalized())
                           .toRotationMatrix();
        const Vec3 ev(0.8 + 0.1 * U(gen), 0.8 + 0.1 * U(gen), 0.6 + 0.1 * U(gen));
        const Mat3 G = Q.transpose() * ev.asDiagonal() * Q;
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) a.g.push_back(G(r, c));
        for (int d = 0; d < 6; ++d) a.s.push_back(5.0 * U(gen));
        a.rho.push_back(1.0 + 0.05 * U(gen));
        a.u.push_back(10.0 * (1.0 + 0.1 * U(gen)));
        a.m.push_back(1.061);
      }
  return a;
}

struct Rates {
  std::vector<double> f, drho, du, L, vir;    // per atom: 3, 1, 1, 9, 6
  explicit Rates(int n) : f(3 * n), drho(n), du(n), L(9 * n), vir(6 * n) {}
};

constexpr double ALPHA_W = 0.1, H_CR = 1.4, EPS = 0.01, A_PI = 2.0, B_PI = 5.0;

// the direct sum: every pair i < j within the cutoff once, both sides
Rates reference(const Atoms &a, double cut, bool paper)
{
  const am::KernelParams kp = am::kernel_params(ALPHA_W);
  const am::ViscParams vp = {A_PI, B_PI, EPS};
  Rates r(a.n);
  std::vector<Mat3> G(a.n), sr(a.n);
  std::vector<double> det(a.n), c(a.n);
  for (int i = 0; i < a.n; ++i) {
    G[i] = am::load_mat9(&a.g[9 * i]);
    det[i] = G[i].determinant();
    const double p = am::eos_pressure(H_CR, a.rho[i], a.u[i]);
    c[i] = am::eos_sound_speed(H_CR, a.rho[i], p);
    sr[i] = am::stress_over_rho2(p, am::load_sym6(&a.s[6 * i]), a.rho[i]);
  }
  for (int i = 0; i < a.n; ++i)
    for (int j = i + 1; j < a.n; ++j) {
      const Vec3 rij = Vec3(&a.x[3 * i]) - Vec3(&a.x[3 * j]);
      if (!(rij.squaredNorm() < cut * cut)) continue;
      const Vec3 vij = Vec3(&a.v[3 * i]) - Vec3(&a.v[3 * j]);
      const am::KernelSide si = am::kernel_side(kp, G[i], det[i], rij);
      const am::KernelSide sj = am::kernel_side(kp, G[j], det[j], rij);
      const Vec3 g = am::kernel_pair(si, sj).gradW;
      const double Pi = paper ? am::visc_Pi_pair(vp, vij, rij, si.eta, sj.eta, c[i], c[j],
                                                 a.rho[i], a.rho[j])
                              : am::visc_Pi_pair_dissipative(vp, vij, g, si.eta, sj.eta, c[i],
                                                             c[j], a.rho[i], a.rho[j]);
      const Mat3 A = am::pair_tensor(sr[i], sr[j], Pi);
      const double mi = a.m[i], mj = a.m[j];
      const Vec3 fi = mi * am::pair_accel(mj, A, g);
      const Mat3 Li = am::pair_velgrad(mj, a.rho[j], vij, g);
      const Mat3 Lj = am::pair_velgrad(mi, a.rho[i], vij, g);
      for (int d = 0; d < 3; ++d) r.f[3 * i + d] += fi[d], r.f[3 * j + d] -= fi[d];
      r.drho[i] += am::pair_drho(mj, vij, g), r.drho[j] += am::pair_drho(mi, vij, g);
      r.du[i] += am::pair_du(mj, vij, A, g), r.du[j] += am::pair_du(mi, vij, A, g);
      for (int p = 0; p < 3; ++p)
        for (int q = 0; q < 3; ++q)
          r.L[9 * i + 3 * p + q] += Li(p, q), r.L[9 * j + 3 * p + q] += Lj(p, q);
      // r (x) f, Voigt xx yy zz xy xz yz, half to each atom
      const double v[6] = {rij[0] * fi[0], rij[1] * fi[1], rij[2] * fi[2],
                           rij[0] * fi[1], rij[0] * fi[2], rij[1] * fi[2]};
      for (int k = 0; k < 6; ++k) r.vir[6 * i + k] += 0.5 * v[k], r.vir[6 * j + k] += 0.5 * v[k];
    }
  return r;
}

// the cluster list and loop, set up as pair_asph.cpp does (one rank, no ghosts)
Rates cluster_loop(const Atoms &a, double cut, bool paper, bool virial, bool mixed = false)
{
  const am::KernelParams kp = am::kernel_params(ALPHA_W);
  std::vector<const double *> xp(a.n);
  for (int i = 0; i < a.n; ++i) xp[i] = &a.x[3 * i];
  std::vector<int> type(a.n, 1);
  int typeflag[2] = {0, 1}, inter_row[2] = {0, 1}, *interact[2] = {inter_row, inter_row};
  double cut_row[2] = {0.0, cut}, cutsq_row[2] = {0.0, cut * cut};
  const double *cutp[2] = {cut_row, cut_row};
  double *cutsq[2] = {cutsq_row, cutsq_row};
  pk::ClusterList cl;
  cl.build(xp.data(), type.data(), a.n, a.n, typeflag, interact, cutp, 0.0, 1);

  std::vector<double> cdata((std::size_t) cl.nclus * pk::NF * pk::LANES);
  std::vector<float> cdataf(cdata.size());
  for (int c = 0; c < cl.nclus; ++c) {
    double *blk = &cdata[(std::size_t) c * pk::NF * pk::LANES];
    pk::pack_cluster(cl, c, blk, [&](double *b, int l, int i) {
      const double p = am::eos_pressure(H_CR, a.rho[i], a.u[i]);
      double sr[6];
      asphtribo::pairmath::stress_over_rho2_sym6(p, &a.s[6 * i], a.rho[i], sr);
      pk::pack_atom(b, l, &a.x[3 * i],
                    asphtribo::paireval::prepare_side(
                        &a.g[9 * i], am::load_mat9(&a.g[9 * i]).determinant(), kp.norm, sr,
                        am::eos_sound_speed(H_CR, a.rho[i], p), a.rho[i], a.m[i], &a.v[3 * i]));
      return &a.x[3 * i];
    });
    pk::to_float_block(blk, &cdataf[(std::size_t) c * pk::NF * pk::LANES]);
  }
  const pk::Setup s = pk::loop_setup(pk::loop_model(kp.alpha_W, kp.eta_cut, A_PI, B_PI, EPS), cl,
                                     cdata.data(), cdataf.data(), cutsq);
  std::vector<double> acc((std::size_t) cl.nclus * pk::NACC * pk::LANES, 0.0);
  pk::Counts cnt = {0.0, 0.0, 0.0};
  pk::LoopVariant variant;
  variant.isa = loop_id;
  variant.newton = true;
  variant.paper = paper;
  variant.virial = virial;
  variant.mixed = mixed;
  pk::run_cluster_loop(variant, s, 0, cl.nclocal, acc.data(), cnt);

  Rates r(a.n);
  for (int c = 0; c < cl.nclus; ++c)
    for (int l = 0; l < cl.nvalid[c]; ++l) {
      const int i = cl.perm[(std::size_t) c * pk::LANES + l];
      for (int d = 0; d < 3; ++d) r.f[3 * i + d] = acc[pk::acc_at(c, pk::AF + d, l)];
      r.drho[i] = acc[pk::acc_at(c, pk::ADRHO, l)];
      r.du[i] = acc[pk::acc_at(c, pk::ADU, l)];
      for (int k = 0; k < 9; ++k) r.L[9 * i + k] = acc[pk::acc_at(c, pk::AL + k, l)];
      for (int k = 0; k < 6; ++k) r.vir[6 * i + k] = acc[pk::acc_at(c, pk::AV + k, l)];
    }
  // every pair within the cutoff counted twice (newton on, no ghosts)
  int pairs = 0;
  for (int i = 0; i < a.n; ++i)
    for (int j = i + 1; j < a.n; ++j) {
      double r2 = 0.0;
      for (int d = 0; d < 3; ++d) r2 += std::pow(a.x[3 * i + d] - a.x[3 * j + d], 2);
      pairs += r2 < cut * cut;
    }
  EXPECT_EQ(cnt.cut, 2.0 * pairs);
  return r;
}

double maxabs(const std::vector<double> &v)
{
  double m = 0.0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

void expect_close(const std::vector<double> &got, const std::vector<double> &want,
                  const char *what, double rtol = 1e-12)
{
  const double scale = maxabs(want);
  ASSERT_GT(scale, 0.0) << what;
  double err = 0.0;
  for (std::size_t k = 0; k < want.size(); ++k) err = std::max(err, std::fabs(got[k] - want[k]));
  EXPECT_LT(err, rtol * scale) << what << ": max error " << err << " of " << scale
                                << " (loop " << pk::cluster_loop_name(loop_id) << ")";
}

// 6 x 5 x 4 atoms: 15 clusters of 8, the cutoff (2.5) cuts through clusters; 7 x 5 x 3:
// 13 clusters of 8 and one of a single atom (padding lanes on both sides of a pair, and
// the odd atom of the float AVX-512 loop's two-atom passes)
void compare(bool paper, int nx = 6, int ny = 5, int nz = 4)
{
  const Atoms a = make_atoms(nx, ny, nz, paper ? 11u : 12u);
  const Rates want = reference(a, 2.5, paper);
  const Rates got = cluster_loop(a, 2.5, paper, true);
  expect_close(got.f, want.f, "f");
  expect_close(got.drho, want.drho, "drho/dt");
  expect_close(got.du, want.du, "du/dt");
  expect_close(got.L, want.L, "L");
  expect_close(got.vir, want.vir, "per-atom virial");
  // without the virial, the same rates (to round-off: the compiler may contract the
  // two variants' arithmetic into FMAs differently)
  const Rates novir = cluster_loop(a, 2.5, paper, false);
  expect_close(novir.f, want.f, "f without the virial");
  expect_close(novir.L, want.L, "L without the virial");
}

}    // namespace

// precision mixed: the per-pair arithmetic in float, the sums in double
void compare_mixed(bool paper, int nx = 6, int ny = 5, int nz = 4)
{
  const Atoms a = make_atoms(nx, ny, nz, paper ? 21u : 22u);
  const Rates want = reference(a, 2.5, paper);
  const Rates got = cluster_loop(a, 2.5, paper, true, true);
  // float's 6e-8 per operation, a few hundred operations and sums of 100 pairs
  for (auto [g, w, what] : {std::tuple{&got.f, &want.f, "f"}, {&got.drho, &want.drho, "drho"},
                            {&got.du, &want.du, "du"}, {&got.L, &want.L, "L"},
                            {&got.vir, &want.vir, "virial"}}) {
    expect_close(*g, *w, what, 2e-5);
    // and it is float: not the double result (so the test sees the mixed loop at all)
    double err = 0.0;
    for (std::size_t k = 0; k < w->size(); ++k) err = std::max(err, std::fabs((*g)[k] - (*w)[k]));
    EXPECT_GT(err, 1e-12 * maxabs(*w)) << what;
  }
  // momentum: each pair's force on j is minus that on i, summed in double
  for (int d = 0; d < 3; ++d) {
    double sum = 0.0;
    for (int i = 0; i < a.n; ++i) sum += got.f[3 * i + d];
    EXPECT_LT(std::fabs(sum), 1e-13 * maxabs(got.f) * a.n) << d;
  }
}

// each test once per vector loop (by its isa name); a loop that this CPU or build cannot
// run is skipped
class ClusterLoop : public ::testing::TestWithParam<const char *> {
 protected:
  void SetUp() override
  {
    loop_id = pk::find_cluster_loop(GetParam());
    if (loop_id < 0) GTEST_SKIP() << "this CPU or build cannot run the " << GetParam() << " loop";
  }
};
INSTANTIATE_TEST_SUITE_P(Isa, ClusterLoop, ::testing::Values("avx512", "avx2", "baseline"),
                         [](const ::testing::TestParamInfo<const char *> &p) {
                           return std::string(p.param);
                         });

// Catches: a term of the float loop that differs from the double reference beyond
// float round-off (a constant left in double is harmless, a wrong one is not), a
// float block packed wrongly, and momentum no longer conserved pair by pair.
TEST_P(ClusterLoop, MixedPrecisionWithinFloatRoundOff) { compare_mixed(false); }
TEST_P(ClusterLoop, MixedPrecisionPaperViscosity) { compare_mixed(true); }
TEST_P(ClusterLoop, MixedPrecisionPartialCluster) { compare_mixed(false, 7, 5, 3); }

// Catches: any term of the vector loop (kernel gradient, viscosity, stress tensor,
// velocity gradient, the j side, the virial) differing from the Eigen reference, a
// pair lost or doubled by the cluster list or the lane masks, and a compiler that
// vectorises the loop wrongly for the target (the cross test runs this on aarch64).
TEST_P(ClusterLoop, MatchesDirectSumDissipative) { compare(false); }
TEST_P(ClusterLoop, MatchesDirectSumPaperViscosity) { compare(true); }
TEST_P(ClusterLoop, MatchesDirectSumPartialCluster) { compare(false, 7, 5, 3); }

// Catches: isa auto taking other than the widest loop that runs, a loop named that
// cannot run given in place of an error, and an unknown name taken as a loop.
TEST(ClusterLoopPick, AutoIsTheWidestThatRuns)
{
  int widest = pk::LOOP_BASELINE;
  for (const char *isa : {"avx2", "avx512"})
    if (pk::find_cluster_loop(isa) >= 0) widest = pk::find_cluster_loop(isa);
  EXPECT_EQ(pk::find_cluster_loop("auto"), widest);
  EXPECT_EQ(pk::find_cluster_loop("baseline"), pk::LOOP_BASELINE);
  for (const char *isa : {"avx512", "avx2"}) {
    const int id = pk::find_cluster_loop(isa);
    EXPECT_TRUE(id == pk::LOOP_UNSUPPORTED || std::string(pk::cluster_loop_name(id)) == isa) << isa;
  }
  for (const char *isa : {"sse9", "AVX2", "", "avx512 "})
    EXPECT_EQ(pk::find_cluster_loop(isa), pk::LOOP_UNKNOWN) << "'" << isa << "'";
  // CPUs without AVX-512, and without AVX2 too (bit k: loop k runs)
  const unsigned no512 = 1u << pk::LOOP_BASELINE | 1u << pk::LOOP_AVX2, base = 1u;
  EXPECT_EQ(pk::find_cluster_loop("auto", no512), pk::LOOP_AVX2);
  EXPECT_EQ(pk::find_cluster_loop("avx512", no512), pk::LOOP_UNSUPPORTED);
  EXPECT_EQ(pk::find_cluster_loop("avx2", no512), pk::LOOP_AVX2);
  EXPECT_EQ(pk::find_cluster_loop("auto", base), pk::LOOP_BASELINE);
  EXPECT_EQ(pk::find_cluster_loop("avx2", base), pk::LOOP_UNSUPPORTED);
  EXPECT_EQ(pk::find_cluster_loop("baseline", base), pk::LOOP_BASELINE);
}
