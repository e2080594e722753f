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


using namespace LAMMPS_NS;

static constexpr const char *USAGE = "compute ID group tribo/energy fix-ID ...";

namespace {
// the vector's elements (0-based) and the extract() names of the fixes' inputs to them
enum { W_IN, E_DAMP, Q_OUT, KE, U, U_SPR, U_CON, U_LOAD, Q_VISC, E_BAL };
struct NamedInput {
  const char *name;
  int element;
};
constexpr NamedInput INPUTS[] = {{"work_in", W_IN},         {"energy_removed", E_DAMP},
                                 {"heat_out", Q_OUT},       {"energy_spring", U_SPR},
                                 {"energy_contact", U_CON}, {"energy_load", U_LOAD},
                                 {"heat_visc", Q_VISC}};
}    // namespace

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
   every fix must exist and give the balance something: named inputs, or a
   potential energy
------------------------------------------------------------------------- */

void ComputeTriboEnergy::find_fixes()
{
  fixes.clear();
  inputs.assign(fix_ids.size() * NVALUES, nullptr);
  external.assign(fix_ids.size(), 0);
  for (size_t f = 0; f < fix_ids.size(); ++f) {
    const std::string &id = fix_ids[f];
    const int ifix = modify->find_fix(id);
    if (ifix < 0) error->all(FLERR, "compute tribo/energy: fix ID '{}' does not exist", id);
    Fix *fix = modify->fix[ifix];
    bool any = false;
    for (const NamedInput &in : INPUTS) {
      int dim = -1;
      const double *p = (const double *) fix->extract(in.name, dim);
      if (p && dim == 0) {
        inputs[f * NVALUES + in.element] = p;
        any = true;
      }
    }
    if (!any) {
      if (!fix->energy_global_flag || !fix->scalar_flag)
        error->all(FLERR, "compute tribo/energy: fix '{}' (fix {}) gives none of the balance's "
                   "quantities (work_in energy_removed heat_out energy_spring energy_contact "
                   "energy_load heat_visc) and has no potential energy", id, fix->style);
      external[f] = 1;
    }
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

  // each fix's named inputs summed over the ranks, then added fix by fix in the order given
  const size_t n = inputs.size();
  std::vector<double> local(n, 0.0), total(n, 0.0);
  for (size_t k = 0; k < n; ++k)
    if (inputs[k]) local[k] = *inputs[k];
  MPI_Allreduce(local.data(), total.data(), (int) n, MPI_DOUBLE, MPI_SUM, world);
  double *v = vector;
  for (int k = 0; k < NVALUES; ++k) v[k] = 0.0;
  for (size_t f = 0; f < fixes.size(); ++f) {
    if (external[f]) {    // e.g. fix addforce: its scalar is the potential energy -x.F
      v[U_LOAD] += fixes[f]->compute_scalar();
      continue;
    }
    for (int k = 0; k < NVALUES; ++k)
      if (inputs[f * NVALUES + k]) v[k] += total[f * NVALUES + k];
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
  v[KE] = all[0] * force->mvv2e;
  v[U] = all[1] * force->mvv2e;
  v[E_BAL] = v[KE] + v[U] + v[U_SPR] + v[U_CON] + v[U_LOAD] + v[E_DAMP] + v[Q_OUT] - v[W_IN];
}
