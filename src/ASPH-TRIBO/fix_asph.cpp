/* ----------------------------------------------------------------------
   ASPH-TRIBO: fix asph; see fix_asph.h and doc/fix_asph.md.

   Per step (dt), for the atoms of the group, q = (rho, u, S, G):
     initial_integrate   vest = v + dt f/m            full-step velocity estimate
                         v   += dt/2 f/m              half kick
                         x   += dt v                  drift
                         q   += dt qdot_n             full-step estimate (Heun predictor)
     pair compute        rates f, qdot_{n+1} at (x_{n+1}, vest, q estimate); of G
                         only the velocity gradient L
     final_integrate     dG/dt_{n+1} from L and the estimate of G (eq. 4-6)
                         v   += dt/2 f/m              second half kick
                         q   += dt/2 (qdot_{n+1} - qdot_n)
   so that q_{n+1} = q_n + dt/2 (qdot_n + qdot_{n+1}), the same two half kicks
   as v, with the rates taken at the full-step estimates of v and q. With
   G fixed, G is not integrated (its rate is not computed).
------------------------------------------------------------------------- */

#include "fix_asph.h"

#include "asph_args.h"
#include "asph_atom_math.h"
#include "asph_compat.h"
#include "asph_layout.h"
#include "asph_math.h"
#include "asph_pair_math.h"
#include "atom_vec_asph.h"
#include "pair_asph.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_deform.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "modify.h"
#include "update.h"

#include <cmath>
#include <algorithm>
#include <cstring>
#include <limits>

using namespace LAMMPS_NS;
using namespace FixConst;
namespace am = asphtribo::math;
namespace pm = asphtribo::pairmath;

namespace {
constexpr int NRATE = 17;    // drho, du, dS (6), dG (9)
constexpr int IS = 2, IG = 8;
constexpr double INF = std::numeric_limits<double>::infinity();

// positive finite number (LAMMPS' utils::numeric) or an error naming the keyword and the value
double positive(LAMMPS *lmp, const char *key, const char *value)
{
  const double x =
      asphtribo::args::finite_numeric(FLERR, lmp, std::string("fix asph: ") + key, value);
  if (!(x > 0.0)) lmp->error->all(FLERR, "fix asph: {} = '{}' must be a number > 0", key, value);
  return x;
}
// fix deform's box style of each of its six dimensions (x y z yz xz xy). LAMMPS keeps it
// protected; a member pointer taken through a derived class is the one way to read it.
// The style numbers are those of fix_deform.cpp (29 Sep 2021) and fix_deform.h (2022+):
// NONE FINAL DELTA SCALE VEL ERATE TRATE VOLUME WIGGLE VARIABLE, then (2024+) the
// styles of fix deform/pressure.
struct DeformStyles : public FixDeform {
  static int style(FixDeform *f, int dim) { return (f->*(&DeformStyles::set))[dim].style; }
};
constexpr int DEFORM_VEL = 4, DEFORM_ERATE = 5, DEFORM_TRATE = 6, DEFORM_WIGGLE = 8,
              DEFORM_VARIABLE = 9;
const char *deform_style_name(int s)
{
  static const char *names[] = {"none",  "final",  "delta",  "scale",   "vel",     "erate",
                                "trate", "volume", "wiggle", "variable"};
  return s >= 0 && s <= DEFORM_VARIABLE ? names[s] : "pressure-controlled";
}
}    // namespace

/* ---------------------------------------------------------------------- */

FixASPH::FixASPH(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), cfl(0.3), adaptive(0), dtmax(0.0), dt_cfl(INF), cfl_step(-1), cfl_tag(0),
    fault_warn(0), dt_error(0), g_evolve(1), vest_remap(0), nfault(0), nfault_run(0), qout(0.0),
    qvisc(0.0), rate_out(0.0), rate_visc(0.0), rate0(nullptr), vgrad(nullptr), gdot(nullptr)
{
  if (!utils::strmatch(atom->atom_style, "^asph$"))
    error->all(FLERR, "fix asph requires atom_style asph (not {})", atom->atom_style);

  for (int iarg = 3; iarg < narg; iarg += 2) {
    const std::string key = arg[iarg];
    if (key != "cfl" && key != "dtmax" && key != "faults" && key != "dtcheck" && key != "G")
      error->all(FLERR, "fix asph: unknown keyword '{}' (known: cfl dtmax faults dtcheck G)",
                 key);
    if (iarg + 1 >= narg) error->all(FLERR, "fix asph: keyword {} needs a value", key);
    const std::string value = arg[iarg + 1];
    if (key == "cfl") {
      cfl = positive(lmp, "cfl", arg[iarg + 1]);
      adaptive = 1;
    } else if (key == "dtmax") {
      dtmax = positive(lmp, "dtmax", arg[iarg + 1]);
    } else if (key == "faults") {
      if (value != "error" && value != "warn")
        error->all(FLERR, "fix asph: faults = '{}' must be error or warn", value);
      fault_warn = (value == "warn");
    } else if (key == "dtcheck") {
      if (value != "error" && value != "warn")
        error->all(FLERR, "fix asph: dtcheck = '{}' must be error or warn", value);
      dt_error = (value == "error");
    } else {
      if (value != "evolve" && value != "fixed")
        error->all(FLERR, "fix asph: G = '{}' must be evolve or fixed", value);
      g_evolve = (value == "evolve");
    }
  }
  if (dtmax > 0.0 && !adaptive)
    error->all(FLERR, "fix asph: keyword dtmax needs keyword cfl (the adaptive time step)");

  time_integrate = 1;
  for (int d = 0; d < 3; d++)
    for (int s = 0; s < 2; s++) fixed_dim[d][s] = 0;
  scalar_flag = 1;    // CFL time step estimate
  vector_flag = 1;    // internal, kinetic, total energy of the group; faults;
  size_vector = 6;    // energy given to atoms outside the group; viscous heating
  global_freq = 1;
  extscalar = 0;
  extvector = -1;
  extlist = new int[6]{1, 1, 1, 0, 1, 1};
  restart_global = 1;    // the two cumulative energies
  peratom_flag = 1;    // L
  size_peratom_cols = 9;
  peratom_freq = 1;

  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  for (int i = 0; i < atom->nmax; i++) {
    for (int k = 0; k < NRATE; k++) rate0[i][k] = 0.0;
    for (int k = 0; k < 9; k++) vgrad[i][k] = 0.0;
  }
}

FixASPH::~FixASPH()
{
  atom->delete_callback(id, Atom::GROW);
  delete[] extlist;
  memory->destroy(rate0);
  memory->destroy(vgrad);
  memory->destroy(gdot);
}

int FixASPH::setmask()
{
  int mask = INITIAL_INTEGRATE | FINAL_INTEGRATE | PRE_EXCHANGE | PRE_NEIGHBOR;
  if (adaptive) mask |= END_OF_STEP;
  return mask;
}

/* ----------------------------------------------------------------------
   find the pair_style asph instance(s); vest = v for the first force call
------------------------------------------------------------------------- */

void FixASPH::find_pairs()
{
  pairs.clear();
  // pair_match returns the k-th asph sub-style of hybrid, or the only one again
  for (int k = 1; k <= atom->ntypes * atom->ntypes + 1; ++k) {
    auto p = dynamic_cast<PairASPH *>(force->pair_match("^asph$", 0, k));
    if (!p || (!pairs.empty() && p == pairs.back())) break;
    pairs.push_back(p);
  }
  if (pairs.empty()) error->all(FLERR, "fix asph requires pair_style asph (or a hybrid sub-style)");
  owner.assign(atom->ntypes + 1, nullptr);
  for (auto p : pairs)
    for (int t = 1; t <= atom->ntypes; ++t)
      if (p->has_type(t)) {
        if (owner[t] && owner[t] != p)
          error->all(FLERR,
                     "fix asph: atom type {} has pair_coeff in two pair_style asph "
                     "instances (one instance per type)",
                     t);
        owner[t] = p;
      }
}

void FixASPH::init()
{
  find_pairs();
  if (group->count(igroup) == 0)
    error->all(FLERR, "fix asph {}: group {} has no atoms", id, group->names[igroup]);

  // an atom integrated by this fix and another one would be moved twice per step
  for (int m = 0; m < modify->nfix; m++) {
    Fix *other = modify->fix[m];
    if (other == this || !other->time_integrate) continue;
    tagint first = MAXTAGINT, all = MAXTAGINT;
    bigint n = 0, nall = 0;
    for (int i = 0; i < atom->nlocal; i++)
      if ((atom->mask[i] & groupbit) && (atom->mask[i] & other->groupbit)) {
        n++;
        first = std::min(first, atom->tag[i]);
      }
    MPI_Allreduce(&first, &all, 1, MPI_LMP_TAGINT, MPI_MIN, world);
    MPI_Allreduce(&n, &nall, 1, MPI_LMP_BIGINT, MPI_SUM, world);
    if (nall)
      error->all(FLERR,
                 "fix asph {}: {} atom(s) of group {} are also time integrated by fix {} ({}, "
                 "group {}), the first has ID {}; the groups must not overlap",
                 id, nall, group->names[igroup], other->id, other->style,
                 group->names[other->igroup], all);
  }

  // fixed ('f') box sides, through which atoms are lost (orthogonal boxes)
  for (int d = 0; d < 3; d++)
    for (int s = 0; s < 2; s++)
      fixed_dim[d][s] = !domain->triclinic && !domain->periodicity[d] && domain->boundary[d][s] == 1;
  nfault_run = nfault;

  // remap v: ghost velocities across a periodic boundary carry the box's shear
  // velocity (AtomVec), and so does the v of an atom that crosses one (Domain::pbc);
  // vest must follow both. One fix asph does it, for all atoms
  vest_remap = 0;
  if (domain->deform_vremap) {
    vest_remap = 1;
    for (int m = 0; m < modify->nfix && modify->fix[m] != this; m++)
      if (dynamic_cast<FixASPH *>(modify->fix[m])) vest_remap = 0;
  }

  // the first rates of a run are those of the state itself: vest = v for all
  // atoms (the borders of Verlet::setup then carry it to the ghosts); atoms
  // outside every fix asph group keep this vest during the run
  double **v = atom->v, **vest = atom->vest;
  for (int i = 0; i < atom->nlocal; i++)
    for (int k = 0; k < 3; k++) vest[i][k] = v[i][k];
}

/* ----------------------------------------------------------------------
   cfl: the time step of the run's start, set before the fixes' init() (LAMMPS
   calls it from pair_style asph's init_style(), in force->init(), which comes
   before modify->init()): fix deform, fix move and every fix that reads
   update->dt in init() see the step the run takes
------------------------------------------------------------------------- */

void FixASPH::start_timestep()
{
  if (!adaptive || update->whichflag != 1) return;    // a run, not minimize or write_data
  // two fixes that each set the step every step: the one whose end_of_step comes last wins
  for (int m = 0; m < modify->nfix; m++)
    if (utils::strmatch(modify->fix[m]->style, "^dt/reset"))
      error->all(FLERR,
                 "fix asph {}: cfl sets the time step every step, and fix {} ({}) sets it too; "
                 "use one of them",
                 id, modify->fix[m]->id, modify->fix[m]->style);
  find_pairs();
  double dt = cfl_estimate(false);
  if (dtmax > 0.0) dt = std::fmin(dt, dtmax);
  // a state the run start refuses (rho <= 0, G unset) gives no step: the checks say why
  if (!(dt > 0.0) || !std::isfinite(dt) || dt == update->dt) return;
  update->update_time();    // atime up to now with the old step
  update->dt = dt;
  update->dt_default = 0;
  if (force->pair) force->pair->reset_dt();
}

/* ----------------------------------------------------------------------
   the adaptive step is about to change from dt_old to dt_new inside a run:
   stop if a fix cannot follow a changing step (LAMMPS' fix move refuses it;
   fix deform's box path and remap v rate are laid out with one step)
------------------------------------------------------------------------- */

void FixASPH::check_variable_step(double dt_old, double dt_new)
{
  const std::string head = fmt::format(
      "fix asph {}: the CFL time step changes from {:.6g} to {:.6g} at step {}, and fix ", id,
      dt_old, dt_new, update->ntimestep);
  const char *keep =
      "; for a constant step give fix asph a dtmax below the CFL step (cfl C dtmax D), or use "
      "timestep D and fix asph without cfl";
  for (int m = 0; m < modify->nfix; m++) {
    Fix *f = modify->fix[m];
    if (utils::strmatch(f->style, "^move")) {
      error->all(FLERR,
                 "{}{} ({}) cannot follow a changing time step (LAMMPS' fix move moves its "
                 "atoms by the number of steps times the time step){}",
                 head, f->id, f->style, keep);
    }
    auto d = dynamic_cast<FixDeform *>(f);
    if (!d) continue;
    for (int k = 0; k < 6; k++) {
      if (!d->dimflag[k]) continue;
      const int s = DeformStyles::style(d, k);
      if (s == DEFORM_VEL || s == DEFORM_ERATE || s == DEFORM_TRATE || s == DEFORM_WIGGLE ||
          s > DEFORM_VARIABLE) {
        static const char *dims[] = {"x", "y", "z", "yz", "xz", "xy"};
        error->all(FLERR,
                   "{}{} ({} {} {}) cannot follow a changing time step (fix deform takes a "
                   "rate over the steps of the run with one time step){}",
                   head, f->id, f->style, dims[k], deform_style_name(s), keep);
      }
    }
    if (domain->deform_vremap)
      error->all(FLERR,
                 "{}{} ({} remap v) cannot follow a changing time step (the box velocity that "
                 "remap v adds across periodic boundaries is fix deform's box change over the "
                 "run divided by its steps times one time step){}",
                 head, f->id, f->style, keep);
  }
}

/* ----------------------------------------------------------------------
   remap v: while LAMMPS re-neighbours (pre_exchange to pre_neighbor: pbc, which
   shifts v of atoms that cross a periodic boundary, exchange and borders),
   vest holds vest - v; after the borders vest = v + (vest - v) for owned and
   ghost atoms, with the v that LAMMPS shifted. Outside that window AtomVecASPH
   shifts vest of ghosts as v in forward communication.
------------------------------------------------------------------------- */

void FixASPH::vest_relative(int n, double sign)
{
  double **v = atom->v, **vest = atom->vest;
  for (int i = 0; i < n; i++)
    for (int k = 0; k < 3; k++) vest[i][k] += sign * v[i][k];
  auto avec = dynamic_cast<AtomVecASPH *>(atom->avec);
  if (avec) avec->vest_relative = sign < 0.0;
}

void FixASPH::setup_pre_exchange()
{
  if (vest_remap) vest_relative(atom->nlocal, -1.0);
}

void FixASPH::pre_exchange()
{
  if (vest_remap) vest_relative(atom->nlocal, -1.0);
}

void FixASPH::setup_pre_neighbor()
{
  if (vest_remap) vest_relative(atom->nlocal + atom->nghost, 1.0);
}

void FixASPH::pre_neighbor()
{
  if (vest_remap) vest_relative(atom->nlocal + atom->nghost, 1.0);
}

void FixASPH::setup(int /*vflag*/)
{
  // the state and the forces the run starts from
  // (states of all atoms first: a bad state makes the forces of its neighbours bad)
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++)
    if (mask[i] & groupbit) {
      check_state(i, "start of run", false);
      check_lost(i);
    }
  for (int i = 0; i < atom->nlocal; i++)
    if (mask[i] & groupbit) check_state(i, "start of run", true);

  copy_velgrad();
  if (g_evolve)
    for (int i = 0; i < atom->nlocal; i++)
      if ((mask[i] & groupbit) && owner[atom->type[i]]) g_rate(i, owner[atom->type[i]]);
  energy_rates(rate_out, rate_visc);
  dt_cfl = cfl_estimate(true);
  if (adaptive)
    end_of_step();
  else if (update->dt > dt_cfl) {
    if (dt_error)
      error->all(FLERR,
                 "fix asph: timestep {} at step {} is larger than the CFL estimate {:.6g} "
                 "(C = {}, limited by atom {}; dtcheck error)",
                 update->dt, update->ntimestep, dt_cfl, cfl, cfl_tag);
    else if (comm->me == 0)
      error->warning(FLERR,
                     "fix asph: timestep {} is larger than the CFL estimate {:.6g} (C = {}, "
                     "limited by atom {})",
                     update->dt, dt_cfl, cfl, cfl_tag);
  }
}

/* ---------------------------------------------------------------------- */

void FixASPH::initial_integrate(int /*vflag*/)
{
  const double dt = update->dt, dtf = 0.5 * dt * force->ftm2v;
  double **x = atom->x, **v = atom->v, **f = atom->f, **vest = atom->vest;
  double *rho = atom->rho, *u = atom->esph, *drho = atom->drho, *du = atom->desph;
  double **gmat = atom->smd_data_9, **smat = atom->smd_stress;
  const double *mass = atom->mass;
  const int *type = atom->type, *mask = atom->mask;
  int nlocal = atom->nlocal;
  if (igroup == atom->firstgroup) nlocal = atom->nfirst;

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double dtfm = dtf / mass[type[i]];
    for (int k = 0; k < 3; k++) {
      vest[i][k] = v[i][k] + 2.0 * dtfm * f[i][k];
      v[i][k] += dtfm * f[i][k];
      x[i][k] += dt * v[i][k];
    }
    check_lost(i);

    double *r = rate0[i];
    r[0] = drho[i];
    r[1] = du[i];
    PairASPH *p = owner[type[i]];
    for (int k = 0; k < 6; k++) r[IS + k] = p ? p->dSdt()[i][k] : 0.0;
    for (int k = 0; k < 9; k++) r[IG + k] = p && g_evolve ? gdot[i][k] : 0.0;

    rho[i] += dt * r[0];
    u[i] += dt * r[1];
    for (int k = 0; k < 6; k++) smat[i][k] += dt * r[IS + k];
    if (g_evolve) {
      for (int k = 0; k < 9; k++) gmat[i][k] += dt * r[IG + k];
      pm::symmetrize9(gmat[i]);
    }
    check_state(i, "full-step estimate", false);
  }
}

void FixASPH::final_integrate()
{
  const double dt = update->dt, dtf = 0.5 * dt * force->ftm2v, h = 0.5 * dt;
  double **v = atom->v, **f = atom->f;
  double *rho = atom->rho, *u = atom->esph, *drho = atom->drho, *du = atom->desph;
  double **gmat = atom->smd_data_9, **smat = atom->smd_stress;
  const double *mass = atom->mass;
  const int *type = atom->type, *mask = atom->mask;
  int nlocal = atom->nlocal;
  if (igroup == atom->firstgroup) nlocal = atom->nfirst;

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double dtfm = dtf / mass[type[i]];
    for (int k = 0; k < 3; k++) v[i][k] += dtfm * f[i][k];

    const double *r = rate0[i];
    PairASPH *p = owner[type[i]];
    rho[i] += h * (drho[i] - r[0]);
    u[i] += h * (du[i] - r[1]);
    if (p) {
      const double *dS = p->dSdt()[i];
      for (int k = 0; k < 6; k++) smat[i][k] += h * (dS[k] - r[IS + k]);
    }
    if (g_evolve) {
      if (p) {
        g_rate(i, p);    // at the estimate of G, before G moves on
        for (int k = 0; k < 9; k++) gmat[i][k] += h * (gdot[i][k] - r[IG + k]);
      }
      pm::symmetrize9(gmat[i]);
    }
    check_state(i, "end of step", true);
  }
  copy_velgrad();

  // the cumulative energies, by the trapezoidal rule that integrates u
  double r_out, r_visc;
  energy_rates(r_out, r_visc);
  qout += h * (rate_out + r_out);
  qvisc += h * (rate_visc + r_visc);
  rate_out = r_out;
  rate_visc = r_visc;
}

/* ----------------------------------------------------------------------
   this rank's share of two energy rates of the last force computation (the
   sums over the ranks are the totals): the rate sum m du/dt the pair styles
   give to owned atoms that this fix does not integrate (a held layer: the
   pair's energy conservation assumes every atom's u is integrated, so this
   energy leaves the system), and the viscous heating of all pairs
------------------------------------------------------------------------- */

void FixASPH::energy_rates(double &out, double &visc) const
{
  out = visc = 0.0;
  const int *mask = atom->mask, *type = atom->type;
  const double *du = atom->desph, *mass = atom->mass;
  for (int i = 0; i < atom->nlocal; i++)
    if (!(mask[i] & groupbit) && owner[type[i]]) out += mass[type[i]] * du[i];
  for (auto p : pairs) visc += p->visc_power();
  out *= force->mvv2e;
  visc *= force->mvv2e;
}

/* ----------------------------------------------------------------------
   run-time faults of owned atom i: non-finite f (if `force`), x, v, rho, u, S,
   G; rho <= 0; G not positive definite. A fast test of all of them first
   (0 * sum is NaN iff a term is Inf or NaN), the message only on a fault.
------------------------------------------------------------------------- */

namespace {
std::string fmtn(const double *a, int n)
{
  std::string out;
  for (int k = 0; k < n; k++) out += (k ? " " : "") + fmt::format("{}", a[k]);
  return out;
}
bool finite(const double *a, int n)
{
  for (int k = 0; k < n; k++)
    if (!std::isfinite(a[k])) return false;
  return true;
}
}    // namespace

void FixASPH::check_state(int i, const char *when, bool force)
{
  const double *xi = atom->x[i], *vi = atom->v[i], *fi = atom->f[i];
  const double *g = atom->smd_data_9[i], *sm = atom->smd_stress[i];
  const double rho = atom->rho[i], u = atom->esph[i];
  const bool asph = owner[atom->type[i]] != nullptr;

  double sum = xi[0] + xi[1] + xi[2] + vi[0] + vi[1] + vi[2];
  if (force) sum += fi[0] + fi[1] + fi[2];
  if (asph) {
    sum += u;
    for (int k = 0; k < 6; k++) sum += sm[k];
  }
  const bool ok = (sum - sum == 0.0) && (!asph || (rho > 0.0 && std::isfinite(rho) && pm::is_spd9(g)));
  if (ok) return;

  const tagint id = atom->tag[i];
  const bigint step = update->ntimestep;
  auto bad = [&](const char *what, const double *a, int n) {
    fault(fmt::format("fix asph: {} of atom {} is not finite at step {} ({}): {} = ({})", what, id,
                      step, when, what, fmtn(a, n)));
  };
  // the state first (a bad state makes the forces of all its neighbours bad)
  if (!finite(xi, 3)) return bad("x", xi, 3);
  if (asph) {
    if (!std::isfinite(rho)) return bad("rho", &rho, 1);
    if (!std::isfinite(u)) return bad("u", &u, 1);
    if (!finite(sm, 6)) return bad("S", sm, 6);
    if (!finite(g, 9)) return bad("G", g, 9);
    if (!pm::is_spd9(g))
      return fault(fmt::format("fix asph: G of atom {} is not positive definite at step {} ({}): "
                               "G = ({}); the time step is too large or the state was set so",
                               id, step, when, asphtribo::layout::format_G(g)));
    if (!(rho > 0.0))
      return fault(fmt::format("fix asph: rho of atom {} is {} at step {} ({}); the time step is "
                               "too large or the state was set so",
                               id, rho, step, when));
  }
  if (force && !finite(fi, 3)) return bad("f", fi, 3);    // (v follows f)
  if (!finite(vi, 3)) return bad("v", vi, 3);
  // finite terms whose sum overflows
  fault(fmt::format("fix asph: atom {} has values so large that they overflow at step {} ({}): "
                    "x = ({}), v = ({}), f = ({}), u = {}, S = ({})",
                    id, step, when, fmtn(xi, 3), fmtn(vi, 3), fmtn(fi, 3), u, fmtn(sm, 6)));
}

/* ----------------------------------------------------------------------
   an atom outside a fixed ('f') side of the box is lost at the next
   reneighbouring: a fault now, with the atom ID (LAMMPS' own check,
   thermo_modify lost error, only counts atoms, at thermo output)
------------------------------------------------------------------------- */

void FixASPH::check_lost(int i)
{
  const double *xi = atom->x[i];
  for (int d = 0; d < 3; d++) {
    if ((fixed_dim[d][0] && xi[d] < domain->boxlo[d]) ||
        (fixed_dim[d][1] && xi[d] >= domain->boxhi[d])) {
      const char *dim = d == 0 ? "x" : d == 1 ? "y" : "z";
      fault(fmt::format("fix asph: atom {} left the box through the fixed boundary {} at step {}: "
                        "{} = {} outside [{}, {}) (it would be lost)",
                        atom->tag[i], dim, update->ntimestep, dim, xi[d], domain->boxlo[d],
                        domain->boxhi[d]));
      return;
    }
  }
}

void FixASPH::fault(const std::string &msg)
{
  if (!fault_warn) error->one(FLERR, "{}; use fix asph keyword faults warn to go on", msg);
  ++nfault;
  error->warning(FLERR, msg);
}

void FixASPH::post_run()
{
  bigint mine = nfault - nfault_run, all = 0;
  MPI_Allreduce(&mine, &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (all > 0 && comm->me == 0)
    utils::logmesg(lmp, "WARNING: fix asph: {} fault(s) detected in this run (faults warn)\n", all);
}

/* ----------------------------------------------------------------------
   gdot[i] = dG/dt (eq. 4-6) of owned atom i from the velocity gradient L that its
   pair style computed in the last force evaluation and the G that evaluation saw
------------------------------------------------------------------------- */

void FixASPH::g_rate(int i, const PairASPH *p)
{
  asphtribo::atommath::dGdt(atom->smd_data_9[i], p->velgrad()[i], gdot[i]);
}

void FixASPH::copy_velgrad()
{
  const int *type = atom->type;
  for (int i = 0; i < atom->nlocal; i++) {
    PairASPH *p = owner[type[i]];
    for (int k = 0; k < 9; k++) vgrad[i][k] = p ? p->velgrad()[i][k] : 0.0;
  }
}

/* ----------------------------------------------------------------------
   dt_cfl = C min_i h_min,i / c_sig,i,  h_min = 1/lambda_max(G),
   c_sig^2 = c^2 + (4/3) mu_s / rho  (over the group, all ranks)
------------------------------------------------------------------------- */

double FixASPH::cfl_estimate(bool log)
{
  struct {
    double value;
    int rank;
  } mine = {INF, comm->me}, best;
  int imin = -1;
  double hmin = 0.0, cmin = 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    PairASPH *p = owner[atom->type[i]];
    if (!(atom->mask[i] & groupbit) || !p) continue;
    const auto &par = p->params();
    const double rho = atom->rho[i];
    const double c =
        am::eos_sound_speed(par.h_cr, rho, am::eos_pressure(par.h_cr, rho, atom->esph[i]));
    const double csig = pm::signal_speed(c, par.shear, rho);
    if (!(csig > 0.0)) continue;
    const double h = asphtribo::atommath::shortest_axis(atom->smd_data_9[i]);
    if (cfl * h / csig < mine.value) {
      mine.value = cfl * h / csig;
      imin = i;
      hmin = h;
      cmin = csig;
    }
  }
  MPI_Allreduce(&mine, &best, 1, MPI_DOUBLE_INT, MPI_MINLOC, world);
  cfl_step = update->ntimestep;
  if (log && std::isfinite(best.value)) {
    double info[3] = {imin >= 0 ? (double) atom->tag[imin] : 0.0, hmin, cmin};
    MPI_Bcast(info, 3, MPI_DOUBLE, best.rank, world);
    cfl_tag = (tagint) info[0];
    if (comm->me == 0)
      utils::logmesg(lmp,
                     "fix asph: CFL time step {:.6g} = C h_min/c_sig with C = {}, limited by "
                     "atom {} (h_min = 1/lambda_max(G) = {:.6g}, c_sig = {:.6g}); {}\n",
                     best.value, cfl, (tagint) info[0], info[1], info[2],
                     adaptive ? "adaptive time step" : "time step not changed");
  } else if (log && comm->me == 0) {
    utils::logmesg(lmp, "fix asph: no CFL limit (zero signal speed)\n");
  }
  return best.value;
}

/* ----------------------------------------------------------------------
   adaptive step: update->dt = min(dt_cfl, dtmax), as fix dt/reset does
------------------------------------------------------------------------- */

void FixASPH::end_of_step()
{
  dt_cfl = cfl_estimate(false);
  double dt = dt_cfl;
  if (dtmax > 0.0) dt = std::fmin(dt, dtmax);
  if (!std::isfinite(dt) || dt == update->dt) return;

  check_variable_step(update->dt, dt);
  update->update_time();    // atime, atimestep up to now with the old dt
  update->dt = dt;
  update->dt_default = 0;
  if (force->pair) force->pair->reset_dt();
  for (int i = 0; i < modify->nfix; i++) modify->fix[i]->reset_dt();
}

double FixASPH::compute_scalar()
{
  if (owner.empty()) return dt_cfl;    // before the first run (init finds the pair)
  if (!adaptive || cfl_step != update->ntimestep) dt_cfl = cfl_estimate(false);
  return dt_cfl;
}

// 0: internal energy sum m u, 1: kinetic energy sum m v^2/2, 2: their sum (doc/model.md section 3),
// 3: faults detected so far (faults warn), 4: energy given to atoms outside the group
// (cumulative), 5: viscous heating (cumulative)
double FixASPH::compute_vector(int n)
{
  if (n == 4 || n == 5) {
    double q = n == 4 ? qout : qvisc, all = 0.0;
    MPI_Allreduce(&q, &all, 1, MPI_DOUBLE, MPI_SUM, world);
    return all;
  }
  if (n == 3) {
    bigint all = 0;
    MPI_Allreduce(&nfault, &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
    return (double) all;
  }
  double e[2] = {0.0, 0.0}, all[2];
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    const double m = atom->mass[atom->type[i]];
    const double *v = atom->v[i];
    e[0] += m * atom->esph[i];
    e[1] += 0.5 * m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) * force->mvv2e;
  }
  MPI_Allreduce(e, all, 2, MPI_DOUBLE, MPI_SUM, world);
  return n < 2 ? all[n] : all[0] + all[1];
}

/* ----------------------------------------------------------------------
   restart: the two cumulative energies (totals, on rank 0 after reading)
------------------------------------------------------------------------- */

void FixASPH::write_restart(FILE *fp)
{
  const double state[2] = {compute_vector(4), compute_vector(5)};    // collective
  if (comm->me != 0) return;
  const int size = sizeof(state);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(state, sizeof(double), 2, fp);
}

void FixASPH::restart(char *buf)
{
  const double *state = (const double *) buf;
  qout = comm->me == 0 ? state[0] : 0.0;
  qvisc = comm->me == 0 ? state[1] : 0.0;
}

// the energy balance's quantities by name (compute tribo/energy): this rank's share
void *FixASPH::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, "heat_out") == 0) return &qout;
  if (strcmp(name, "heat_visc") == 0) return &qvisc;
  return nullptr;
}

/* ----------------------------------------------------------------------
   per-atom storage: the rates of the step start (needed only inside a step,
   so atoms that migrate between initial and final integrate take them along);
   gdot is needed only from final_integrate (or setup) to the next
   initial_integrate, when atoms neither migrate nor are sorted: it stays behind
------------------------------------------------------------------------- */

void FixASPH::grow_arrays(int nmax)
{
  memory->grow(rate0, nmax, NRATE, "fix_asph:rate0");
  memory->grow(vgrad, nmax, 9, "fix_asph:vgrad");
  memory->grow(gdot, nmax, 9, "fix_asph:gdot");
  array_atom = vgrad;
}

void FixASPH::copy_arrays(int i, int j, int /*delflag*/)
{
  memcpy(rate0[j], rate0[i], NRATE * sizeof(double));
  memcpy(vgrad[j], vgrad[i], 9 * sizeof(double));
}

int FixASPH::pack_exchange(int i, double *buf)
{
  for (int k = 0; k < NRATE; k++) buf[k] = rate0[i][k];
  for (int k = 0; k < 9; k++) buf[NRATE + k] = vgrad[i][k];
  return NRATE + 9;
}

int FixASPH::unpack_exchange(int nlocal, double *buf)
{
  for (int k = 0; k < NRATE; k++) rate0[nlocal][k] = buf[k];
  for (int k = 0; k < 9; k++) vgrad[nlocal][k] = buf[NRATE + k];
  return NRATE + 9;
}

double FixASPH::memory_usage()
{
  return (double) atom->nmax * (NRATE + 9 + 9) * sizeof(double);
}
