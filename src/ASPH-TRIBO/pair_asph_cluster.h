/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: the cluster-pair list of pair_style asph (pair_asph_loop.h).

   Built whenever LAMMPS re-neighbours (atoms are re-ordered and the ghosts
   rebuilt then), from the atoms' positions alone; pair_style asph requests no
   LAMMPS neighbour list. The atoms of each type, owned and ghost separately, are
   cut into compact clusters of LANES atoms by recursive bisection along the longest
   extent (the last cluster of each set padded). A pair of clusters is listed when their bounding boxes are
   closer than the type pair's cutoff + the neighbour skin, so every atom pair
   within the cutoff stays covered until the next re-neighbouring, as with a
   LAMMPS list (atoms move less than skin/2 in between). Each pair of clusters
   once: for owned A the list holds A itself, owned B > A and ghost B; with
   newton on, a ghost B wholly below A in x is left out (the other rank computes
   those pairs) and one whose x range overlaps A's is marked for the per-lane
   rule. Like LAMMPS' own rule this assumes the image of a ghost has exactly the
   opposite separation on the other rank (orthogonal or triclinic boxes alike).
------------------------------------------------------------------------- */

#ifndef ASPHTRIBO_PAIR_ASPH_CLUSTER_H
#define ASPHTRIBO_PAIR_ASPH_CLUSTER_H

#include "pair_asph_loop.h"

#include <algorithm>
#include <string>
#include <vector>

namespace asphtribo {
namespace pairloop {

  struct CellGrid;    // the grid search's cells (pair_asph_cluster.cpp)

  class ClusterList {
   public:
    // x, type: LAMMPS' arrays (nall atoms, the first nlocal owned); typeflag[t]:
    // type t takes part; interact[ti][tj], cut[ti][tj]: the type pairs of the style;
    // newton: newton_pair (on: each owned-ghost pair on one rank only, by the rule
    // of pair_asph_loop.h); nthreads: OpenMP threads for the cluster-pair search (the
    // list is the same for any count)
    void build(const double *const *x, const int *type, int nlocal, int nall,
               const int *typeflag, int *const *interact, const double *const *cut, double skin,
               int newton, int nthreads = 1);

    int nclocal = 0, nclus = 0;     // owned clusters [0, nclocal), then ghost ones
    std::vector<int> perm;          // nclus x LANES: atom index of each lane, -1 = padding
    std::vector<int> ctype, nvalid; // per cluster
    std::vector<double> box;        // per cluster: bounding box lo xyz, hi xyz (pair
                                    // asph refreshes it every step)
    std::vector<int> first, jc;     // CSR over owned clusters: their j clusters
    std::vector<unsigned char> jrule;    // per jc entry: the ghost rule per lane
    double lane_fill() const;       // real atoms / lanes

   private:
    void make_clusters(const double *const *x, const int *type, int nlocal, int nall,
                       const int *typeflag, int ntypes);
    void make_boxes(const double *const *x, double &hmax, double *clo, double *chi);
    void list_of(int A, const CellGrid &g, int *const *interact, const double *const *cut,
                 double skin, int newton, std::vector<int> &jcv,
                 std::vector<unsigned char> &rv) const;
    void make_pairs(const CellGrid &g, int *const *interact, const double *const *cut,
                    double skin, int newton, int nthreads);
  };

  // the pair loop's set-up: the model's parameters (loop_model), this list, its blocks
  // (cdataf: the float ones of precision mixed, or null) and cutsq[ti][tj]
  Setup loop_setup(const LoopModel &model, const ClusterList &cl, const double *cdata,
                   const float *cdataf, double **cutsq);

  // cluster c's block (at blk) and this step's bounding box: atom(blk, l, i) packs atom i
  // into lane l (pack_atom) and returns its position; padding lanes get pack_pad. (Shared
  // by pair asph, the loop's unit test and its benchmark.)
  template <typename PackAtom>
  inline void pack_cluster(ClusterList &cl, int c, double *blk, PackAtom atom)
  {
    double *bx = &cl.box[(std::size_t) 6 * c];
    for (int l = 0; l < LANES; ++l) {
      const int i = cl.perm[(std::size_t) c * LANES + l];
      if (i < 0) {
        pack_pad(blk, l);
        continue;
      }
      const double *xi = atom(blk, l, i);    // (lane 0 holds a real atom)
      for (int a = 0; a < 3; ++a) {
        bx[a] = l ? std::min(bx[a], xi[a]) : xi[a];
        bx[3 + a] = l ? std::max(bx[3 + a], xi[a]) : xi[a];
      }
    }
  }

}    // namespace pairloop
}    // namespace asphtribo

#endif
