/* ----------------------------------------------------------------------
   ASPH-TRIBO: compute tribo/friction; see compute_tribo_friction.h and
   doc/compute_tribo_friction.md.
------------------------------------------------------------------------- */

#include "compute_tribo_friction.h"

#include "tribo_math.h"

#include "atom.h"
#include "error.h"
#include "fix.h"
#include "modify.h"
#include "update.h"

#include <cstring>

using namespace LAMMPS_NS;
namespace tmath = asphtribo::tribo;

/* ---------------------------------------------------------------------- */

ComputeTriboFriction::ComputeTriboFriction(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), spring(nullptr), contact(nullptr)
{
  if (narg != 5)
    error->all(FLERR, "compute tribo/friction: expected 2 arguments after the style, got {}; "
               "usage: compute ID group tribo/friction spring-fix-ID contact-fix-ID", narg - 3);
  spring_id = arg[3];
  contact_id = arg[4];
  find(spring_id, "tribo/spring", "spring");
  find(contact_id, "tribo/contact", "contact");

  vector_flag = 1;
  size_vector = NVALUES;
  extvector = -1;
  extlist = new int[NVALUES]{1, 1, 0, 1, 1, 1, 1};    // mu is intensive
  vector = new double[NVALUES]();
}

ComputeTriboFriction::~ComputeTriboFriction()
{
  delete[] vector;
  delete[] extlist;
}

/* ----------------------------------------------------------------------
   the fix of that ID, which must be of that style
------------------------------------------------------------------------- */

Fix *ComputeTriboFriction::find(const std::string &fix_id, const char *style, const char *role)
{
  const int ifix = modify->find_fix(fix_id);
  if (ifix < 0)
    error->all(FLERR, "compute tribo/friction: {} fix ID '{}' does not exist", role, fix_id);
  Fix *fix = modify->fix[ifix];
  if (strcmp(fix->style, style) != 0)
    error->all(FLERR, "compute tribo/friction: {} fix '{}' is fix {}, not fix {}", role, fix_id,
               fix->style, style);
  return fix;
}

void ComputeTriboFriction::init()
{
  spring = find(spring_id, "tribo/spring", "spring");
  contact = find(contact_id, "tribo/contact", "contact");
}

/* ----------------------------------------------------------------------
   eq. 20-22 over the group, from the forces of the fixes' last post_force
------------------------------------------------------------------------- */

void ComputeTriboFriction::compute_vector()
{
  invoked_vector = update->ntimestep;
  init();    // the fixes may have been replaced since the last run's init

  double **fs = spring->array_atom, **fc = contact->array_atom;
  const int *mask = atom->mask;
  double part[4] = {0.0, 0.0, 0.0, 0.0};    // spring x, contact x, spring z, contact z
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    part[0] += fs[i][0];
    part[1] += fc[i][0];
    part[2] += fs[i][2];
    part[3] += fc[i][2];
  }
  double all[4];
  MPI_Allreduce(part, all, 4, MPI_DOUBLE, MPI_SUM, world);

  vector[0] = all[0] + all[1];
  vector[1] = all[2] + all[3];
  vector[2] = tmath::friction_coefficient(vector[0], vector[1]);
  vector[3] = all[0];
  vector[4] = all[1];
  vector[5] = all[2];
  vector[6] = all[3];
}
