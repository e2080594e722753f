/* ----------------------------------------------------------------------
   ASPH-TRIBO: pair style asph; see pair_asph.h and doc/pair_asph.md.
   Equation numbers are the paper's, errata those of doc/model.md.
------------------------------------------------------------------------- */

#include "pair_asph.h"

#include "asph_args.h"
#include "asph_atom_math.h"
#include "asph_compat.h"
#include "asph_files.h"
#include "asph_layout.h"
#include "asph_math.h"
#include "asph_pair_eval.h"
#include "asph_pair_math.h"
#include "pair_asph_cluster.h"
#include "pair_asph_dispatch.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_asph.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "pair_hybrid.h"
#include "potential_file_reader.h"
#include "tokenizer.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <vector>

#if defined(_OPENMP)
#include <omp.h>
#endif

using namespace LAMMPS_NS;
namespace am = asphtribo::math;
namespace pm = asphtribo::pairmath;
namespace pe = asphtribo::paireval;
namespace pp = asphtribo::params;
namespace pk = asphtribo::pairloop;
using am::Mat3;
using am::Vec3;

/* ---------------------------------------------------------------------- */

PairASPH::PairASPH(LAMMPS *lmp) : Pair(lmp)
{
  single_enable = 0;
  restartinfo = 1;
  comm_reverse = 9;    // L
  par = pp::DEFAULTS;
  cut = nullptr;
  typeflag = nullptr;
  nmax = 0;
  L = dS = sr = nullptr;
  detG = csound = nullptr;
  diagnose = 0;
  npairs_cut = npairs_kernel = 0.0;
  visc_power_local = 0.0;
  clist = new pk::ClusterList;
  clist_ncalls = -1;
  clist_nlocal = clist_nall = -1;
  cdata = tbuf = nullptr;
  cdataf = nullptr;
  cdata_size = tbuf_stride = cdataf_size = 0;
  tbuf_threads = 0;
  isa = "auto";
  loop = pk::find_cluster_loop(isa);
  threads_keyword = 0;
  nthreads = 1;
  warned_threads = 0;
  reach_error = 0;
  reach_warned = 0;
  reach_start = nullptr;
}

PairASPH::~PairASPH()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(cut);
    memory->destroy(typeflag);
  }
  memory->destroy(L);
  memory->destroy(dS);
  memory->destroy(sr);
  memory->destroy(detG);
  memory->destroy(csound);
  memory->destroy(reach_start);
  memory->sfree(cdata);
  memory->sfree(cdataf);
  memory->sfree(tbuf);
  delete clist;
}

/* ---------------------------------------------------------------------- */

void PairASPH::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(cut, n + 1, n + 1, "pair:cut");
  memory->create(typeflag, n + 1, "pair:typeflag");
  for (int i = 0; i <= n; i++) {
    typeflag[i] = 0;
    for (int j = 0; j <= n; j++) setflag[i][j] = 0, cut[i][j] = 0.0;
  }
}

void PairASPH::grow_peratom()
{
  nmax = atom->nmax;
  memory->grow(L, nmax, 9, "pair:asph:L");
  memory->grow(dS, nmax, 6, "pair:asph:dS");
  memory->grow(sr, nmax, 6, "pair:asph:sr");
  memory->grow(detG, nmax, "pair:asph:detG");
  memory->grow(csound, nmax, "pair:asph:c");
}

// per-thread accumulators (cluster layout): grown with the clusters or the thread count
void PairASPH::grow_thread_buffers(int nth, size_t stride)
{
  if (tbuf && tbuf_threads >= nth && tbuf_stride >= stride) return;
  memory->sfree(tbuf);
  // room to grow, rounded up to whole 64-byte lines: each thread's buffer then starts on
  // a line, as the first does (smalloc aligns to LAMMPS_MEMALIGN), so that no vector sum
  // of a cluster straddles two lines
  tbuf_stride = (stride + stride / 8 + 7) / 8 * 8;
  tbuf_threads = std::max(nth, tbuf_threads);
  tbuf = (double *) memory->smalloc((bigint) tbuf_threads * tbuf_stride * sizeof(double),
                                    "pair:asph:tbuf");
}

// the cluster-pair list from the current atoms (after LAMMPS re-neighboured), over the
// type pairs this instance computes: those of its pair_coeff, less the ones that
// neigh_modify exclude type removes and, under pair_style hybrid, the ones that a later
// pair_coeff gave to other sub-styles only (or to none). Clusters hold one type each, so
// a type pair left out here has no cluster pair, as LAMMPS' lists have no such pair.
void PairASPH::build_clusters()
{
  const int n = atom->ntypes;
  std::vector<int> flat((size_t) (n + 1) * (n + 1), 0);
  std::vector<int *> rows(n + 1);
  for (int i = 0; i <= n; ++i) rows[i] = flat.data() + (size_t) i * (n + 1);
  auto *hybrid = force->pair == this ? nullptr : dynamic_cast<PairHybrid *>(force->pair);
  char keyword[] = "asph";    // check_ijtype takes char * (2021) or const char * (2022+)
  for (int i = 1; i <= n; ++i)
    for (int j = i; j <= n; ++j)
      rows[i][j] = rows[j][i] = setflag[i][j] && (!hybrid || hybrid->check_ijtype(i, j, keyword));
  for (int k = 0; k < neighbor->nex_type; ++k) {
    const int a = neighbor->ex1_type[k], b = neighbor->ex2_type[k];
    if (a >= 1 && a <= n && b >= 1 && b <= n) rows[a][b] = rows[b][a] = 0;
  }
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  clist->build(atom->x, atom->type, nlocal, nall, typeflag, rows.data(), cut, neighbor->skin,
               force->newton_pair, nthreads);
  clist_ncalls = neighbor->ncalls;
  clist_nlocal = nlocal;
  clist_nall = nall;
  const size_t need = (size_t) clist->nclus * pk::NF * pk::LANES;
  if (need > cdata_size) {
    memory->sfree(cdata);
    cdata_size = need + need / 8;
    cdata = (double *) memory->smalloc((bigint) cdata_size * sizeof(double), "pair:asph:cdata");
  }
}

/* ----------------------------------------------------------------------
   the rates of one step: one pass over the cluster pairs gives f (eq. 2),
   drho/dt (eq. 1), du/dt (eq. 3) and L (eq. 5); the owned atoms then get dS/dt
   (eq. 14) from their complete L. fix asph turns L into dG/dt (eq. 4-6).
------------------------------------------------------------------------- */

void PairASPH::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  if (atom->nmax > nmax) grow_peratom();

  std::vector<double> semi_axis;
  if (diagnose) {
    semi_axis.assign(atom->ntypes + 1, 0.0);
    check_atoms(semi_axis.data());
  }
  if (clusters_outdated()) {
    if (!diagnose) check_reach();    // (the first compute of a run: check_atoms, report)
    build_clusters();
  }

  const am::KernelParams kp = am::kernel_params(par.alpha_W, par.eta_cut);
  fill_tables();
  pack_atoms(kp.norm);
  const pk::Setup ks =
      pk::loop_setup(pk::loop_model(kp.alpha_W, kp.eta_cut, par.alpha_Pi, par.beta_Pi, par.eps),
                     *clist, cdata, cdataf, cutsq);

  // the virial per pair is needed only without fdotr or per atom (pair asph keeps
  // centroidstressflag = CENTROID_SAME, so the centroid virial is the per-atom one): the
  // vector loop then also sums r (x) f into each atom, half per side, as ev_tally_xyz
  const int need_virial = vflag_atom || (vflag_global && !vflag_fdotr);
  grow_thread_buffers(nthreads, (size_t) clist->nclus * pk::NACC * pk::LANES);
  std::vector<double> vpart(need_virial ? 6 * nthreads : 0, 0.0);
  run_loop(ks, need_virial, vpart.data());
  if (need_virial && vflag_global && !vflag_fdotr) tally_virial(vpart.data());

  if (force->newton_pair) asphtribo::compat::reverse_comm_pair(comm, this);
  stress_rates();
  if (vflag_fdotr) virial_fdotr_compute();

  if (diagnose) {
    report(semi_axis.data());
    diagnose = 0;
  }
}

// the cluster-pair list is rebuilt when LAMMPS re-neighboured or the atom counts changed
bool PairASPH::clusters_outdated() const
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  return neighbor->ncalls != clist_ncalls || nlocal != clist_nlocal || nall != clist_nall;
}

// per-atom tables, ghosts included: det G, c (eq. 12 text), sigma/rho^2 (eq. 13); L = 0
void PairASPH::fill_tables()
{
  const int nall = atom->nlocal + atom->nghost;
  double **gmat = atom->smd_data_9, **smat = atom->smd_stress;
  const double *rho = atom->rho, *u = atom->esph;
  const int *type = atom->type;
#if defined(_OPENMP)
#pragma omp parallel for schedule(static) num_threads(nthreads)
#endif
  for (int i = 0; i < nall; ++i) {
    for (int k = 0; k < 9; ++k) L[i][k] = 0.0;
    if (!typeflag[type[i]]) {
      detG[i] = csound[i] = 0.0;
      for (int k = 0; k < 6; ++k) sr[i][k] = 0.0;
      continue;
    }
    detG[i] = am::load_mat9(gmat[i]).determinant();
    const double p = am::eos_pressure(par.h_cr, rho[i], u[i]);
    csound[i] = am::eos_sound_speed(par.h_cr, rho[i], p);
    pm::stress_over_rho2_sym6(p, smat[i], rho[i], sr[i]);
  }
}

// the cluster blocks of the pair loop (pair_asph_loop.h), in float too for precision
// mixed; norm is the kernel's normalisation, W = norm det G exp(...)
void PairASPH::pack_atoms(double norm)
{
  double **x = atom->x, **vest = atom->vest, **gmat = atom->smd_data_9;
  const double *rho = atom->rho, *mass = atom->mass;
  const int *type = atom->type;
  const int mixed = par.precision == pp::PRECISION_MIXED;
  const int nclus = clist->nclus;
  const size_t nblk = (size_t) nclus * pk::NF * pk::LANES;
  if (mixed && nblk > cdataf_size) {
    memory->sfree(cdataf);
    cdataf_size = nblk + nblk / 8;
    cdataf = (float *) memory->smalloc((bigint) cdataf_size * sizeof(float), "pair:asph:cdataf");
  }
#if defined(_OPENMP)
#pragma omp parallel for schedule(static) num_threads(nthreads)
#endif
  for (int c = 0; c < nclus; ++c) {
    double *blk = cdata + (size_t) c * pk::NF * pk::LANES;
    pk::pack_cluster(*clist, c, blk, [&](double *b, int l, int i) {
      pk::pack_atom(b, l, x[i],
                    pe::prepare_side(gmat[i], detG[i], norm, sr[i], csound[i], rho[i],
                                     mass[type[i]], vest[i]));
      return x[i];
    });
    if (mixed) pk::to_float_block(blk, cdataf + (size_t) c * pk::NF * pk::LANES);
  }
}

// the pair loop on every thread, each into its own accumulators, then their sum into
// the atoms; the pair counts and the viscous heating of this rank's pairs
void PairASPH::run_loop(const pk::Setup &ks, int need_virial, double *vpart)
{
  double ncut = 0.0, nkernel = 0.0, qvisc = 0.0;
#if defined(_OPENMP)
#pragma omp parallel num_threads(nthreads) reduction(+ : ncut, nkernel, qvisc)
#endif
  {
#if defined(_OPENMP)
    const int tid = omp_get_thread_num();
#else
    const int tid = 0;
#endif
    pk::Counts cnt = {0.0, 0.0, 0.0};
    loop_clusters(ks, need_virial, tbuf + (size_t) tid * tbuf_stride, cnt);
    ncut += cnt.cut;
    nkernel += cnt.kernel;
    qvisc += cnt.visc;
#if defined(_OPENMP)
#pragma omp barrier
#endif
    reduce_threads(need_virial, vpart + (need_virial ? 6 * tid : 0));
  }
  visc_power_local = qvisc;
  npairs_cut = ncut;
  npairs_kernel = nkernel;
}

// this thread's share of the owned clusters (inside run_loop's parallel region), in
// chunks dealt out round-robin: a fixed assignment, so a run with the same thread
// count repeats bit for bit (results differ from another thread count at round-off,
// like another rank count)
void PairASPH::loop_clusters(const pk::Setup &ks, int need_virial, double *acc, pk::Counts &cnt)
{
  const pk::ClusterList &cl = *clist;
  const int nacc = need_virial ? pk::NACC : pk::AV;
  // only the accumulators this loop writes need zeros
  for (int c = 0; c < cl.nclus; ++c)
    std::fill(acc + pk::acc_at(c, 0, 0), acc + pk::acc_at(c, nacc, 0), 0.0);
  pk::LoopVariant variant;
  variant.isa = loop;
  variant.newton = force->newton_pair;
  variant.paper = par.visc == pp::VISC_PAPER;
  variant.virial = need_virial;
  variant.mixed = par.precision == pp::PRECISION_MIXED;
  const int chunk = 4;
  const int nchunk = (cl.nclocal + chunk - 1) / chunk;
#if defined(_OPENMP)
#pragma omp for schedule(static, 1) nowait
#endif
  for (int c = 0; c < nchunk; ++c) {
    const int lo = c * chunk, hi = std::min(cl.nclocal, lo + chunk);
    pk::Counts one = {0.0, 0.0, 0.0};
    pk::run_cluster_loop(variant, ks, lo, hi, acc, one);
    cnt.cut += one.cut;
    cnt.kernel += one.kernel;
    cnt.visc += one.visc;
  }
}

// the threads' accumulators summed into the atoms in thread order (deterministic),
// each thread over its share of the clusters (inside run_loop's parallel region); the
// thread's share of the global virial into vsum6 (a local first: a shared array would
// put the threads' partial sums on one cache line)
void PairASPH::reduce_threads(int need_virial, double *vsum6)
{
  const pk::ClusterList &cl = *clist;
  double **f = atom->f;
  double *drho = atom->drho, *du = atom->desph;
  const int nth = nthreads;
  double vsum[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
#if defined(_OPENMP)
#pragma omp for schedule(static)
#endif
  for (int c = 0; c < cl.nclus; ++c) {
    for (int l = 0; l < cl.nvalid[c]; ++l) {
      const int i = cl.perm[(size_t) c * pk::LANES + l];
      for (int t = 0; t < nth; ++t) {
        const double *b = tbuf + (size_t) t * tbuf_stride;
        for (int a = 0; a < 3; ++a) f[i][a] += b[pk::acc_at(c, pk::AF + a, l)];
        drho[i] += b[pk::acc_at(c, pk::ADRHO, l)];
        du[i] += b[pk::acc_at(c, pk::ADU, l)];
        for (int k = 0; k < 9; ++k) L[i][k] += b[pk::acc_at(c, pk::AL + k, l)];
        if (!need_virial) continue;
        for (int k = 0; k < 6; ++k) {
          const double v = b[pk::acc_at(c, pk::AV + k, l)];
          if (vflag_atom) vatom[i][k] += v;
          vsum[k] += v;
        }
      }
    }
  }
  if (need_virial)
    for (int k = 0; k < 6; ++k) vsum6[k] = vsum[k];
}

// the global virial without fdotr: every pair's share, owned and ghost atoms alike
// (ev_tally_xyz's newton rule is in the j-side weight of the loop), in thread order
void PairASPH::tally_virial(const double *vpart)
{
  for (int t = 0; t < nthreads; ++t)
    for (int k = 0; k < 6; ++k) virial[k] += vpart[6 * t + k];
}

// owned atoms: dS/dt (eq. 14, Jaumann rate) from the complete L
void PairASPH::stress_rates()
{
  double **smat = atom->smd_stress;
  const int *type = atom->type;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!typeflag[type[i]]) {
      for (int k = 0; k < 6; ++k) dS[i][k] = 0.0;
      continue;
    }
    asphtribo::atommath::jaumann_dSdt(smat[i], L[i], par.shear, dS[i]);
  }
}

/* ----------------------------------------------------------------------
   setup checks of the owned atoms; semi_axis[t] = largest kernel semi-axis
   eta_cut / lambda_min(G) of type t over all ranks
------------------------------------------------------------------------- */

void PairASPH::check_atoms(double *semi_axis)
{
  const int ntypes = atom->ntypes;
  std::vector<double> local(ntypes + 1, 0.0);
  for (int i = 0; i < atom->nlocal; ++i) {
    const int t = atom->type[i];
    if (!typeflag[t]) continue;
    const double *g = atom->smd_data_9[i];
    const double rho = atom->rho[i];
    if (!(rho > 0.0) || !std::isfinite(rho))
      error->one(FLERR, "pair_style asph: atom {} has rho = {} (must be > 0)", atom->tag[i], rho);
    if (asphtribo::layout::is_unset_G(g))
      error->one(FLERR,
                 "pair_style asph: atom {} has no kernel tensor G (all zero); set it with "
                 "asph_shape or the Python module, or read it from a data file with the two fix "
                 "property/atom of doc/atom_style_asph.md",
                 atom->tag[i]);
    const char *why = asphtribo::layout::check_G(g);
    if (why)
      error->one(FLERR, "pair_style asph: atom {} has G = ({}), which {}", atom->tag[i],
                 asphtribo::layout::format_G(g), why);
    local[t] = std::fmax(local[t], am::cutoff_semi_axis(am::load_mat9(g), par.eta_cut));
  }
  MPI_Allreduce(local.data(), semi_axis, ntypes + 1, MPI_DOUBLE, MPI_MAX, world);
}

void PairASPH::report(const double *semi_axis)
{
  // lanes evaluated: each i atom of an owned cluster against W lanes of each listed
  // j cluster (pair_asph_loop.h); a pair within the cutoff is counted twice in
  // npairs_cut (i-j and j-i), once per evaluation
  double lanes = 0.0;
  for (int A = 0; A < clist->nclocal; ++A)
    lanes += (double) clist->nvalid[A] * pk::LANES * (clist->first[A + 1] - clist->first[A]);
  double counts[5] = {npairs_cut, npairs_kernel, 0.0, lanes, (double) clist->jc.size()}, all[5];
  for (int i = 0; i < atom->nlocal; ++i)
    if (typeflag[atom->type[i]]) counts[2] += 1.0;
  MPI_Allreduce(counts, all, 5, MPI_DOUBLE, MPI_SUM, world);
  const int ntypes = atom->ntypes;
  memory->destroy(reach_start);
  memory->create(reach_start, ntypes + 1, "pair:asph:reach_start");
  for (int t = 0; t <= ntypes; ++t) reach_start[t] = semi_axis[t];
  if (comm->me != 0) return;

  double smax = 0.0;
  for (int t = 1; t <= ntypes; ++t) smax = std::fmax(smax, semi_axis[t]);
  const double n = all[2] > 0.0 ? all[2] : 1.0;
  utils::logmesg(lmp,
                 "pair_style asph: largest kernel semi-axis eta_cut/lambda_min(G) = {:.6g} "
                 "(eta_cut = {:.6g}); mean neighbours per atom: {:.1f} within the pair cutoff, "
                 "{:.1f} inside a kernel ellipsoid\n",
                 smax, par.eta_cut, all[0] / n, all[1] / n);
  utils::logmesg(lmp,
                 "pair_style asph: {:.0f} cluster pairs of {} atoms, {:.1f}% of the lanes "
                 "evaluated hold a pair within the cutoff\n",
                 all[4], pk::LANES, all[3] > 0.0 ? 100.0 * 0.5 * all[0] / all[3] : 0.0);
  for (int i = 1; i <= ntypes; ++i)
    for (int j = i; j <= ntypes; ++j) {
      if (!setflag[i][j]) continue;
      const double need = std::fmax(semi_axis[i], semi_axis[j]);
      if (cut[i][j] < need)
        error->warning(FLERR,
                       "pair_style asph: pair_coeff {} {} cutoff {} is smaller than the largest "
                       "kernel semi-axis {:.6g}: the kernel ellipsoid is truncated",
                       i, j, cut[i][j], need);
    }
}

/* ----------------------------------------------------------------------
   at every re-neighbouring in a run: the largest kernel reach eta_cut /
   lambda_min(G) of each type against the cutoff of each of its type pairs. The
   first time in a run that a reach is past a cutoff and past the largest reach
   of the run's start (which report() has warned of), a warning (or with
   reach error an error) names the step, the atom, the reach and the cutoff.
------------------------------------------------------------------------- */

void PairASPH::check_reach()
{
  if (reach_warned || !reach_start) return;
  const int ntypes = atom->ntypes;
  // lim[t]: the reach an atom of type t may have, the shortest over its type pairs of
  // max(cutoff, largest reach of the run's start); a fast test per atom (no eigen
  // solve), the reaches themselves only when an atom is past its limit
  std::vector<double> lim(ntypes + 1, INFINITY);
  for (int i = 1; i <= ntypes; ++i)
    for (int j = 1; j <= ntypes; ++j) {
      if (!typeflag[i] || !typeflag[j] || !setflag[std::min(i, j)][std::max(i, j)]) continue;
      const double start = std::fmax(reach_start[i], reach_start[j]);
      lim[i] = std::fmin(lim[i], std::fmax(cut[std::min(i, j)][std::max(i, j)], start));
    }
  const int *type = atom->type;
  double **gmat = atom->smd_data_9;
  int past = 0, any = 0;
  for (int i = 0; i < atom->nlocal && !past; ++i) {
    const int t = type[i];
    if (typeflag[t] && std::isfinite(lim[t]) &&
        !pm::min_eigenvalue_above(gmat[i], par.eta_cut / lim[t]))
      past = 1;
  }
  MPI_Allreduce(&past, &any, 1, MPI_INT, MPI_MAX, world);
  if (!any) return;

  std::vector<double> local(ntypes + 1, 0.0), all(ntypes + 1, 0.0);
  for (int i = 0; i < atom->nlocal; ++i) {
    const int t = type[i];
    if (!typeflag[t]) continue;
    local[t] = std::fmax(local[t], am::cutoff_semi_axis(am::load_mat9(gmat[i]), par.eta_cut));
  }
  MPI_Allreduce(local.data(), all.data(), ntypes + 1, MPI_DOUBLE, MPI_MAX, world);

  int ti = 0, tj = 0;
  double reach = 0.0;
  for (int i = 1; i <= ntypes && !ti; ++i)
    for (int j = i; j <= ntypes; ++j) {
      if (!setflag[i][j] || !typeflag[i] || !typeflag[j]) continue;
      const double need = std::fmax(all[i], all[j]);
      const double start = std::fmax(reach_start[i], reach_start[j]);
      if (need > cut[i][j] && need > start) {
        ti = i;
        tj = j;
        reach = need;
        break;
      }
    }
  if (!ti) return;
  reach_warned = 1;

  // the atom: the rank with the largest reach of that type tells its ID
  const int t = all[ti] >= all[tj] ? ti : tj;
  struct {
    double value;
    int rank;
  } mine = {local[t], comm->me}, best;
  MPI_Allreduce(&mine, &best, 1, MPI_DOUBLE_INT, MPI_MAXLOC, world);
  double id = 0.0;
  for (int i = 0; i < atom->nlocal; ++i)
    if (type[i] == t &&
        am::cutoff_semi_axis(am::load_mat9(gmat[i]), par.eta_cut) == local[t]) {
      id = (double) atom->tag[i];
      break;
    }
  MPI_Bcast(&id, 1, MPI_DOUBLE, best.rank, world);

  const std::string msg = fmt::format(
      "pair_style asph: at step {} the kernel of atom {} (type {}) reaches "
      "eta_cut/lambda_min(G) = {:.6g}, past the pair_coeff {} {} cutoff {} (largest reach at "
      "the start of the run: {:.6g}): the kernel ellipsoid is truncated from here on; raise "
      "the cutoff",
      update->ntimestep, (tagint) id, t, reach, ti, tj, cut[ti][tj],
      std::fmax(reach_start[ti], reach_start[tj]));
  if (reach_error) error->all(FLERR, "{} (reach error)", msg);
  if (comm->me == 0) error->warning(FLERR, "{} (once per run; reach error stops)", msg);
}

/* ----------------------------------------------------------------------
   pair_style asph keyword value ... ; the material file first, so that
   keywords on the line override its entries
------------------------------------------------------------------------- */

void PairASPH::settings(int narg, char **arg)
{
  par = pp::DEFAULTS;
  isa = "auto";
  loop = pk::find_cluster_loop(isa);
  threads_keyword = 0;
  reach_error = 0;
  // settings that environment variables made in earlier versions: keywords now
  if (comm->me == 0) {
    const char *const moved[][2] = {{"ASPHTRIBO_PRECISION", "precision"}, {"ASPHTRIBO_ISA", "isa"}};
    for (const auto &m : moved)
      if (getenv(m[0]))
        error->warning(FLERR, "pair_style asph: the environment variable {} is not read (it is "
                       "ignored): use the keyword {} of pair_style asph", m[0], m[1]);
  }
  int seen[pp::NPARAM] = {0};
  int nfile = 0;
  for (int i = 0; i < narg; i += 2) {
    const std::string key = arg[i];
    if (key != "file" && key != "visc" && key != "precision" && key != "isa" &&
        key != "threads" && key != "reach" && pp::param_index(key) < 0)
      error->all(FLERR,
                 "pair_style asph: unknown keyword '{}' (known: alpha_W h_cr alpha_Pi beta_Pi "
                 "eps shear eta_cut visc precision isa threads reach file)",
                 key);
    if (i + 1 >= narg) error->all(FLERR, "pair_style asph: keyword {} needs a value", key);
    if (key == "file") {
      if (nfile++) error->all(FLERR, "pair_style asph: keyword file given twice");
      read_material(arg[i + 1], seen);
    }
  }
  for (int i = 0; i < narg; i += 2) {
    if (strcmp(arg[i], "file") == 0) continue;
    if (pp::param_index(arg[i]) >= 0)
      set_param(arg[i], arg[i + 1]);
    else
      set_option(arg[i], arg[i + 1]);
  }

  if (par.shear < 0.0)
    error->all(FLERR, "pair_style asph: the shear modulus is not set (keyword shear, or file)");
  if (par.eta_cut < 0.0) par.eta_cut = am::default_eta_cut(par.alpha_W);
}

// a parameter of the model (pp::param_specs), read by LAMMPS' utils::numeric
void PairASPH::set_param(const std::string &key, const char *value)
{
  const int k = pp::param_index(key);
  const double v = asphtribo::args::finite_numeric(FLERR, lmp, "pair_style asph: " + key, value);
  const std::string why = pp::check_range(k, v);
  if (!why.empty()) error->all(FLERR, "pair_style asph: {} = '{}' {}", key, value, why);
  par.*(pp::param_specs[k].member) = v;
}

// the keywords that take a word or a count: visc, precision, isa, threads
void PairASPH::set_option(const std::string &key, const char *value)
{
  const std::string word = value;
  if (key == "visc") {
    if (word == "dissipative")
      par.visc = pp::VISC_DISSIPATIVE;
    else if (word == "paper")
      par.visc = pp::VISC_PAPER;
    else
      error->all(FLERR, "pair_style asph: visc = '{}' must be dissipative or paper", word);
  } else if (key == "precision") {
    if (word == "double")
      par.precision = pp::PRECISION_DOUBLE;
    else if (word == "mixed")
      par.precision = pp::PRECISION_MIXED;
    else
      error->all(FLERR, "pair_style asph: precision = '{}' must be double or mixed", word);
  } else if (key == "isa") {
    // a loop asked for runs or the input stops: never a narrower one in its place
    const int id = pk::find_cluster_loop(word);
    if (id == pk::LOOP_UNKNOWN)
      error->all(FLERR, "pair_style asph: isa = '{}' must be auto, avx512, avx2 or baseline",
                 word);
    if (id == pk::LOOP_UNSUPPORTED)
      error->all(FLERR, "pair_style asph: isa = '{}' names a vector loop that this CPU or this "
                 "build cannot run (isa auto takes the widest one that runs here: {})",
                 word, pk::cluster_loop_name(pk::find_cluster_loop("auto")));
    isa = word;
    loop = id;
  } else if (key == "threads") {
    const int n = utils::inumeric(FLERR, value, false, lmp);
    if (n < 1) error->all(FLERR, "pair_style asph: threads = '{}' must be an integer >= 1", word);
#if !defined(_OPENMP)
    if (n > 1)
      error->all(FLERR, "pair_style asph: threads = {} needs OpenMP, which this build of "
                 "ASPH-TRIBO does not have", n);
#endif
    threads_keyword = n;
  } else if (key == "reach") {
    if (word != "warn" && word != "error")
      error->all(FLERR, "pair_style asph: reach = '{}' must be warn or error", word);
    reach_error = (word == "error");
  }
}

/* ----------------------------------------------------------------------
   material file: LAMMPS potential-file layout, "key value" lines; the UNITS
   tag of the first line must match the units command
------------------------------------------------------------------------- */

void PairASPH::read_material(const std::string &file, int *seen)
{
  if (comm->me == 0) {
    const std::string path = asphtribo::find_material_file(file);
    if (path.empty())
      error->one(FLERR, "pair_style asph: cannot open material file {}: {}", file,
                 utils::getsyserror());
    if (utils::get_potential_units(path, "asph material").empty())
      error->one(FLERR, "pair_style asph: material file {} has no UNITS: tag in its first line",
                 file);
    // checks the UNITS tag against the units command (error if they differ)
    PotentialFileReader reader(lmp, path, "pair_style asph material");
    char *line;
    int nline = 0;
    try {
      while ((line = reader.next_line())) {
        ++nline;
        ValueTokenizer values(line);
        const std::string key = values.next_string();
        if (!values.has_next())
          error->one(FLERR, "pair_style asph: material file {}: entry {} has no value", file, key);
        const std::string value = values.next_string();
        if (values.has_next())
          error->one(FLERR, "pair_style asph: material file {}: entry {} has more than one value",
                     file, key);
        if (pp::is_info_key(key)) continue;
        const int k = pp::param_index(key);
        if (k < 0)
          error->one(FLERR, "pair_style asph: material file {}: unknown entry '{}'", file, key);
        if (seen[k])
          error->one(FLERR, "pair_style asph: material file {}: {} given twice", file, key);
        // LAMMPS' reading of a number in a potential file (ValueTokenizer::next_double)
        double v = 0.0;
        try {
          v = ValueTokenizer(value).next_double();
        } catch (TokenizerException &) {
          error->one(FLERR, "pair_style asph: material file {}: {} = '{}' is not a number", file,
                     key, value);
        }
        if (!std::isfinite(v))
          error->one(FLERR, "pair_style asph: material file {}: {} = '{}' is not a finite number",
                     file, key, value);
        const std::string why = pp::check_range(k, v);
        if (!why.empty())
          error->one(FLERR, "pair_style asph: material file {}: {} = '{}' {}", file, key, value,
                     why);
        par.*(pp::param_specs[k].member) = v;
        seen[k] = 1;
      }
    } catch (TokenizerException &e) {
      error->one(FLERR, "pair_style asph: material file {}: {}", file, e.what());
    }
    for (int k = 0; k < pp::NPARAM; ++k)
      if (pp::param_specs[k].required_in_file && !seen[k])
        error->one(FLERR, "pair_style asph: material file {} lacks the entry {}", file,
                   pp::param_specs[k].name);
    utils::logmesg(lmp, "pair_style asph: {} material entries from {}\n", nline, file);
  }
  MPI_Bcast(&par, sizeof(Params), MPI_BYTE, 0, world);
  MPI_Bcast(seen, pp::NPARAM, MPI_INT, 0, world);
}

/* ----------------------------------------------------------------------
   pair_coeff I J cutoff
------------------------------------------------------------------------- */

void PairASPH::coeff(int narg, char **arg)
{
  if (narg != 3)
    error->all(FLERR, "pair_coeff for pair_style asph: expected 'I J cutoff', got {} argument(s)",
               narg);
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const double cut_one =
      asphtribo::args::finite_numeric(FLERR, lmp, "pair_coeff for pair_style asph: cutoff", arg[2]);
  if (!(cut_one > 0.0))
    error->all(FLERR, "pair_coeff for pair_style asph: cutoff = '{}' must be a number > 0", arg[2]);

  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = std::max(jlo, i); j <= jhi; j++) {
      cut[i][j] = cut_one;
      setflag[i][j] = 1;
      typeflag[i] = typeflag[j] = 1;
      count++;
    }
  if (count == 0)
    error->all(FLERR, "pair_coeff for pair_style asph: no type pair with I <= J in '{} {}'", arg[0],
               arg[1]);
}

/* ---------------------------------------------------------------------- */

void PairASPH::init_style()
{
  if (!utils::strmatch(atom->atom_style, "^asph$"))
    error->all(FLERR, "pair_style asph requires atom_style asph (not {})", atom->atom_style);
  if (!comm->ghost_velocity)
    error->all(FLERR, "pair_style asph requires ghost velocities: use comm_modify vel yes");
  if (domain->dimension != 3)
    error->all(FLERR, "pair_style asph is 3-d only (the kernel normalisation of eq. 10)");
  if (force->ftm2v != 1.0 || force->nktv2p != 1.0 || force->mvv2e != 1.0)
    error->all(FLERR,
               "pair_style asph needs units in which force = mass length/time^2 and pressure = "
               "force/area (micro, nano, si, cgs, lj), not units {}",
               update->unit_style);
  // no LAMMPS neighbour list: the pair loop runs over its own cluster pairs, rebuilt
  // whenever LAMMPS re-neighbours (neighbor->ncalls), with the skin and the excluded
  // type pairs of the neighbor and neigh_modify commands (build_clusters); the forms of
  // neigh_modify that it cannot honour are refused
  if (neighbor->nex_group > 0)
    error->all(FLERR, "pair_style asph does not support neigh_modify exclude group (its own "
               "pair list honours exclude type): give the bodies their own atom types and use "
               "neigh_modify exclude type I J, or pair_style hybrid with pair_coeff I J none");
  if (neighbor->nex_mol > 0)
    error->all(FLERR, "pair_style asph does not support neigh_modify exclude molecule/intra "
               "or molecule/inter (its own pair list honours exclude type)");
  if (neighbor->includegroup)
    error->all(FLERR, "pair_style asph does not support neigh_modify include (its own pair "
               "list takes every atom of its types)");
  clist_ncalls = -1;
  diagnose = 1;
  reach_warned = 0;
  memory->destroy(reach_start);

  // fix asph cfl: the run's time step before the fixes' init() read it
  for (int m = 0; m < modify->nfix; m++) {
    auto f = dynamic_cast<FixASPH *>(modify->fix[m]);
    if (f) f->start_timestep();
  }

  pick_threads();
  if (comm->me == 0)
    utils::logmesg(lmp, "pair_style asph: vector loop: {}, precision {}, {} OpenMP thread(s) "
                   "per MPI rank (isa {}; threads {})\n", pk::cluster_loop_name(loop),
                   par.precision == pp::PRECISION_MIXED ? "mixed" : "double", nthreads, isa,
                   threads_keyword ? "from keyword threads" : "as LAMMPS counts them");
}

// the pair loop's OpenMP threads: keyword threads, else LAMMPS' count per MPI rank
// (comm->nthreads: package omp or -pk omp, or OMP_NUM_THREADS as read by a LAMMPS
// built with OpenMP; 1 in a LAMMPS built without)
void PairASPH::pick_threads()
{
#if defined(_OPENMP)
  nthreads = threads_keyword ? threads_keyword : std::max(1, comm->nthreads);
#else
  nthreads = 1;
#endif
  // OMP_NUM_THREADS asks for threads that a LAMMPS without OpenMP does not give
  const char *env = getenv("OMP_NUM_THREADS");
  if (!threads_keyword && comm->nthreads == 1 && env && atoi(env) > 1 && !warned_threads) {
    warned_threads = 1;
    if (comm->me == 0)
      error->warning(FLERR, "pair_style asph: OMP_NUM_THREADS = {} but LAMMPS runs 1 thread per "
                     "MPI rank (a LAMMPS built without OpenMP does not read the variable): the "
                     "pair loop runs on 1 thread; the keyword threads sets its count", env);
  }
}

double PairASPH::init_one(int i, int j)
{
  if (!setflag[i][j])
    error->all(FLERR,
               "pair_style asph: no pair_coeff for atom types {} {} (asph does not mix "
               "cutoffs; under pair_style hybrid/overlay give the pair to 'none' or 'zero' to "
               "keep two bodies apart)",
               i, j);
  cut[j][i] = cut[i][j];
  return cut[i][j];
}

/* ---------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   restart: the settings field by field, after a format tag. Format 2:
     double -2; int n; n doubles, the keywords of pp::param_specs in order;
     int m; m ints, visc and precision. A setting added later goes at the end of
     its list, so that files without it still read.
   Format 1 (the files written before format 2; read only) is the Params struct as
   raw bytes: the 7 doubles in the same order, then visc and an int that is precision
   or, in files from before that keyword, padding. Its first double is alpha_W > 0,
   so the negative tag tells the two apart.
------------------------------------------------------------------------- */

namespace {
constexpr int SETTINGS_FORMAT = 2;
constexpr int NSETTINGS_INT = 2;    // visc, precision
}    // namespace

void PairASPH::write_restart_settings(FILE *fp)
{
  const double tag = -SETTINGS_FORMAT;
  const int nreal = pp::NPARAM, nint = NSETTINGS_INT;
  const int ints[NSETTINGS_INT] = {par.visc, par.precision};
  fwrite(&tag, sizeof(double), 1, fp);
  fwrite(&nreal, sizeof(int), 1, fp);
  for (int k = 0; k < pp::NPARAM; ++k)
    fwrite(&(par.*(pp::param_specs[k].member)), sizeof(double), 1, fp);
  fwrite(&nint, sizeof(int), 1, fp);
  fwrite(ints, sizeof(int), nint, fp);
}

void PairASPH::read_restart_settings(FILE *fp)
{
  if (comm->me == 0) {
    auto read = [&](void *buf, size_t size, size_t n) {
      utils::sfread(FLERR, buf, size, n, fp, nullptr, error);
    };
    auto real = [&](int k) -> double & { return par.*(pp::param_specs[k].member); };
    double first = 0.0;
    read(&first, sizeof(double), 1);
    if (first > 0.0) {    // format 1: raw struct, first = alpha_W
      real(0) = first;
      for (int k = 1; k < pp::NPARAM; ++k) read(&real(k), sizeof(double), 1);
      int ints[NSETTINGS_INT];
      read(ints, sizeof(int), NSETTINGS_INT);
      par.visc = ints[0];
      // padding (zeros, or whatever the compiler left) before the keyword: double
      par.precision = ints[1] == pp::PRECISION_MIXED ? pp::PRECISION_MIXED : pp::PRECISION_DOUBLE;
      utils::logmesg(lmp, "pair_style asph: settings read from a restart file of the earlier "
                     "layout (format 1); write_restart writes format {}\n", SETTINGS_FORMAT);
    } else {
      int nreal = 0, nint = 0, ints[NSETTINGS_INT];
      if (first != -SETTINGS_FORMAT)
        error->one(FLERR, "pair_style asph: the restart file's settings have the format tag {} "
                   "(this version reads -{} and the earlier raw layout)", first, SETTINGS_FORMAT);
      // a file with fewer settings (from before one was added at the end) leaves the
      // rest at their defaults; one with more is from a newer version
      read(&nreal, sizeof(int), 1);
      if (nreal < 0 || nreal > pp::NPARAM)
        error->one(FLERR, "pair_style asph: the restart file holds {} real settings; this "
                   "version knows {}", nreal, pp::NPARAM);
      for (int k = 0; k < nreal; ++k) read(&real(k), sizeof(double), 1);
      read(&nint, sizeof(int), 1);
      if (nint < 0 || nint > NSETTINGS_INT)
        error->one(FLERR, "pair_style asph: the restart file holds {} integer settings; this "
                   "version knows {}", nint, NSETTINGS_INT);
      ints[0] = par.visc;
      ints[1] = par.precision;
      read(ints, sizeof(int), nint);
      par.visc = ints[0];
      par.precision = ints[1];
    }
    if (par.visc != pp::VISC_PAPER && par.visc != pp::VISC_DISSIPATIVE)
      error->one(FLERR, "pair_style asph: the restart file's visc setting {} is not valid",
                 par.visc);
    if (par.precision != pp::PRECISION_DOUBLE && par.precision != pp::PRECISION_MIXED)
      error->one(FLERR, "pair_style asph: the restart file's precision setting {} is not valid",
                 par.precision);
  }
  MPI_Bcast(&par, sizeof(Params), MPI_BYTE, 0, world);
}

void PairASPH::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) fwrite(&cut[i][j], sizeof(double), 1, fp);
    }
}

void PairASPH::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  const bool me0 = comm->me == 0;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (me0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (!setflag[i][j]) continue;
      if (me0) utils::sfread(FLERR, &cut[i][j], sizeof(double), 1, fp, nullptr, error);
      MPI_Bcast(&cut[i][j], 1, MPI_DOUBLE, 0, world);
      typeflag[i] = typeflag[j] = 1;
    }
}

/* ----------------------------------------------------------------------
   reverse communication of the ghosts' share of L (newton_pair on)
------------------------------------------------------------------------- */

int PairASPH::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++)
    for (int k = 0; k < 9; k++) buf[m++] = L[i][k];
  return m;
}

void PairASPH::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  for (int i = 0; i < n; i++)
    for (int k = 0; k < 9; k++) L[list[i]][k] += buf[m++];
}

/* ---------------------------------------------------------------------- */

void *PairASPH::extract(const char *name, int &dim)
{
  dim = 0;
  for (int k = 0; k < pp::NPARAM; ++k)
    if (strcmp(name, pp::param_specs[k].name) == 0)
      return (void *) &(par.*(pp::param_specs[k].member));
  if (strcmp(name, "cut") == 0) {
    dim = 2;
    return (void *) cut;
  }
  return nullptr;
}

double PairASPH::memory_usage()
{
  return (double) nmax * (9 + 6 + 6 + 2) * sizeof(double) +
      (double) (cdata_size + tbuf_threads * tbuf_stride) * sizeof(double) +
      (double) cdataf_size * sizeof(float) +
      (double) (clist->perm.size() + clist->jc.size() + clist->first.size() +
                2 * clist->ctype.size()) * sizeof(int);
}
