/* ----------------------------------------------------------------------
   ASPH-TRIBO: the cluster-pair list of pair_style asph and the pair loop's
   set-up over it; see pair_asph_cluster.h (the loop's dispatch:
   pair_asph_dispatch.cpp).
------------------------------------------------------------------------- */

#include "pair_asph_cluster.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace asphtribo {
namespace pairloop {

  namespace {

    // idx[lo, hi) re-ordered into compact groups of LANES: split at a multiple of LANES near
    // the middle of the longest extent, recursively (a k-d tree with LANES-atom leaves,
    // every leaf full but the last)
    void kd_order(const double *const *x, std::vector<int> &idx, int lo, int hi)
    {
      const int n = hi - lo;
      if (n <= LANES) return;
      double blo[3], bhi[3];
      for (int a = 0; a < 3; ++a) blo[a] = bhi[a] = x[idx[lo]][a];
      for (int m = lo + 1; m < hi; ++m)
        for (int a = 0; a < 3; ++a)
          blo[a] = std::min(blo[a], x[idx[m]][a]), bhi[a] = std::max(bhi[a], x[idx[m]][a]);
      int d = 0;
      for (int a = 1; a < 3; ++a)
        if (bhi[a] - blo[a] > bhi[d] - blo[d]) d = a;
      const int mid = lo + LANES * ((n / LANES + 1) / 2);
      std::nth_element(idx.begin() + lo, idx.begin() + mid, idx.begin() + hi,
                       [x, d](int i, int j) { return x[i][d] < x[j][d]; });
      kd_order(x, idx, lo, mid);
      kd_order(x, idx, mid, hi);
    }

  }    // namespace

  // a grid of the cluster centres with cells no smaller than reach, and the clusters
  // of each cell (CSR: cmem[cstart[cell], cstart[cell + 1]))
  struct CellGrid {
    int nc[3];
    double clo[3], reach;
    std::vector<int> cstart, cmem;

    int cell_of(const double *bx, int a) const
    {
      const double cen = 0.5 * (bx[a] + bx[3 + a]);
      return std::min(nc[a] - 1, std::max(0, (int) ((cen - clo[a]) / reach)));
    }
  };

  static CellGrid make_grid(const std::vector<double> &box, int nclus, const double *clo,
                            const double *chi, double reach)
  {
    CellGrid g;
    g.reach = reach;
    for (int a = 0; a < 3; ++a) {
      g.clo[a] = clo[a];
      g.nc[a] = std::max(1, std::min(1024, (int) ((chi[a] - clo[a]) / reach) + 1));
    }
    const std::size_t ncell = (std::size_t) g.nc[0] * g.nc[1] * g.nc[2];
    g.cstart.assign(ncell + 1, 0);
    g.cmem.resize(nclus);
    std::vector<int> cid(nclus);
    for (int c = 0; c < nclus; ++c) {
      const double *bx = &box[(std::size_t) 6 * c];
      cid[c] = (g.cell_of(bx, 2) * g.nc[1] + g.cell_of(bx, 1)) * g.nc[0] + g.cell_of(bx, 0);
      ++g.cstart[cid[c] + 1];
    }
    std::partial_sum(g.cstart.begin(), g.cstart.end(), g.cstart.begin());
    std::vector<int> fill(g.cstart.begin(), g.cstart.end() - 1);
    for (int c = 0; c < nclus; ++c) g.cmem[fill[cid[c]]++] = c;
    return g;
  }

  // clusters: owned atoms by type, then ghost atoms by type
  void ClusterList::make_clusters(const double *const *x, const int *type, int nlocal, int nall,
                                  const int *typeflag, int ntypes)
  {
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
        for (std::size_t n = 0; n < v.size(); n += LANES) {
          const int cnt = (int) std::min<std::size_t>(LANES, v.size() - n);
          for (int l = 0; l < LANES; ++l) perm.push_back(l < cnt ? v[n + l] : -1);
          ctype.push_back(t);
          nvalid.push_back(cnt);
        }
      }
      if (!pass) nclocal = (int) ctype.size();
    }
    nclus = (int) ctype.size();
  }

  // bounding boxes; hmax: the largest half extent, [clo, chi]: the range of the centres
  void ClusterList::make_boxes(const double *const *x, double &hmax, double *clo, double *chi)
  {
    box.assign((std::size_t) 6 * nclus, 0.0);
    hmax = 0.0;
    for (int a = 0; a < 3; ++a) clo[a] = chi[a] = 0.0;
    for (int c = 0; c < nclus; ++c) {
      double *bx = &box[(std::size_t) 6 * c];
      for (int a = 0; a < 3; ++a) bx[a] = bx[3 + a] = x[perm[(std::size_t) c * LANES]][a];
      for (int l = 1; l < nvalid[c]; ++l)
        for (int a = 0; a < 3; ++a) {
          const double v = x[perm[(std::size_t) c * LANES + l]][a];
          bx[a] = std::min(bx[a], v), bx[3 + a] = std::max(bx[3 + a], v);
        }
      for (int a = 0; a < 3; ++a) {
        hmax = std::max(hmax, 0.5 * (bx[3 + a] - bx[a]));
        const double cen = 0.5 * (bx[a] + bx[3 + a]);
        if (c == 0 || cen < clo[a]) clo[a] = cen;
        if (c == 0 || cen > chi[a]) chi[a] = cen;
      }
    }
  }

  // cluster pairs: A owned; B == A, owned B > A, or ghost B; boxes within cut + skin.
  // A's j clusters appended to (jcv, rv), in memory order (for the cache)
  void ClusterList::list_of(int A, const CellGrid &g, int *const *interact,
                            const double *const *cut, double skin, int newton,
                            std::vector<int> &jcv, std::vector<unsigned char> &rv) const
  {
    const double *ba = &box[(std::size_t) 6 * A];
    const int ta = ctype[A];
    const int ca[3] = {g.cell_of(ba, 0), g.cell_of(ba, 1), g.cell_of(ba, 2)};
    const std::size_t start = jcv.size();
    for (int kz = std::max(0, ca[2] - 1); kz <= std::min(g.nc[2] - 1, ca[2] + 1); ++kz)
      for (int ky = std::max(0, ca[1] - 1); ky <= std::min(g.nc[1] - 1, ca[1] + 1); ++ky)
        for (int kx = std::max(0, ca[0] - 1); kx <= std::min(g.nc[0] - 1, ca[0] + 1); ++kx) {
          const int cell = (kz * g.nc[1] + ky) * g.nc[0] + kx;
          for (int m = g.cstart[cell]; m < g.cstart[cell + 1]; ++m) {
            const int B = g.cmem[m];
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
              // decided for the list's lifetime: until the next rebuild atoms move less
              // than skin/2 each, so an x order is settled here only if the boxes are
              // more than skin apart (else a pair whose x order flipped between rebuilds
              // would be skipped by both ranks)
              if (bb[3] < ba[0] - skin) continue;    // every j below every i in x
              rule = !(bb[0] > ba[3] + skin);        // not every j above every i
            }
            jcv.push_back(B);
            rv.push_back(rule);
          }
        }
    std::vector<std::pair<int, unsigned char>> e(jcv.size() - start);
    for (std::size_t n = 0; n < e.size(); ++n) e[n] = {jcv[start + n], rv[start + n]};
    std::sort(e.begin(), e.end());
    for (std::size_t n = 0; n < e.size(); ++n)
      jcv[start + n] = e[n].first, rv[start + n] = e[n].second;
  }

  // the lists of all owned clusters, over nthreads chunks of A (the serial part of a
  // re-neighbouring otherwise), concatenated in order: the same list for any count
  void ClusterList::make_pairs(const CellGrid &g, int *const *interact,
                               const double *const *cut, double skin, int newton, int nthreads)
  {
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
        list_of(A, g, interact, cut, skin, newton, tjc[t], trule[t]);
        count[A] = (int) (tjc[t].size() - before);
      }
    }
    first.assign(nclocal + 1, 0);
    for (int A = 0; A < nclocal; ++A) first[A + 1] = first[A] + count[A];
    if (nt == 1) {    // (no copy: the list is 50 MB with the paper's system)
      jc.swap(tjc[0]);
      jrule.swap(trule[0]);
      return;
    }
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

  void ClusterList::build(const double *const *x, const int *type, int nlocal, int nall,
                          const int *typeflag, int *const *interact, const double *const *cut,
                          double skin, int newton, int nthreads)
  {
    int ntypes = 0;
    for (int i = 0; i < nall; ++i) ntypes = std::max(ntypes, type[i]);
    make_clusters(x, type, nlocal, nall, typeflag, ntypes);
    double hmax, clo[3], chi[3];
    make_boxes(x, hmax, clo, chi);
    // grid cells no smaller than the largest reach of two clusters' centres
    double cutmax = 0.0;
    for (int i = 1; i <= ntypes; ++i)
      for (int j = 1; j <= ntypes; ++j)
        if (typeflag[i] && typeflag[j] && interact[i][j]) cutmax = std::max(cutmax, cut[i][j]);
    const CellGrid g = make_grid(box, nclus, clo, chi, cutmax + skin + 2.0 * hmax + 1e-12);
    make_pairs(g, interact, cut, skin, newton, nthreads);
  }

  double ClusterList::lane_fill() const
  {
    double n = 0.0;
    for (int v : nvalid) n += v;
    return nclus ? n / ((double) nclus * LANES) : 1.0;
  }

  Setup loop_setup(const LoopModel &model, const ClusterList &cl, const double *cdata,
                   const float *cdataf, double **cutsq)
  {
    Setup s;
    static_cast<LoopModel &>(s) = model;
    s.cdata = cdata;
    s.cdataf = cdataf;
    s.ctype = cl.ctype.data();
    s.nvalid = cl.nvalid.data();
    s.first = cl.first.data();
    s.jc = cl.jc.data();
    s.jrule = cl.jrule.data();
    s.cbox = cl.box.data();
    s.cutsq = cutsq;
    s.nclocal = cl.nclocal;
    return s;
  }

}    // namespace pairloop
}    // namespace asphtribo
