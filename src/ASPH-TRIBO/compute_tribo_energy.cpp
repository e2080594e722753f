/* ----------------------------------------------------------------------
   ASPH-TRIBO: compute tribo/energy; see compute_tribo_energy.h and
   doc/compute_tribo_energy.md.
------------------------------------------------------------------------- */

#include "compute_tribo_energy.h"

#include "atom.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "modify.h"
#include "update.h"

#include <cstring>

using namespace LAMMPS_NS;

static constexpr const char *USAGE = "compute ID group tribo/energy fix-ID ...";
static const char *const KNOWN[] = {"tribo/spring", "tribo/contact", "tribo/damp", "asph",
                                    "addforce"};

/* ---------------------------------------------------------------------- */

ComputeTriboEnergy::ComputeTriboEnergy(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg)
{
  if (narg < 4)
    error->all(FLERR, "compute tribo/energy: no fix IDs; usage: {}", USAGE);
  for (int iarg = 3; iarg < narg; ++iarg) {
    for (const auto &id : fix_ids)
      if (id == arg[iarg])
        error->all(FLERR, "compute tribo/energy: fix ID '{}' is given twice", id);
    fix_ids.emplace_back(arg[iarg]);
  }
  find_fixes();

  vector_flag = 1;
  size_vector = NVALUES;
  extvector = 1;
  vector = new double[NVALUES]();
}

ComputeTriboEnergy::~ComputeTriboEnergy()
{
  delete[] vector;
}

/* ----------------------------------------------------------------------
   every fix must exist and be of a style the balance knows
------------------------------------------------------------------------- */

void ComputeTriboEnergy::find_fixes()
{
  fixes.clear();
  for (const auto &id : fix_ids) {
    const int ifix = modify->find_fix(id);
    if (ifix < 0) error->all(FLERR, "compute tribo/energy: fix ID '{}' does not exist", id);
    Fix *fix = modify->fix[ifix];
    bool known = false;
    for (const char *style : KNOWN) known = known || strcmp(fix->style, style) == 0;
    if (!known)
      error->all(FLERR, "compute tribo/energy: fix '{}' is fix {}; the balance knows fix "
                 "tribo/spring, tribo/contact, tribo/damp, asph and addforce", id, fix->style);
    fixes.push_back(fix);
  }
}

void ComputeTriboEnergy::init()
{
  find_fixes();
}

/* ---------------------------------------------------------------------- */

void ComputeTriboEnergy::compute_vector()
{
  invoked_vector = update->ntimestep;
  find_fixes();    // the fixes may have been replaced since the last run's init

  double *v = vector;
  for (int k = 0; k < NVALUES; ++k) v[k] = 0.0;
  for (Fix *f : fixes) {
    if (!strcmp(f->style, "tribo/spring")) {
      v[0] += f->compute_vector(5);
      v[5] += f->compute_scalar();
      v[7] += f->compute_vector(6);
    } else if (!strcmp(f->style, "tribo/contact")) {
      v[6] += f->compute_scalar();
    } else if (!strcmp(f->style, "tribo/damp")) {
      v[1] += f->compute_scalar();
    } else if (!strcmp(f->style, "asph")) {
      v[2] += f->compute_vector(4);
      v[8] += f->compute_vector(5);
    } else {    // addforce: its scalar is the potential energy -x.F of the added force
      v[7] += f->compute_scalar();
    }
  }

  // kinetic and internal energy of the group
  double e[2] = {0.0, 0.0}, all[2];
  const int *mask = atom->mask, *type = atom->type;
  const double *rmass = atom->rmass, *mass = atom->mass, *u = atom->esph;
  double **vel = atom->v;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    const double m = rmass ? rmass[i] : mass[type[i]];
    e[0] += 0.5 * m * (vel[i][0] * vel[i][0] + vel[i][1] * vel[i][1] + vel[i][2] * vel[i][2]);
    if (u) e[1] += m * u[i];
  }
  MPI_Allreduce(e, all, 2, MPI_DOUBLE, MPI_SUM, world);
  v[3] = all[0] * force->mvv2e;
  v[4] = all[1] * force->mvv2e;
  v[9] = v[3] + v[4] + v[5] + v[6] + v[7] + v[1] + v[2] - v[0];
}
