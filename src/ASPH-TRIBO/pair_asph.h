/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: pair style asph, the adaptive SPH solid of doc/model.md sections 2-6.

   One pass over a half neighbour list gives the forces (eq. 2), drho/dt
   (eq. 1), du/dt (eq. 3) and the velocity gradient L (eq. 5, 15); after L is
   reverse-communicated, the owned atoms get dS/dt (eq. 14, Jaumann). fix asph
   integrates them and computes dG/dt (eq. 4-6) from L.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(asph,PairASPH);
// clang-format on
#else

#ifndef LMP_PAIR_ASPH_H
#define LMP_PAIR_ASPH_H

#include "asph_params.h"
#include "pair.h"

#include <string>

namespace asphtribo {
namespace pairloop {
  class ClusterList;
  struct Counts;
  struct Setup;
}
}    // namespace asphtribo

namespace LAMMPS_NS {

class PairASPH : public Pair {
 public:
  using Params = asphtribo::params::Params;    // the keywords, see asph_pair_math.h

  PairASPH(class LAMMPS *);
  ~PairASPH() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  void *extract(const char *, int &) override;
  double memory_usage() override;

  // For fix asph: per-atom values of the owned atoms of this instance's types, valid
  // from compute() to the next one: the velocity gradient (the input of dG/dt,
  // eq. 4-6, which fix asph computes) and dS/dt
  double **velgrad() const { return L; }    // 9, row-major L^ab = dv^a/dx^b
  double **dSdt() const { return dS; }      // 6, Voigt
  const Params &params() const { return par; }
  // viscous heating rate of the pairs this rank computed in the last compute(),
  // sum of m (du/dt) from the Pi term (sum over the ranks: the whole pair style's)
  double visc_power() const { return visc_power_local; }
  // 1 if atom type t appears in a pair_coeff of this instance
  int has_type(int t) const { return typeflag ? typeflag[t] : 0; }

 protected:
  Params par;
  double **cut;
  int *typeflag;

  int nmax;
  double **L, **dS;          // per-atom L (owned + ghost) and dS/dt (owned)
  double *detG, *csound;     // per-atom tables of the current step
  double **sr;               // sigma/rho^2, Voigt
  int diagnose;              // report on the first compute() after init
  double npairs_cut, npairs_kernel;
  double visc_power_local;
  // the cluster-pair list and its per-step records (pair_asph_cluster.h), rebuilt
  // when LAMMPS re-neighbours; pair asph requests no LAMMPS neighbour list
  asphtribo::pairloop::ClusterList *clist;
  bigint clist_ncalls;
  int clist_nlocal, clist_nall;
  double *cdata;              // cluster blocks, NF x W doubles each
  size_t cdata_size;
  float *cdataf;              // the same in float, for precision mixed
  size_t cdataf_size;
  double *tbuf;               // per-thread accumulators, nthreads x tbuf_stride
  size_t tbuf_stride;
  int tbuf_threads;
  // how the pair loop runs (pair_style keywords isa and threads; not in restart files)
  int loop;                   // vector loop id (pair_asph_cluster.h)
  std::string isa;            // the keyword's value: auto, avx512, avx2, baseline
  int threads_keyword;        // threads N, or 0: LAMMPS' count per MPI rank
  int nthreads;               // OpenMP threads of the pair loop, set in init_style
  int warned_threads;         // the OMP_NUM_THREADS warning once per pair style
  // the kernel's reach against the cutoff in a run (keyword reach: warn or error)
  int reach_error;            // 1: a kernel grown past a cutoff is an error
  int reach_warned;           // the run-time message once per run
  double *reach_start;        // per type: the largest reach at the run's start

  void allocate();
  void grow_peratom();
  // the steps of compute(), in their order
  bool clusters_outdated() const;
  void fill_tables();
  void pack_atoms(double norm);
  void run_loop(const asphtribo::pairloop::Setup &ks, int need_virial, double *vpart);
  void loop_clusters(const asphtribo::pairloop::Setup &ks, int need_virial, double *acc,
                     asphtribo::pairloop::Counts &cnt);
  void reduce_threads(int need_virial, double *vsum6);
  void tally_virial(const double *vpart);
  void stress_rates();
  void grow_thread_buffers(int nth, size_t stride);
  void build_clusters();
  void check_atoms(double *semi_axis);
  void report(const double *semi_axis);
  void check_reach();
  void read_material(const std::string &file, int *seen);
  void set_param(const std::string &key, const char *value);
  void set_option(const std::string &key, const char *value);
  void pick_threads();
};

}    // namespace LAMMPS_NS

#endif
#endif
