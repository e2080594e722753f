/* ----------------------------------------------------------------------
   ASPH-TRIBO: fix tribo/damp; see fix_tribo_damp.h and doc/fix_tribo_damp.md.

   Where in the step (velocity Verlet):
     initial_integrate (fix nve / fix asph)   half kick, drift
     force computation, post_force            `force` mode adds -m gamma (v - V)
     final_integrate   (fix nve / fix asph)   second half kick
     end_of_step                              `exact` mode: v <- V + (v - V) e^{-gamma dt}
   end_of_step runs after every fix's final_integrate, whatever the order in
   which the fixes were defined; the dt it uses is recorded in post_integrate.
------------------------------------------------------------------------- */

#include "fix_tribo_damp.h"

#include "asph_args.h"
#include "tribo_math.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "update.h"

#include <cmath>
#include <cstring>
#include <string>

using namespace LAMMPS_NS;
using namespace FixConst;
namespace tmath = asphtribo::tribo;

static constexpr const char *USAGE =
    "fix ID group tribo/damp gamma Vx Vy Vz [integrate exact|force] [components xyz|xy|xz|yz|x|y|z]";

/* ---------------------------------------------------------------------- */

FixTriboDamp::FixTriboDamp(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), gamma(0.0), vref{0.0, 0.0, 0.0}, on{1, 1, 1}, exact(1), eremoved(0.0),
    warned(0), dt_step(0.0)
{
  if (narg < 7) error->all(FLERR, "fix tribo/damp: too few arguments; usage: {}", USAGE);

  using asphtribo::args::finite_numeric;
  gamma = finite_numeric(FLERR, lmp, "fix tribo/damp: gamma", arg[3]);
  if (!(gamma > 0.0)) error->all(FLERR, "fix tribo/damp: gamma = {} must be > 0", arg[3]);
  const char *vname[3] = {"Vx", "Vy", "Vz"};
  for (int a = 0; a < 3; ++a)
    vref[a] = finite_numeric(FLERR, lmp, std::string("fix tribo/damp: ") + vname[a], arg[4 + a]);

  for (int iarg = 7; iarg < narg; iarg += 2) {
    const std::string key = arg[iarg];
    if (key != "integrate" && key != "components")
      error->all(FLERR, "fix tribo/damp: unknown keyword '{}' (known: integrate components)", key);
    if (iarg + 1 >= narg) error->all(FLERR, "fix tribo/damp: keyword {} needs a value", key);
    const std::string value = arg[iarg + 1];
    if (key == "integrate") {
      if (value == "exact")
        exact = 1;
      else if (value == "force")
        exact = 0;
      else
        error->all(FLERR, "fix tribo/damp: integrate = '{}' must be exact or force", value);
    } else {
      const bool ok = value == "xyz" || value == "xy" || value == "xz" || value == "yz" ||
          value == "x" || value == "y" || value == "z";
      if (!ok)
        error->all(FLERR, "fix tribo/damp: components = '{}' must be one of xyz xy xz yz x y z",
                   value);
      for (int a = 0; a < 3; ++a) on[a] = value.find("xyz"[a]) != std::string::npos;
    }
  }

  scalar_flag = 1;    // energy removed, cumulative
  extscalar = 1;
  global_freq = 1;
  ecouple_flag = 1;    // thermo ecouple/econserve: etotal + removed energy is conserved
  restart_global = 1;
  nevery = 1;
}

int FixTriboDamp::setmask()
{
  return exact ? POST_INTEGRATE | END_OF_STEP : POST_FORCE;
}

/* ---------------------------------------------------------------------- */

void FixTriboDamp::init()
{
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "fix tribo/damp does not support run_style respa");
  warned = 0;
}

void FixTriboDamp::setup(int vflag)
{
  if (!exact) post_force(vflag);
}

/* ----------------------------------------------------------------------
   exact mode: remember the step's dt before any end_of_step can change it
   (fix dt/reset, fix asph cfl reset update->dt there for the next step)
------------------------------------------------------------------------- */

void FixTriboDamp::post_integrate()
{
  dt_step = update->dt;
}

/* ----------------------------------------------------------------------
   explicit mode: the per-step factor on v - V is 1 - gamma dt (tribo_math.h)
------------------------------------------------------------------------- */

void FixTriboDamp::check_step()
{
  const double gdt = gamma * update->dt;
  if (gdt >= tmath::DAMP_FORCE_STABLE)
    error->all(FLERR, "fix tribo/damp integrate force: gamma*dt = {} >= {} is unstable (the "
               "velocity error grows by |1 - gamma dt| per step); use integrate exact or a time "
               "step < {}", gdt, tmath::DAMP_FORCE_STABLE, tmath::DAMP_FORCE_STABLE / gamma);
  if (gdt > tmath::DAMP_FORCE_MONOTONE && !warned) {
    warned = 1;
    if (comm->me == 0)
      error->warning(FLERR, "fix tribo/damp integrate force: gamma*dt = {} > {}: the damped "
                     "velocity overshoots and the decay rate is wrong; use integrate exact or a "
                     "time step < {}", gdt, tmath::DAMP_FORCE_MONOTONE,
                     tmath::DAMP_FORCE_MONOTONE / gamma);
  }
}

/* ----------------------------------------------------------------------
   integrate force: F = -m gamma (v - V) from the current (half-step)
   velocity; the energy removed is -F.v dt per step (rectangle rule)
------------------------------------------------------------------------- */

void FixTriboDamp::post_force(int /*vflag*/)
{
  check_step();
  double **v = atom->v, **f = atom->f;
  const double *rmass = atom->rmass, *mass = atom->mass;
  const int *type = atom->type, *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double to_force = 1.0 / force->ftm2v;    // mass * velocity / time -> force

  double power = 0.0;
  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    const double m = rmass ? rmass[i] : mass[type[i]];
    for (int a = 0; a < 3; ++a) {
      if (!on[a]) continue;
      const double fd = tmath::damp_force(m, gamma, v[i][a], vref[a]) * to_force;
      f[i][a] += fd;
      power += fd * v[i][a];
    }
  }
  if (update->setupflag == 0) eremoved -= power * update->dt;
}

/* ----------------------------------------------------------------------
   integrate exact: eq. 17 alone, dv/dt = -gamma (v - V), solved over the
   step; the energy removed is the kinetic energy it takes away
------------------------------------------------------------------------- */

void FixTriboDamp::end_of_step()
{
  double **v = atom->v;
  const double *rmass = atom->rmass, *mass = atom->mass;
  const int *type = atom->type, *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double decay = std::exp(-gamma * dt_step);

  double de = 0.0;
  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    const double m = rmass ? rmass[i] : mass[type[i]];
    for (int a = 0; a < 3; ++a) {
      if (!on[a]) continue;
      const double vnew = tmath::damp_exact(v[i][a], vref[a], decay);
      de += 0.5 * m * (v[i][a] * v[i][a] - vnew * vnew);
      v[i][a] = vnew;
    }
  }
  eremoved += de * force->mvv2e;
}

/* ---------------------------------------------------------------------- */

double FixTriboDamp::compute_scalar()
{
  double all = 0.0;
  MPI_Allreduce(&eremoved, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all;
}

/* ----------------------------------------------------------------------
   restart: the cumulative energy removed (on rank 0 after reading)
------------------------------------------------------------------------- */

void FixTriboDamp::write_restart(FILE *fp)
{
  const double all = compute_scalar();    // collective: every rank is here
  if (comm->me != 0) return;
  const int size = sizeof(double);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(&all, sizeof(double), 1, fp);
}

void FixTriboDamp::restart(char *buf)
{
  eremoved = comm->me == 0 ? ((double *) buf)[0] : 0.0;
}

// the energy balance's quantity by name (compute tribo/energy): this rank's share
void *FixTriboDamp::extract(const char *name, int &dim)
{
  dim = 0;
  return strcmp(name, "energy_removed") == 0 ? &eremoved : nullptr;
}
