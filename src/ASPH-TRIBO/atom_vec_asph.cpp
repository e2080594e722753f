/* ASPH-TRIBO: atom style asph; see atom_vec_asph.h for the layout. */

#include "atom_vec_asph.h"

#include "asph_layout.h"
#include "atom.h"
#include "error.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

/* ---------------------------------------------------------------------- */

AtomVecASPH::AtomVecASPH(LAMMPS *lmp) : AtomVec(lmp)
{
  molecular = Atom::ATOMIC;
  mass_type = PER_TYPE;
  forceclearflag = 1;

  atom->rho_flag = 1;
  atom->esph_flag = 1;
  atom->vest_flag = 1;
  atom->x0_flag = 1;
  atom->smd_data_9_flag = 1;
  atom->smd_stress_flag = 1;

  // the core registers these two arrays with one column; ASPH needs 9 and 6
  atom->add_peratom_change_columns("smd_data_9", asphtribo::layout::NG);
  atom->add_peratom_change_columns("smd_stress", asphtribo::layout::NS);

  // fields_data_atom must match the Atoms section of data files:
  //   id type rho u x y z x0 y0 z0
  // G and S are not in data files: LAMMPS 29Sep2021 reads at most 255
  // characters of a data-file line, too few for 15 more doubles written exactly.
  // Restart files carry them (exactly); after read_data, set G with asph_shape.
  fields_grow = (char *) "rho drho esph desph vest x0 smd_data_9 smd_stress";
  fields_copy = (char *) "rho drho esph desph vest x0 smd_data_9 smd_stress";
  fields_comm = (char *) "rho esph vest smd_data_9 smd_stress";
  fields_comm_vel = (char *) "rho esph vest smd_data_9 smd_stress";
  fields_reverse = (char *) "drho desph";
  fields_border = (char *) "rho esph vest x0 smd_data_9 smd_stress";
  fields_border_vel = (char *) "rho esph vest x0 smd_data_9 smd_stress";
  fields_exchange = (char *) "rho esph vest x0 smd_data_9 smd_stress";
  fields_restart = (char *) "rho esph vest x0 smd_data_9 smd_stress";
  fields_create = (char *) "rho drho esph desph vest x0 smd_data_9 smd_stress";
  fields_data_atom = (char *) "id type rho esph x x0";
  fields_data_vel = (char *) "id v";

  setup_fields();
}

/* ---------------------------------------------------------------------- */

void AtomVecASPH::process_args(int narg, char **arg)
{
  if (narg > 0)
    error->all(FLERR, "Illegal atom_style asph command: it takes no arguments, got '{}'",
               arg[0]);
}

/* ---------------------------------------------------------------------- */

void AtomVecASPH::grow_pointers()
{
  rho = atom->rho;
  drho = atom->drho;
  esph = atom->esph;
  desph = atom->desph;
  x0 = atom->x0;
  vest = atom->vest;
  gmat = atom->smd_data_9;
  stress = atom->smd_stress;
}

/* ----------------------------------------------------------------------
   rates are accumulated from zero each step, ghosts included
------------------------------------------------------------------------- */

void AtomVecASPH::force_clear(int n, size_t nbytes)
{
  memset(&drho[n], 0, nbytes);
  memset(&desph[n], 0, nbytes);
}

/* ----------------------------------------------------------------------
   create_atoms: rho = u = 0, G = 0 (unset until asph_shape), S = 0,
   x0 = the position it is created at
------------------------------------------------------------------------- */

void AtomVecASPH::create_atom_post(int i)
{
  for (int k = 0; k < 3; ++k) {
    x0[i][k] = atom->x[i][k];
    vest[i][k] = 0.0;
  }
}

/* ----------------------------------------------------------------------
   check what AtomVec::data_atom() unpacked: rho > 0, u >= 0, finite numbers
------------------------------------------------------------------------- */

void AtomVecASPH::data_atom_post(int i)
{
  const tagint id = atom->tag[i];
  auto bad = [&](const char *what, double value, const char *allowed) {
    error->one(FLERR, "Atoms section of data file for atom_style asph: atom {} has {} = {} ({})",
               id, what, value, allowed);
  };
  if (!std::isfinite(rho[i]) || rho[i] <= 0.0) bad("rho", rho[i], "must be > 0");
  if (!std::isfinite(esph[i]) || esph[i] < 0.0) bad("u", esph[i], "must be >= 0");
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(x0[i][k])) bad("an x0 component", x0[i][k], "must be finite");

  // not in the data file: G unset (asph_shape sets it), S = 0
  for (int k = 0; k < asphtribo::layout::NG; ++k) gmat[i][k] = 0.0;
  for (int k = 0; k < asphtribo::layout::NS; ++k) stress[i][k] = 0.0;
  drho[i] = desph[i] = 0.0;
  for (int k = 0; k < 3; ++k) vest[i][k] = 0.0;
}

/* ----------------------------------------------------------------------
   names for compute property/atom
------------------------------------------------------------------------- */

int AtomVecASPH::property_atom(char *name)
{
  if (strcmp(name, "rho") == 0) return 0;
  if (strcmp(name, "drho") == 0) return 1;
  if (strcmp(name, "u") == 0 || strcmp(name, "esph") == 0) return 2;
  if (strcmp(name, "du") == 0 || strcmp(name, "desph") == 0) return 3;
  return -1;
}

void AtomVecASPH::pack_property_atom(int index, double *buf, int nvalues, int groupbit)
{
  const double *src[] = {rho, drho, esph, desph};
  const int *mask = atom->mask;
  for (int i = 0, n = 0; i < atom->nlocal; ++i, n += nvalues)
    buf[n] = (mask[i] & groupbit) ? src[index][i] : 0.0;
}
