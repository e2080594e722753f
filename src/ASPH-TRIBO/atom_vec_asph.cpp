/* ASPH-TRIBO: atom style asph; see atom_vec_asph.h for the layout. */

#include "atom_vec_asph.h"

#include "asph_compat.h"
#include "asph_layout.h"
#include "atom.h"
#include "error.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

static_assert(asphtribo::layout::NG == 9 && asphtribo::layout::NS == 6,
              "atom_vec_asph.h: the carrier arrays' sizes");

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
  // G and S do not fit on that line (LAMMPS reads at most 255 characters of a
  // data-file line): they go into two fix property/atom sections (find_carrier).
  asphtribo::compat::set_fields(fields_grow, "rho drho esph desph vest x0 smd_data_9 smd_stress");
  asphtribo::compat::set_fields(fields_copy, "rho drho esph desph vest x0 smd_data_9 smd_stress");
  asphtribo::compat::set_fields(fields_comm, "rho esph vest smd_data_9 smd_stress");
  asphtribo::compat::set_fields(fields_comm_vel, "rho esph vest smd_data_9 smd_stress");
  asphtribo::compat::set_fields(fields_reverse, "drho desph");
  asphtribo::compat::set_fields(fields_border, "rho esph vest x0 smd_data_9 smd_stress");
  asphtribo::compat::set_fields(fields_border_vel, "rho esph vest x0 smd_data_9 smd_stress");
  asphtribo::compat::set_fields(fields_exchange, "rho esph vest x0 smd_data_9 smd_stress");
  asphtribo::compat::set_fields(fields_restart, "rho esph vest x0 smd_data_9 smd_stress");
  asphtribo::compat::set_fields(fields_create, "rho drho esph desph vest x0 smd_data_9 smd_stress");
  asphtribo::compat::set_fields(fields_data_atom, "id type rho esph x x0");
  asphtribo::compat::set_fields(fields_data_vel, "id v");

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

  // G unset (asph_shape, or the data file's G section at init(), sets it), S = 0
  for (int k = 0; k < asphtribo::layout::NG; ++k) gmat[i][k] = 0.0;
  for (int k = 0; k < asphtribo::layout::NS; ++k) stress[i][k] = 0.0;
  drho[i] = desph[i] = 0.0;
  for (int k = 0; k < 3; ++k) vest[i][k] = 0.0;
}

/* ----------------------------------------------------------------------
   data files: the custom vectors d_asph_G11 ... d_asph_G33 (row-major) and
   d_asph_Sxx d_asph_Syy d_asph_Szz d_asph_Sxy d_asph_Sxz d_asph_Syz, defined by
   two fix property/atom (each section fits on a 255-character line)
------------------------------------------------------------------------- */

namespace {
const char *const kCarrierG[asphtribo::layout::NG] = {
    "asph_G11", "asph_G12", "asph_G13", "asph_G21", "asph_G22",
    "asph_G23", "asph_G31", "asph_G32", "asph_G33"};
const char *const kCarrierS[asphtribo::layout::NS] = {"asph_Sxx", "asph_Syy", "asph_Szz",
                                                      "asph_Sxy", "asph_Sxz", "asph_Syz"};
}    // namespace

bool AtomVecASPH::find_carrier(double *g[], double *s[])
{
  int nfound = 0;
  auto find = [&](const char *name) -> double * {
    int flag = -1, cols = -1;
    const int index = atom->find_custom(name, flag, cols);
    if (index < 0) return nullptr;
    if (flag != 1 || cols != 0)
      error->all(FLERR, "atom_style asph: custom per-atom property {} must be a double vector "
                 "(d_{} of fix property/atom)", name, name);
    ++nfound;
    return atom->dvector[index];
  };
  for (int k = 0; k < asphtribo::layout::NG; ++k) g[k] = find(kCarrierG[k]);
  for (int k = 0; k < asphtribo::layout::NS; ++k) s[k] = find(kCarrierS[k]);
  if (nfound == 0) return false;
  if (nfound != asphtribo::layout::NG + asphtribo::layout::NS)
    error->all(FLERR, "atom_style asph: {} of the 15 custom vectors d_asph_G11 ... d_asph_Syz "
               "are defined; define all 15 (doc/atom_style_asph.md) or none", nfound);
  return true;
}

/* ----------------------------------------------------------------------
   write_data packs the atoms before it writes the fixes' sections: fill the
   carrier from G and S then (pointers refreshed at the first atom)
------------------------------------------------------------------------- */

void AtomVecASPH::pack_data_pre(int i)
{
  if (i == 0) have_carrier = find_carrier(carrier_g, carrier_s);
  if (!have_carrier) return;
  for (int k = 0; k < asphtribo::layout::NG; ++k) carrier_g[k][i] = gmat[i][k];
  for (int k = 0; k < asphtribo::layout::NS; ++k) carrier_s[k][i] = stress[i][k];
}

#if ASPHTRIBO_LAMMPS_2022
/* ----------------------------------------------------------------------
   the Atoms section, every double in the shortest form that reads back to it.
   LAMMPS 2022+ writes per-atom scalars (here rho and u) with 16 significant
   digits ({:.16}), which do not always give back the same double; 2021 wrote {}.
   Columns (fields_data_atom + image flags): id type rho u x y z x0 y0 z0 ix iy iz
------------------------------------------------------------------------- */

void AtomVecASPH::write_data(FILE *fp, int n, double **buf)
{
  // types written as labels (write_data ... types labels): LAMMPS' own writer
  if (atom->types_style == Atom::LABELS) {
    AtomVec::write_data(fp, n, buf);
    return;
  }
  for (int i = 0; i < n; i++) {
    const double *b = buf[i];
    utils::print(fp, "{} {}", ubuf(b[0]).i, ubuf(b[1]).i);
    for (int k = 2; k < 10; ++k) utils::print(fp, " {}", b[k]);
    utils::print(fp, " {} {} {}\n", ubuf(b[10]).i, ubuf(b[11]).i, ubuf(b[12]).i);
  }
}
#endif

/* ----------------------------------------------------------------------
   after read_data: an atom whose G is unset (all 0, as data_atom_post leaves
   it) takes G and S from the carrier, if that holds a G; asph_shape's G wins
------------------------------------------------------------------------- */

void AtomVecASPH::init()
{
  AtomVec::init();
  // AtomVec packs x and v (comm) or x, tag, type, mask and v (border) atom by atom,
  // then each field for all atoms
  vest_comm_at = vest_at(mcomm_vel, ncomm_vel, 6);
  vest_border_at = vest_at(mborder_vel, nborder_vel, 9);
  have_carrier = find_carrier(carrier_g, carrier_s);
  if (!have_carrier) return;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!asphtribo::layout::is_unset_G(gmat[i])) continue;
    double g[asphtribo::layout::NG];
    for (int k = 0; k < asphtribo::layout::NG; ++k) g[k] = carrier_g[k][i];
    if (asphtribo::layout::is_unset_G(g)) continue;
    for (int k = 0; k < asphtribo::layout::NG; ++k) gmat[i][k] = g[k];
    for (int k = 0; k < asphtribo::layout::NS; ++k) stress[i][k] = carrier_s[k][i];
  }
}

/* ----------------------------------------------------------------------
   names for compute property/atom
------------------------------------------------------------------------- */

int AtomVecASPH::property_atom(asphtribo::compat::PropertyName arg)
{
  const char *name = &arg[0];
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

/* ----------------------------------------------------------------------
   remap v (fix deform): AtomVec adds the box's velocity h_rate to v of a ghost
   that is an image across a periodic boundary; vest, the full-step velocity
   that pair_style asph uses, gets the same shift
------------------------------------------------------------------------- */

int AtomVecASPH::vest_at(const Method &m, int nfield, int start) const
{
  int at = start;
  for (int k = 0; k < nfield; ++k) {
    if (m.pdata[k] == (void *) &atom->vest) return at;
    if (m.cols[k] < 0) break;
    at += m.cols[k] == 0 ? 1 : m.cols[k];
  }
  error->all(FLERR, "atom_style asph: vest not found in the communication fields");
  return -1;
}

void AtomVecASPH::shift_vest(int n, const int *list, double *at, const int *pbc) const
{
  const double dv[3] = {pbc[0] * h_rate[0] + pbc[5] * h_rate[5] + pbc[4] * h_rate[4],
                        pbc[1] * h_rate[1] + pbc[3] * h_rate[3], pbc[2] * h_rate[2]};
  const int *mask = atom->mask;
  for (int i = 0; i < n; ++i)
    if (mask[list[i]] & deform_groupbit)
      for (int k = 0; k < 3; ++k) at[3 * i + k] += dv[k];
}

int AtomVecASPH::pack_comm_vel(int n, int *list, double *buf, int pbc_flag, int *pbc)
{
  const int m = AtomVec::pack_comm_vel(n, list, buf, pbc_flag, pbc);
  if (pbc_flag && deform_vremap && !vest_relative)
    shift_vest(n, list, buf + (size_t) vest_comm_at * n, pbc);
  return m;
}

int AtomVecASPH::pack_border_vel(int n, int *list, double *buf, int pbc_flag, int *pbc)
{
  const int m = AtomVec::pack_border_vel(n, list, buf, pbc_flag, pbc);
  if (pbc_flag && deform_vremap && !vest_relative)
    shift_vest(n, list, buf + (size_t) vest_border_at * n, pbc);
  return m;
}
