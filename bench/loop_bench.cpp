// The pair loop of pair_style asph alone (pair_asph_loop.h over the cluster list of
// pair_asph_cluster.cpp), without LAMMPS: section 1's slab of doc/performance.md (the CG
// alpha-SiO2 lattice, 40 x 40 x 10 particles, G = (0.2, 0.2, 0.05)/um), not periodic,
// one thread. It times the loop call alone, min over the reps, and counts the passes
// that run (an i atom against a j cluster whose box it reaches), so that the cost per
// pass and the share of lanes in those passes that hold a pair are known. Much quieter
// than a LAMMPS run, so that two builds of the loop can be told apart
// (bench/loop_bench.py interleaves them).
//
//   asph_loop_bench [CUT_UM [PRECISION [REPS [ISA]]]]   PRECISION: double | mixed
//   ISA: auto (default) | avx512 | avx2 | baseline, as pair_style asph's keyword isa

#include "asph_math.h"
#include "pair_asph_cluster.h"
#include "pair_asph_dispatch.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <random>
#include <vector>

namespace am = asphtribo::math;
namespace pk = asphtribo::pairloop;

namespace {
// 64-byte aligned storage, as pair_style asph gets from LAMMPS' Memory::smalloc (a
// posix_memalign to LAMMPS_MEMALIGN = 64, CMake's default): a std::vector's large blocks
// start 16 bytes past a cache line here, so that every 64-byte load of a block or a sum
// would straddle two lines (the AVX-512 double loop up to 1.18x slower so)
template <typename T> struct Aligned64 {
  using value_type = T;
  Aligned64() = default;
  template <typename U> Aligned64(const Aligned64<U> &) {}
  T *allocate(std::size_t n)
  {
    void *p = nullptr;
    if (posix_memalign(&p, 64, n * sizeof(T))) throw std::bad_alloc();
    return static_cast<T *>(p);
  }
  void deallocate(T *p, std::size_t) { std::free(p); }
  template <typename U> bool operator==(const Aligned64<U> &) const { return true; }
  template <typename U> bool operator!=(const Aligned64<U> &) const { return false; }
};
template <typename T> using AlignedVector = std::vector<T, Aligned64<T>>;
}    // namespace

int main(int argc, char **argv)
{
  const double cut = argc > 1 ? std::atof(argv[1]) : 8.0;
  const bool mixed = argc > 2 && !std::strcmp(argv[2], "mixed");
  if (argc > 2 && !mixed && std::strcmp(argv[2], "double")) {
    std::fprintf(stderr, "asph_loop_bench: precision must be double or mixed, not %s\n", argv[2]);
    return 2;
  }
  const int reps = argc > 3 ? std::atoi(argv[3]) : 5;
  if (!(cut > 0.0) || reps < 1) {
    std::fprintf(stderr, "usage: asph_loop_bench [CUT_UM > 0 [double|mixed [REPS >= 1 "
                 "[auto|avx512|avx2|baseline]]]]\n");
    return 2;
  }
  const char *isa = argc > 4 ? argv[4] : "auto";
  const int loop = pk::find_cluster_loop(isa);
  if (loop < 0) {
    std::fprintf(stderr, "asph_loop_bench: isa %s %s\n", isa,
                 loop == pk::LOOP_UNKNOWN ? "must be auto, avx512, avx2 or baseline"
                                          : "is a loop that this CPU or build cannot run");
    return 2;
  }

  // the lattice of bench/run.py (orthogonal cell 0.7374 x 1.4748 x 0.7373 um, 2 sites)
  const int nx = 40, ny = 40, nz = 10;
  const double LA = 0.7374, LC = 0.7373, MASS = 1.061, RHO = 2.648;
  std::mt19937 gen(12);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<double> x, v;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        x.insert(x.end(), {i * LA + 0.5 * LA * (j % 2), j * LA, k * LC});
        // random velocities up to 1 um/us = 1 m/s, so that the viscosity branch is taken
        // by about half the pairs
        for (int d = 0; d < 3; ++d) v.push_back(U(gen));
      }
  const int n = (int) x.size() / 3;
  const double g[9] = {0.2, 0, 0, 0, 0.2, 0, 0, 0, 0.05};
  const am::KernelParams kp = am::kernel_params(0.1);

  std::vector<const double *> xp(n);
  for (int i = 0; i < n; ++i) xp[i] = &x[3 * i];
  std::vector<int> type(n, 1);
  int typeflag[2] = {0, 1}, inter_row[2] = {0, 1}, *interact[2] = {inter_row, inter_row};
  double cut_row[2] = {0.0, cut}, cutsq_row[2] = {0.0, cut * cut};
  const double *cutp[2] = {cut_row, cut_row};
  double *cutsq[2] = {cutsq_row, cutsq_row};
  pk::ClusterList cl;
  cl.build(xp.data(), type.data(), n, n, typeflag, interact, cutp, 0.3, 1);

  // the blocks: sigma/rho^2 compressive with some shear, c, rho and m the same for all
  AlignedVector<double> cdata((std::size_t) cl.nclus * pk::NF * pk::LANES);
  AlignedVector<float> cdataf(cdata.size());
  for (int c = 0; c < cl.nclus; ++c) {
    double *blk = &cdata[(std::size_t) c * pk::NF * pk::LANES];
    pk::pack_cluster(cl, c, blk, [&](double *b, int l, int i) {
      const double sr[6] = {-1e3 * (1 + 0.1 * U(gen)), -1e3, -1e3, 10 * U(gen), 10 * U(gen),
                            10 * U(gen)};
      pk::pack_atom(b, l, &x[3 * i],
                    asphtribo::paireval::prepare_side(g, 0.2 * 0.2 * 0.05, kp.norm, sr, 4.0, RHO,
                                                      MASS, &v[3 * i]));
      return &x[3 * i];
    });
    pk::to_float_block(blk, &cdataf[(std::size_t) c * pk::NF * pk::LANES]);
  }
  const pk::Setup s = pk::loop_setup(pk::loop_model(kp.alpha_W, kp.eta_cut, 2.0, 5.0, 0.01), cl,
                                     cdata.data(), cdataf.data(), cutsq);

  // the passes listed and the passes run (the loop's skip test; no ghosts here)
  long listed = 0, run = 0;
  for (int A = 0; A < cl.nclocal; ++A)
    for (int q = cl.first[A]; q < cl.first[A + 1]; ++q) {
      const double *bx = &cl.box[(std::size_t) 6 * cl.jc[q]];
      for (int a = 0; a < cl.nvalid[A]; ++a) {
        const double d2 = pk::box_gap2(cdata[pk::at(A, pk::X, a)], cdata[pk::at(A, pk::X + 1, a)],
                                       cdata[pk::at(A, pk::X + 2, a)], bx);
        ++listed;
        run += d2 < cut * cut;
      }
    }

  pk::LoopVariant variant;    // newton on, the dissipative viscosity, no virial
  variant.isa = loop;
  variant.newton = true;
  variant.mixed = mixed;
  AlignedVector<double> acc((std::size_t) cl.nclus * pk::NACC * pk::LANES);
  double best = 1e30;
  pk::Counts cnt{};
  for (int r = 0; r < reps; ++r) {
    std::fill(acc.begin(), acc.end(), 0.0);
    cnt = {0.0, 0.0, 0.0};
    const auto t0 = std::chrono::steady_clock::now();
    pk::run_cluster_loop(variant, s, 0, cl.nclocal, acc.data(), cnt);
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  const double pairs = 0.5 * cnt.cut;
  double fsum[3] = {0.0, 0.0, 0.0};    // momentum: every pair adds +f and -f
  for (int c = 0; c < cl.nclus; ++c)
    for (int l = 0; l < cl.nvalid[c]; ++l)
      for (int d = 0; d < 3; ++d) fsum[d] += acc[pk::acc_at(c, pk::AF + d, l)];
  // a hash of the accumulators' bits: two builds whose arithmetic is the same in the same
  // order print the same one
  std::uint64_t hash = 1469598103934665603ull;
  for (double a : acc) {
    std::uint64_t b;
    std::memcpy(&b, &a, sizeof b);
    hash = (hash ^ b) * 1099511628211ull;
  }
  std::printf("loop %s precision %s cut %g um: %d atoms, %.0f pairs, %ld of %ld passes run "
              "(%.3f), lanes of those holding a pair %.3f\n",
              pk::cluster_loop_name(loop), mixed ? "mixed" : "double", cut, n, pairs, run, listed,
              (double) run / listed, pairs / (pk::LANES * (double) run));
  std::printf("time %.4f s (min of %d)  %.2f ns per pass run  %.3f ns per pair  "
              "sum of f %.2e %.2e %.2e  hash %016llx\n",
              best, reps, 1e9 * best / run, 1e9 * best / pairs, fsum[0], fsum[1], fsum[2],
              (unsigned long long) hash);
  return 0;
}
