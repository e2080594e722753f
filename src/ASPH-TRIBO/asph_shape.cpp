/* ASPH-TRIBO: command asph_shape; see asph_shape.h and doc/asph_shape.md. */

#include "asph_shape.h"

#include "asph_args.h"
#include "asph_compat.h"
#include "asph_math.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "utils.h"

#include <cmath>
#include <cstring>
#include <string>

using namespace LAMMPS_NS;
namespace am = asphtribo::math;

// a finite number (LAMMPS' utils::numeric), or an error naming the command, the
// quantity and the text
double ASPHShape::number(const char *what, const char *str)
{
  return asphtribo::args::finite_numeric(FLERR, lmp, std::string("asph_shape: ") + what, str);
}

/* ---------------------------------------------------------------------- */

void ASPHShape::command(int narg, char **arg)
{
  if (narg < 7)
    error->all(FLERR,
               "asph_shape: expected group-ID G11 G22 G33 phi psi theta [rho value] [u value] "
               "[x0 yes|no], got {} argument(s)",
               narg);
  if (!domain->box_exist)
    error->all(FLERR, "asph_shape: the simulation box must exist first (create_box or read_data)");
  if (!atom->style_match("asph"))
    error->all(FLERR, "asph_shape: requires atom_style asph, not '{}'", atom->atom_style);

  const int igroup = group->find(arg[0]);
  if (igroup < 0) error->all(FLERR, "asph_shape: group ID '{}' does not exist", arg[0]);
  const int groupbit = group->bitmask[igroup];

  // principal values of G in the kernel frame (eq. 7), 1/length, and the
  // orientation (phi, psi, theta) in degrees, the paper's tuple order (eq. 8-9)
  static const char *const names[6] = {"G11", "G22", "G33", "phi", "psi", "theta"};
  double val[6];
  for (int k = 0; k < 6; ++k) val[k] = number(names[k], arg[k + 1]);
  for (int k = 0; k < 3; ++k)
    if (val[k] <= 0.0)
      error->all(FLERR, "asph_shape: {} = {} must be > 0 (1/length)", names[k], arg[k + 1]);

  bool set_rho = false, set_u = false, set_x0 = false;
  double rho_value = 0.0, u_value = 0.0;
  for (int iarg = 7; iarg < narg; iarg += 2) {
    const char *key = arg[iarg];
    if (strcmp(key, "rho") && strcmp(key, "u") && strcmp(key, "x0"))
      error->all(FLERR, "asph_shape: unknown keyword '{}' (allowed: rho, u, x0)", key);
    if (iarg + 1 >= narg) error->all(FLERR, "asph_shape: keyword '{}' needs a value", key);
    const char *text = arg[iarg + 1];
    if (!strcmp(key, "rho")) {
      rho_value = number("rho", text);
      if (rho_value <= 0.0) error->all(FLERR, "asph_shape: rho = {} must be > 0", text);
      set_rho = true;
    } else if (!strcmp(key, "u")) {
      u_value = number("u", text);
      if (u_value < 0.0) error->all(FLERR, "asph_shape: u = {} must be >= 0", text);
      set_u = true;
    } else {
      set_x0 = asphtribo::compat::logical(FLERR, text, lmp);
    }
  }

  // eq. 8 with T of eq. 9 as corrected in doc/model.md section 7 (element (3,1))
  const am::Mat3 G = am::shape_G(val[0], val[1], val[2], val[3], val[4], val[5]);
  double g9[9];
  am::store_mat9(G, g9);

  double **gmat = atom->smd_data_9;
  double **x = atom->x, **x0 = atom->x0;
  double *rho = atom->rho, *esph = atom->esph;
  const imageint *image = atom->image;
  const int *mask = atom->mask;
  bigint nlocal_set = 0, nlocal_norho = 0;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    for (int k = 0; k < 9; ++k) gmat[i][k] = g9[k];
    if (set_rho) rho[i] = rho_value;
    if (set_u) esph[i] = u_value;
    if (set_x0) domain->unmap(x[i], image[i], x0[i]);
    if (rho[i] <= 0.0) ++nlocal_norho;
    ++nlocal_set;
  }
  bigint local[2] = {nlocal_set, nlocal_norho}, total[2];
  MPI_Allreduce(local, total, 2, MPI_LMP_BIGINT, MPI_SUM, world);

  // an empty group is legal (e.g. a region that holds no atom in this geometry)
  if (total[0] == 0) {
    if (comm->me == 0) error->warning(FLERR, "asph_shape: group '{}' has no atoms", arg[0]);
    return;
  }
  if (total[1] > 0 && comm->me == 0)
    error->warning(FLERR,
                   "asph_shape: {} atom(s) of group '{}' have rho <= 0; set it with the rho "
                   "keyword, 'set ... sph/rho' or the data file",
                   total[1], arg[0]);

  if (comm->me != 0) return;
  std::string msg = fmt::format(
      "asph_shape: G set on {} atom(s) of group {} from (G11 G22 G33 phi psi theta) = "
      "({} {} {} {} {} {})\n  G = [",
      total[0], arg[0], arg[1], arg[2], arg[3], arg[4], arg[5], arg[6]);
  for (int a = 0; a < 3; ++a)
    msg += fmt::format("{}{:.10g} {:.10g} {:.10g}", a ? "; " : " ", G(a, 0), G(a, 1), G(a, 2));
  // the real-space ellipsoid |G r| = 1 has semi-axes 1/lambda_i(G); the pair
  // style's truncated kernel reaches eta_cut times the largest (doc/model.md section 2)
  msg += fmt::format(" ] (1/length)\n  largest kernel semi-axis 1/lambda_min(G) = {:.10g} "
                     "(length; the truncated kernel reaches eta_cut times this)\n",
                     am::cutoff_semi_axis(G, 1.0));
  if (set_rho || set_u || set_x0)
    msg += fmt::format("  also set:{}{}{}\n", set_rho ? fmt::format(" rho = {}", rho_value) : "",
                       set_u ? fmt::format(" u = {}", u_value) : "",
                       set_x0 ? " x0 = current unwrapped position" : "");
  utils::logmesg(lmp, msg);
}
