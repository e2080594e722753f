// ASPH-TRIBO: time of the kernel-reach check of pair_style asph per atom, for
// bench/reach_bench.py. Header-only math layer, no LAMMPS. The loop of
// PairASPH::check_reach: is lambda_min(G) above eta_cut/limit for each owned atom
// (no eigen solve); and, timed apart, the eigen solve eta_cut/lambda_min(G) that the
// check makes only once an atom is past its limit.
//   reach_bench NATOMS REPEATS   ->  "reach check: N atoms, T ns per atom ..."

#include "asph_math.h"
#include "asph_pair_math.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

namespace am = asphtribo::math;

int main(int argc, char **argv)
{
  const int n = argc > 1 ? std::atoi(argv[1]) : 100000;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 20;
  // kernels of a deformed body: G = R diag(l) R^T with l in [0.3, 0.8] per um
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> lam(0.3, 0.8), ang(0.0, 3.14159);
  std::vector<double> g((size_t) n * 9);
  for (int i = 0; i < n; ++i) {
    const am::Mat3 R = (Eigen::AngleAxisd(ang(rng), Eigen::Vector3d::UnitZ()) *
                        Eigen::AngleAxisd(ang(rng), Eigen::Vector3d::UnitX()))
                           .toRotationMatrix();
    const am::Mat3 G = R * Eigen::Vector3d(lam(rng), lam(rng), lam(rng)).asDiagonal() *
                       R.transpose();
    am::store_mat9(G, &g[(size_t) i * 9]);
  }
  const double eta_cut = 3.4284;
  const double limit = 20.0;    // above every reach here: the test runs over all atoms
  double best = 1e300, best_eig = 1e300, sink = 0.0;
  int past = 0;
  for (int r = 0; r < reps; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i)
      past += !asphtribo::pairmath::min_eigenvalue_above(&g[(size_t) i * 9], eta_cut / limit);
    double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (t < best) best = t;
    t0 = std::chrono::steady_clock::now();
    double reach = 0.0;
    for (int i = 0; i < n; ++i)
      reach = std::fmax(reach, am::cutoff_semi_axis(am::load_mat9(&g[(size_t) i * 9]), eta_cut));
    t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    sink += reach;
    if (t < best_eig) best_eig = t;
  }
  std::printf("reach check: %d atoms, %.2f ns per atom (past the limit: %d); eigen solve "
              "%.2f ns per atom (largest reach %.6g)\n",
              n, 1e9 * best / n, past, 1e9 * best_eig / n, sink / reps);
  return 0;
}
