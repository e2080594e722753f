/* ASPH-TRIBO: compute asph/atom; see compute_asph_atom.h and doc/compute_asph_atom.md. */

#include "compute_asph_atom.h"

#include "asph_math.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "pair.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

using namespace LAMMPS_NS;
namespace am = asphtribo::math;

static constexpr double H_CR_DEFAULT = 1.4;    // the paper's ideal-gas constant (sec. 2.1)

/* ---------------------------------------------------------------------- */

ComputeASPHAtom::ComputeASPHAtom(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), nmax(0), h_cr(H_CR_DEFAULT), h_cr_user(H_CR_DEFAULT),
    h_cr_given(0), values(nullptr)
{
  if (!atom->style_match("asph"))
    error->all(FLERR, "compute asph/atom: requires atom_style asph, not '{}'", atom->atom_style);

  for (int iarg = 3; iarg < narg; iarg += 2) {
    if (strcmp(arg[iarg], "h_cr") != 0)
      error->all(FLERR, "compute asph/atom: unknown keyword '{}' (allowed: h_cr)", arg[iarg]);
    if (iarg + 1 >= narg) error->all(FLERR, "compute asph/atom: keyword 'h_cr' needs a value");
    const char *text = arg[iarg + 1];
    char *end = nullptr;
    h_cr_user = strtod(text, &end);
    if (end == text || *end != '\0')
      error->all(FLERR, "compute asph/atom: h_cr = '{}' is not a number", text);
    if (!std::isfinite(h_cr_user) || h_cr_user < 1.0)
      error->all(FLERR, "compute asph/atom: h_cr = {} must be finite and >= 1", text);
    h_cr_given = 1;
  }
  h_cr = h_cr_user;

  peratom_flag = 1;
  size_peratom_cols = NCOLS;
}

/* ---------------------------------------------------------------------- */

ComputeASPHAtom::~ComputeASPHAtom()
{
  memory->destroy(values);
}

/* ----------------------------------------------------------------------
   p and c must be those the pair style uses: take h_cr from pair asph
   (also as a hybrid sub-style) when there is one, else the keyword
------------------------------------------------------------------------- */

void ComputeASPHAtom::init()
{
  h_cr = h_cr_user;
  Pair *pair = force->pair_match("^asph", 0);
  if (!pair) return;
  int dim = -1;
  const auto *ptr = (const double *) pair->extract("h_cr", dim);
  if (!ptr || dim != 0) {
    if (comm->me == 0)
      error->warning(FLERR, "compute asph/atom: pair asph does not report h_cr; using h_cr = {}",
                     h_cr_user);
    return;
  }
  h_cr = *ptr;
  if (h_cr_given && h_cr != h_cr_user && comm->me == 0)
    error->warning(FLERR, "compute asph/atom: using pair asph's h_cr = {}, not the keyword's {}",
                   h_cr, h_cr_user);
}

/* ---------------------------------------------------------------------- */

void ComputeASPHAtom::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  if (atom->nmax > nmax) {
    memory->destroy(values);
    nmax = atom->nmax;
    memory->create(values, nmax, NCOLS, "asph/atom:values");
    array_atom = values;
  }

  const int *mask = atom->mask;
  double **gmat = atom->smd_data_9, **stress = atom->smd_stress;
  const double *rho = atom->rho, *esph = atom->esph;
  for (int i = 0; i < atom->nlocal; ++i) {
    double *out = values[i];
    std::fill(out, out + NCOLS, 0.0);
    if (!(mask[i] & groupbit)) continue;

    std::copy(gmat[i], gmat[i] + 9, out);          // 1-9
    std::copy(stress[i], stress[i] + 6, out + 9);  // 10-15
    out[15] = rho[i];
    out[16] = esph[i];
    // eq. 13's p and c (doc/model.md, section 4): c = 0 at u = 0, and for an unset rho
    const double p = am::eos_pressure(h_cr, rho[i], esph[i]);
    out[17] = p;
    out[18] = rho[i] > 0.0 ? am::eos_sound_speed(h_cr, rho[i], p) : 0.0;

    // semi-axes of |G r| = 1 are 1/lambda_i of G's symmetric part; ascending
    // eigenvalues give descending semi-axes. 0 where lambda_i <= 0 (G unset or
    // not positive definite), so one bad atom does not make a reduce infinite.
    const am::Mat3 G = am::load_mat9(gmat[i]);
    Eigen::SelfAdjointEigenSolver<am::Mat3> es(am::symmetrize(G), Eigen::EigenvaluesOnly);
    for (int k = 0; k < 3; ++k) {
      const double lambda = es.eigenvalues()(k);
      out[19 + k] = lambda > 0.0 ? 1.0 / lambda : 0.0;
    }
    std::sort(out + 19, out + 22, [](double a, double b) { return a > b; });
    out[22] = G.determinant();
  }
}

/* ---------------------------------------------------------------------- */

double ComputeASPHAtom::memory_usage()
{
  return (double) nmax * NCOLS * sizeof(double);
}
