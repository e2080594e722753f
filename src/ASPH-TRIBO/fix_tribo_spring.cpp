/* ----------------------------------------------------------------------
   ASPH-TRIBO: fix tribo/spring; see fix_tribo_spring.h and
   doc/fix_tribo_spring.md.
------------------------------------------------------------------------- */

#include "fix_tribo_spring.h"

#include "asph_args.h"
#include "tribo_math.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "memory.h"
#include "update.h"

#include <cstring>
#include <string>

using namespace LAMMPS_NS;
using namespace FixConst;
namespace tmath = asphtribo::tribo;

static constexpr const char *USAGE =
    "fix ID group tribo/spring K V [components xyz|xy|xz|yz|x|y|z] [load Fz]";

/* ---------------------------------------------------------------------- */

FixTriboSpring::FixTriboSpring(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), kspring(0.0), vslide(0.0), on{1, 1, 1}, load(0.0), natoms(0),
    t_slide(0.0), t_step(0), local{0.0, 0.0, 0.0, 0.0, 0.0}, total{0.0, 0.0, 0.0, 0.0, 0.0},
    reduced(0), work(0.0), fx_prev(0.0), fspring(nullptr)
{
  if (narg < 5) error->all(FLERR, "fix tribo/spring: too few arguments; usage: {}", USAGE);
  if (!atom->x0_flag)
    error->all(FLERR, "fix tribo/spring needs the reference positions x0 of atom_style asph, "
               "not atom_style {}", atom->atom_style);

  using asphtribo::args::finite_numeric;
  kspring = finite_numeric(FLERR, lmp, "fix tribo/spring: K", arg[3]);
  if (!(kspring > 0.0)) error->all(FLERR, "fix tribo/spring: K = {} must be > 0", arg[3]);
  vslide = finite_numeric(FLERR, lmp, "fix tribo/spring: V", arg[4]);

  for (int iarg = 5; iarg < narg; iarg += 2) {
    const std::string key = arg[iarg];
    if (key != "components" && key != "load")
      error->all(FLERR, "fix tribo/spring: unknown keyword '{}' (known: components load)", key);
    if (iarg + 1 >= narg) error->all(FLERR, "fix tribo/spring: keyword {} needs a value", key);
    const std::string value = arg[iarg + 1];
    if (key == "load") {
      load = finite_numeric(FLERR, lmp, "fix tribo/spring: load", arg[iarg + 1]);
    } else {
      const bool ok = value == "xyz" || value == "xy" || value == "xz" || value == "yz" ||
          value == "x" || value == "y" || value == "z";
      if (!ok)
        error->all(FLERR, "fix tribo/spring: components = '{}' must be one of "
                   "xyz xy xz yz x y z", value);
      for (int a = 0; a < 3; ++a) on[a] = value.find("xyz"[a]) != std::string::npos;
    }
  }

  scalar_flag = 1;    // spring energy
  extscalar = 1;
  vector_flag = 1;    // total spring force (3), sliding time t, sliding distance V t,
  size_vector = 7;    // work of the anchors, potential energy of the load
  extvector = -1;
  extlist = new int[7]{1, 1, 1, 0, 0, 1, 1};
  global_freq = 1;
  peratom_flag = 1;    // spring force on each atom, for compute tribo/friction
  size_peratom_cols = 3;
  peratom_freq = 1;
  energy_global_flag = 1;
  virial_global_flag = virial_peratom_flag = 1;
  restart_global = 1;    // the sliding time
  time_depend = 1;       // t follows the time steps (no reset_timestep)

  t_step = update->ntimestep;

  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  for (int i = 0; i < atom->nmax; ++i) fspring[i][0] = fspring[i][1] = fspring[i][2] = 0.0;
}

FixTriboSpring::~FixTriboSpring()
{
  atom->delete_callback(id, Atom::GROW);
  memory->destroy(fspring);
  delete[] extlist;
}

int FixTriboSpring::setmask()
{
  return POST_FORCE;
}

/* ---------------------------------------------------------------------- */

void FixTriboSpring::init()
{
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "fix tribo/spring does not support run_style respa");
  natoms = group->count(igroup);
  if (natoms == 0)
    error->all(FLERR, "fix tribo/spring: group {} has no atoms", group->names[igroup]);
}

void FixTriboSpring::setup(int vflag)
{
  post_force(vflag);
}

/* ----------------------------------------------------------------------
   eq. 18's t at the current step: each step adds the dt it was taken with,
   so a time step changed between runs (or by an adaptive fix) is followed
------------------------------------------------------------------------- */

double FixTriboSpring::advance_time()
{
  const bigint n = update->ntimestep;
  if (n == t_step) return 0.0;
  const double dt = (double) (n - t_step) * update->dt;
  t_slide += dt;
  t_step = n;
  return dt;
}

/* ---------------------------------------------------------------------- */

void FixTriboSpring::post_force(int vflag)
{
  const double dt_moved = advance_time();
  const double shift = vslide * t_slide;
  const double fload = load != 0.0 ? -load / (double) natoms : 0.0;

  double **x = atom->x, **x0 = atom->x0, **f = atom->f;
  const int *mask = atom->mask;
  const imageint *image = atom->image;
  const int nlocal = atom->nlocal;

  v_init(vflag);
  local[0] = local[1] = local[2] = local[3] = local[4] = 0.0;
  reduced = 0;

  for (int i = 0; i < nlocal; ++i) {
    double *fs = fspring[i];
    fs[0] = fs[1] = fs[2] = 0.0;
    if (!(mask[i] & groupbit)) continue;

    double xu[3];
    domain->unmap(x[i], image[i], xu);
    local[0] += tmath::spring_force(kspring, x0[i], shift, xu, on, fs);
    for (int a = 0; a < 3; ++a) {
      f[i][a] += fs[a];
      local[1 + a] += fs[a];
    }
    f[i][2] += fload;
    local[4] -= fload * xu[2];    // the load's potential energy (Fz/N) z

    if (evflag) {
      // external force on the atom: virial x_u (x) F, spring and load together
      const double fa[3] = {fs[0], fs[1], fs[2] + fload};
      double v[6] = {xu[0] * fa[0], xu[1] * fa[1], xu[2] * fa[2],
                     xu[0] * fa[1], xu[0] * fa[2], xu[1] * fa[2]};
      v_tally(i, v);
    }
  }
  // the anchors' work: power V F_x (F_x: the springs' force on the atoms, which the
  // anchors' mover supplies), by the trapezoidal rule over the time they moved
  work += 0.5 * vslide * dt_moved * (fx_prev + local[1]);
  fx_prev = local[1];
}

/* ---------------------------------------------------------------------- */

void FixTriboSpring::reduce()
{
  if (reduced) return;
  MPI_Allreduce(local, total, 5, MPI_DOUBLE, MPI_SUM, world);
  reduced = 1;
}

double FixTriboSpring::compute_scalar()
{
  reduce();
  return total[0];
}

double FixTriboSpring::compute_vector(int n)
{
  if (n == 3) return t_slide;
  if (n == 4) return vslide * t_slide;
  if (n == 5) {
    double all = 0.0;
    MPI_Allreduce(&work, &all, 1, MPI_DOUBLE, MPI_SUM, world);
    return all;
  }
  reduce();
  return n == 6 ? total[4] : total[1 + n];
}

/* ----------------------------------------------------------------------
   restart: the sliding time (it continues from the step the fix is
   re-specified at after read_restart) and the anchors' work. The record is
   {-1, t, work}; files written before the work was stored hold {t} alone (t >= 0).
------------------------------------------------------------------------- */

void FixTriboSpring::write_restart(FILE *fp)
{
  const double all = compute_vector(5);    // collective: every rank is here
  if (comm->me != 0) return;
  const double state[3] = {-1.0, t_slide, all};
  const int size = sizeof(state);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(state, sizeof(double), 3, fp);
}

void FixTriboSpring::restart(char *buf)
{
  const double *state = (const double *) buf;
  const bool v2 = state[0] < 0.0;
  t_slide = v2 ? state[1] : state[0];
  work = (v2 && comm->me == 0) ? state[2] : 0.0;
  t_step = update->ntimestep;
  if (comm->me == 0)
    utils::logmesg(lmp, "fix tribo/spring {}: sliding time t = {} restored from the restart file\n",
                   id, t_slide);
}

/* ----------------------------------------------------------------------
   the energy balance's quantities by name (compute tribo/energy): this rank's
   share, the sum over the ranks is the total (dim 0)
------------------------------------------------------------------------- */

void *FixTriboSpring::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, "work_in") == 0) return &work;
  if (strcmp(name, "energy_spring") == 0) return &local[0];
  if (strcmp(name, "energy_load") == 0) return &local[4];
  return nullptr;
}

/* ---------------------------------------------------------------------- */

void FixTriboSpring::grow_arrays(int nmax)
{
  memory->grow(fspring, nmax, 3, "tribo/spring:fspring");
  array_atom = fspring;
}

void FixTriboSpring::copy_arrays(int i, int j, int /*delflag*/)
{
  for (int a = 0; a < 3; ++a) fspring[j][a] = fspring[i][a];
}

int FixTriboSpring::pack_exchange(int i, double *buf)
{
  for (int a = 0; a < 3; ++a) buf[a] = fspring[i][a];
  return 3;
}

int FixTriboSpring::unpack_exchange(int nlocal, double *buf)
{
  for (int a = 0; a < 3; ++a) fspring[nlocal][a] = buf[a];
  return 3;
}

double FixTriboSpring::memory_usage()
{
  return (double) atom->nmax * 3 * sizeof(double);
}
