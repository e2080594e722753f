/* ----------------------------------------------------------------------
   ASPH-TRIBO: cluster-pair list and the dispatch of the vectorised pair loop;
   see pair_asph_cluster.h.
------------------------------------------------------------------------- */

#include "pair_asph_cluster.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace asphtribo {
namespace pairkernel {

  namespace {

    // idx[lo, hi) re-ordered into compact groups of W: split at a multiple of W near
    // the middle of the longest extent, recursively (a k-d tree with W-atom leaves,
    // every leaf full but the last)
    void kd_order(const double *const *x, std::vector<int> &idx, int lo, int hi)
    {
      const int n = hi - lo;
      if (n <= W) return;
      double blo[3], bhi[3];
      for (int a = 0; a < 3; ++a) blo[a] = bhi[a] = x[idx[lo]][a];
      for (int m = lo + 1; m < hi; ++m)
        for (int a = 0; a < 3; ++a)
          blo[a] = std::min(blo[a], x[idx[m]][a]), bhi[a] = std::max(bhi[a], x[idx[m]][a]);
      int d = 0;
      for (int a = 1; a < 3; ++a)
        if (bhi[a] - blo[a] > bhi[d] - blo[d]) d = a;
      const int mid = lo + W * ((n / W + 1) / 2);
      std::nth_element(idx.begin() + lo, idx.begin() + mid, idx.begin() + hi,
                       [x, d](int i, int j) { return x[i][d] < x[j][d]; });
      kd_order(x, idx, lo, mid);
      kd_order(x, idx, mid, hi);
    }

  }    // namespace

  void ClusterList::build(const double *const *x, const int *type, int nlocal, int nall,
                          const int *typeflag, int *const *interact, const double *const *cut,
                          double skin, int newton, int nthreads)
  {
    int ntypes = 0;
    for (int i = 0; i < nall; ++i) ntypes = std::max(ntypes, type[i]);

    // clusters: owned atoms by type, then ghost atoms by type
    perm.clear();
    ctype.clear();
    nvalid.clear();
    std::vector<std::vector<int>> bytype(ntypes + 1);
    for (int pass = 0; pass < 2; ++pass) {
      for (auto &v : bytype) v.clear();
      const int b = pass ? nlocal : 0, e = pass ? nall : nlocal;
      for (int i = b; i < e; ++i)
        if (typeflag[type[i]]) bytype[type[i]].push_back(i);
      for (int t = 1; t <= ntypes; ++t) {
        auto &v = bytype[t];
        kd_order(x, v, 0, (int) v.size());
        for (std::size_t n = 0; n < v.size(); n += W) {
          const int cnt = (int) std::min<std::size_t>(W, v.size() - n);
          for (int l = 0; l < W; ++l) perm.push_back(l < cnt ? v[n + l] : -1);
          ctype.push_back(t);
          nvalid.push_back(cnt);
        }
      }
      if (!pass) nclocal = (int) ctype.size();
    }
    nclus = (int) ctype.size();

    // bounding boxes and centres
    box.assign((std::size_t) 6 * nclus, 0.0);
    double hmax = 0.0, clo[3] = {0, 0, 0}, chi[3] = {0, 0, 0};
    for (int c = 0; c < nclus; ++c) {
      double *bx = &box[(std::size_t) 6 * c];
      for (int a = 0; a < 3; ++a) bx[a] = bx[3 + a] = x[perm[(std::size_t) c * W]][a];
      for (int l = 1; l < nvalid[c]; ++l)
        for (int a = 0; a < 3; ++a) {
          const double v = x[perm[(std::size_t) c * W + l]][a];
          bx[a] = std::min(bx[a], v), bx[3 + a] = std::max(bx[3 + a], v);
        }
      for (int a = 0; a < 3; ++a) {
        hmax = std::max(hmax, 0.5 * (bx[3 + a] - bx[a]));
        const double cen = 0.5 * (bx[a] + bx[3 + a]);
        if (c == 0 || cen < clo[a]) clo[a] = cen;
        if (c == 0 || cen > chi[a]) chi[a] = cen;
      }
    }

    // a grid of the cluster centres with cells no smaller than the largest reach
    double cutmax = 0.0;
    for (int i = 1; i <= ntypes; ++i)
      for (int j = 1; j <= ntypes; ++j)
        if (typeflag[i] && typeflag[j] && interact[i][j]) cutmax = std::max(cutmax, cut[i][j]);
    const double reach = cutmax + skin + 2.0 * hmax + 1e-12;
    int nc[3];
    for (int a = 0; a < 3; ++a) nc[a] = std::max(1, std::min(1024, (int) ((chi[a] - clo[a]) / reach) + 1));
    auto cell_of = [&](int c, int a) {
      const double cen = 0.5 * (box[(std::size_t) 6 * c + a] + box[(std::size_t) 6 * c + 3 + a]);
      return std::min(nc[a] - 1, std::max(0, (int) ((cen - clo[a]) / reach)));
    };
    const std::size_t ncell = (std::size_t) nc[0] * nc[1] * nc[2];
    std::vector<int> cstart(ncell + 1, 0), cmem(nclus);
    std::vector<int> cid(nclus);
    for (int c = 0; c < nclus; ++c) {
      cid[c] = (cell_of(c, 2) * nc[1] + cell_of(c, 1)) * nc[0] + cell_of(c, 0);
      ++cstart[cid[c] + 1];
    }
    std::partial_sum(cstart.begin(), cstart.end(), cstart.begin());
    {
      std::vector<int> fill(cstart.begin(), cstart.end() - 1);
      for (int c = 0; c < nclus; ++c) cmem[fill[cid[c]]++] = c;
    }

    // cluster pairs: A owned; B == A, owned B > A, or ghost B; boxes within cut + skin.
    // A's j clusters appended to (jcv, rv)
    auto list_of = [&](int A, std::vector<int> &jcv, std::vector<unsigned char> &rv) {
      const double *ba = &box[(std::size_t) 6 * A];
      const int ta = ctype[A];
      const int ca[3] = {cell_of(A, 0), cell_of(A, 1), cell_of(A, 2)};
      const std::size_t start = jcv.size();
      for (int kz = std::max(0, ca[2] - 1); kz <= std::min(nc[2] - 1, ca[2] + 1); ++kz)
        for (int ky = std::max(0, ca[1] - 1); ky <= std::min(nc[1] - 1, ca[1] + 1); ++ky)
          for (int kx = std::max(0, ca[0] - 1); kx <= std::min(nc[0] - 1, ca[0] + 1); ++kx) {
            const int cell = (kz * nc[1] + ky) * nc[0] + kx;
            for (int m = cstart[cell]; m < cstart[cell + 1]; ++m) {
              const int B = cmem[m];
              if (B < nclocal && B < A) continue;
              const int tb = ctype[B];
              if (!interact[ta][tb]) continue;
              const double *bb = &box[(std::size_t) 6 * B];
              double d2 = 0.0;
              for (int a = 0; a < 3; ++a) {
                const double d = std::max({0.0, bb[a] - ba[3 + a], ba[a] - bb[3 + a]});
                d2 += d * d;
              }
              const double r = cut[ta][tb] + skin;
              if (!(d2 < r * r)) continue;
              unsigned char rule = 0;
              if (newton && B >= nclocal) {
                // decided for the list's lifetime: until the next rebuild atoms move
                // less than skin/2 each, so an x order is settled here only if the
                // boxes are more than skin apart (found with 4 ranks on LAMMPS 2025,
                // whose ghost clusters differ: a pair whose x order flipped between
                // rebuilds was skipped by both ranks)
                if (bb[3] < ba[0] - skin) continue;    // every j below every i in x
                rule = !(bb[0] > ba[3] + skin);        // not every j above every i
              }
              jcv.push_back(B);
              rv.push_back(rule);
            }
          }
      // in memory order, for the cache
      std::vector<std::pair<int, unsigned char>> e(jcv.size() - start);
      for (std::size_t n = 0; n < e.size(); ++n) e[n] = {jcv[start + n], rv[start + n]};
      std::sort(e.begin(), e.end());
      for (std::size_t n = 0; n < e.size(); ++n) jcv[start + n] = e[n].first, rv[start + n] = e[n].second;
    };
    // over nthreads chunks of A (the serial part of a re-neighbouring otherwise: 0.4 of a
    // step on 2 threads with the paper's system), concatenated in order: the same list
    const int nt = std::max(1, std::min(nthreads, nclocal));
    std::vector<std::vector<int>> tjc(nt);
    std::vector<std::vector<unsigned char>> trule(nt);
    std::vector<int> count(nclocal);
#if defined(_OPENMP)
#pragma omp parallel for schedule(static) num_threads(nt)
#endif
    for (int t = 0; t < nt; ++t) {
      const int a0 = (int) ((long long) nclocal * t / nt);
      const int a1 = (int) ((long long) nclocal * (t + 1) / nt);
      for (int A = a0; A < a1; ++A) {
        const std::size_t before = tjc[t].size();
        list_of(A, tjc[t], trule[t]);
        count[A] = (int) (tjc[t].size() - before);
      }
    }
    first.assign(nclocal + 1, 0);
    for (int A = 0; A < nclocal; ++A) first[A + 1] = first[A] + count[A];
    if (nt == 1) {    // (no copy: the list is 50 MB with the paper's system)
      jc.swap(tjc[0]);
      jrule.swap(trule[0]);
    } else {
      jc.clear();
      jrule.clear();
      jc.reserve(first[nclocal]);
      jrule.reserve(first[nclocal]);
      for (int t = 0; t < nt; ++t) {
        jc.insert(jc.end(), tjc[t].begin(), tjc[t].end());
        jrule.insert(jrule.end(), trule[t].begin(), trule[t].end());
        std::vector<int>().swap(tjc[t]);
        std::vector<unsigned char>().swap(trule[t]);
      }
    }
  }

  double ClusterList::lane_fill() const
  {
    double n = 0.0;
    for (int v : nvalid) n += v;
    return nclus ? n / ((double) nclus * W) : 1.0;
  }

  // ---------------------------------------------------------------------
  // dispatch: the loop compiled three times, for AVX-512, AVX2 + FMA and the baseline
  // (SSE2), one picked by the CPU's features at the first call. (GCC's
  // target_clones("arch=...") would test the CPU model, which virtual machines often
  // do not report: feature tests instead.)

  Setup ClusterList::setup(double alpha_W, double eta_cut, double alpha_Pi, double beta_Pi,
                           double eps, const double *cdata, const float *cdataf,
                           double **cutsq) const
  {
    Setup s;
    s.alpha_W = alpha_W;
    s.etacut2 = eta_cut * eta_cut;
    s.alpha_Pi = alpha_Pi;
    s.beta_Pi = beta_Pi;
    s.eps2 = eps * eps;
    s.cdata = cdata;
    s.cdataf = cdataf;
    s.ctype = ctype.data();
    s.nvalid = nvalid.data();
    s.first = first.data();
    s.jc = jc.data();
    s.jrule = jrule.data();
    s.cbox = box.data();
    s.cutsq = cutsq;
    s.nclocal = nclocal;
    return s;
  }

  namespace {

    using LoopFn = void (*)(int, int, int, const Setup &, int, int, double *, Counts &);

    template <int NEWTON, int PAPER, typename T, int R, bool PICK>
    inline __attribute__((always_inline)) void loop_body(int virial, const Setup &s, int lo,
                                                         int hi, double *acc, Counts &cnt)
    {
      if (virial)
        cluster_loop<NEWTON, PAPER, true, T, R, PICK>(s, lo, hi, acc, cnt);
      else
        cluster_loop<NEWTON, PAPER, false, T, R, PICK>(s, lo, hi, acc, cnt);
    }

    // T: double, or float for precision mixed; R: i atoms per pass; PICK: the passes of
    // a j cluster picked by one test of all atoms (cluster_loop); each its own function,
    // so that each can have its own target options
#define ASPHTRIBO_LOOP_FN(NAME, ATTR, T, R, PICK)                                       \
  ATTR void NAME(int newton, int paper, int virial, const Setup &s, int lo, int hi,      \
                 double *acc, Counts &cnt)                                               \
  {                                                                                      \
    if (newton)                                                                          \
      paper ? loop_body<1, 1, T, R, PICK>(virial, s, lo, hi, acc, cnt)                   \
            : loop_body<1, 0, T, R, PICK>(virial, s, lo, hi, acc, cnt);                  \
    else                                                                                 \
      paper ? loop_body<0, 1, T, R, PICK>(virial, s, lo, hi, acc, cnt)                   \
            : loop_body<0, 0, T, R, PICK>(virial, s, lo, hi, acc, cnt);                  \
  }

    ASPHTRIBO_LOOP_FN(loop_base, , double, 1, true)
    ASPHTRIBO_LOOP_FN(loop_base_mixed, , float, 1, true)
#if defined(__x86_64__) && defined(__GNUC__)
#define ASPHTRIBO_HAVE_X86_CLONES 1
    ASPHTRIBO_LOOP_FN(loop_avx2, __attribute__((target("avx2,fma"))), double, 1, true)
    ASPHTRIBO_LOOP_FN(loop_avx2_mixed, __attribute__((target("avx2,fma"))), float, 1, true)
    // (a branch per pass here, not PICK: faster on AVX-512, doc/performance.md section 5)
    ASPHTRIBO_LOOP_FN(loop_avx512, __attribute__((target("avx512f,avx2,fma"))), double, 1, false)
    // float on AVX-512: two i atoms per pass, 16 lanes, one zmm (a one-atom, 8-lane
    // float loop leaves half of each register empty); a branch per pass here too
    // (doc/performance.md sections 5 and 6)
    ASPHTRIBO_LOOP_FN(loop_avx512_mixed, __attribute__((target("avx512f,avx2,fma"))), float, 2,
                      false)
#endif

    struct Loops {
      LoopFn dbl, mixed;    // null: not compiled in this build
    };

    // by the ids of pair_asph_cluster.h (LOOP_BASELINE, LOOP_AVX2, LOOP_AVX512)
    const char *const loop_names[NLOOPS] = {"baseline", "avx2", "avx512"};
    const Loops loops[NLOOPS] = {
        {loop_base, loop_base_mixed},
#if defined(ASPHTRIBO_HAVE_X86_CLONES)
        {loop_avx2, loop_avx2_mixed},
        {loop_avx512, loop_avx512_mixed},
#else
        {nullptr, nullptr},
        {nullptr, nullptr},
#endif
    };

  }    // namespace

  // compiled here and the CPU has the instructions
  unsigned runnable_loops()
  {
    unsigned mask = 1u << LOOP_BASELINE;
#if defined(ASPHTRIBO_HAVE_X86_CLONES)
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) mask |= 1u << LOOP_AVX2;
    if (__builtin_cpu_supports("avx512f")) mask |= 1u << LOOP_AVX512;
#endif
    return mask;
  }

  int find_cluster_loop(const std::string &isa, unsigned runnable)
  {
    if (isa == "auto") {
      for (int k = NLOOPS - 1; k > 0; --k)
        if (runnable >> k & 1u) return k;
      return LOOP_BASELINE;
    }
    for (int k = 0; k < NLOOPS; ++k)
      if (isa == loop_names[k]) return runnable >> k & 1u ? k : LOOP_UNSUPPORTED;
    return LOOP_UNKNOWN;
  }

  int find_cluster_loop(const std::string &isa) { return find_cluster_loop(isa, runnable_loops()); }

  const char *cluster_loop_name(int loop)
  {
    return loop >= 0 && loop < NLOOPS ? loop_names[loop] : "none";
  }

  void run_cluster_loop(int loop, int newton, int paper, int virial, int mixed, const Setup &s,
                        int lo, int hi, double *acc, Counts &cnt)
  {
    (mixed ? loops[loop].mixed : loops[loop].dbl)(newton, paper, virial, s, lo, hi, acc, cnt);
  }

}    // namespace pairkernel
}    // namespace asphtribo
