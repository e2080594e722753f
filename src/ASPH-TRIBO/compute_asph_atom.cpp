/* ASPH-TRIBO: compute asph/atom; see compute_asph_atom.h and doc/compute_asph_atom.md. */

#include "compute_asph_atom.h"

#include "asph_args.h"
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
// eigenvalues this close (relative to the largest) count as equal: their eigenvectors
// are then not defined by G, and a fixed rule picks them (eigenframe())
static constexpr double EQUAL_EIGENVALUES = 1.0e-10;

namespace {

double semi_axis(double eta, double lambda)
{
  return lambda > 0.0 ? eta / lambda : 0.0;
}

// The normalised projection of the lab axis onto the plane P (projector) that is
// most nearly in it; the first such axis on a tie.
am::Vec3 best_lab_axis_in(const am::Mat3 &P)
{
  int a = 0;
  for (int b = 1; b < 3; ++b)
    if (P(b, b) > P(a, a)) a = b;
  return P.col(a).normalized();
}

/* ----------------------------------------------------------------------
   Eigenvalues lambda and a rotation R (columns = eigenvectors, det +1) of the
   symmetric S with S = R diag(lambda) R^T, R the eigenframe nearest the lab
   axes: lab axis a takes the eigenvector most nearly parallel to it (the largest
   |component| first), pointing to its positive side; if that frame is left-
   handed, the column least aligned with its axis is reversed. Equal eigenvalues
   (to EQUAL_EIGENVALUES): for two, the lab axis most nearly in their plane,
   projected on it, and its normal; for three, the lab axes. So G from asph_shape
   with zero angles gives R = I, and the result does not depend on the solver's
   choice inside an eigenspace.
------------------------------------------------------------------------- */

void eigenframe(const am::Mat3 &S, am::Vec3 &lambda, am::Mat3 &R)
{
  Eigen::SelfAdjointEigenSolver<am::Mat3> es(S);
  const am::Vec3 ev = es.eigenvalues();    // ascending
  am::Mat3 V = es.eigenvectors();
  const double tol = EQUAL_EIGENVALUES * std::max(std::fabs(ev(0)), std::fabs(ev(2)));
  const bool eq01 = ev(1) - ev(0) <= tol, eq12 = ev(2) - ev(1) <= tol;
  if (eq01 && eq12) {
    V.setIdentity();
  } else if (eq01 || eq12) {
    const int lone = eq01 ? 2 : 0, p = eq01 ? 0 : 1;    // V.col(p), V.col(p + 1) span the plane
    const am::Mat3 P = am::Mat3::Identity() - V.col(lone) * V.col(lone).transpose();
    V.col(p) = best_lab_axis_in(P);
    V.col(p + 1) = V.col(lone).cross(V.col(p));
  }

  // greedy assignment of eigenvectors (columns k of V) to lab axes (rows a)
  int axis_of[3] = {-1, -1, -1}, taken[3] = {0, 0, 0};
  for (int n = 0; n < 3; ++n) {
    int best_a = -1, best_k = -1;
    double best = -1.0;
    for (int a = 0; a < 3; ++a) {
      if (taken[a]) continue;
      for (int k = 0; k < 3; ++k)
        if (axis_of[k] < 0 && std::fabs(V(a, k)) > best) {
          best = std::fabs(V(a, k));
          best_a = a;
          best_k = k;
        }
    }
    axis_of[best_k] = best_a;
    taken[best_a] = 1;
  }
  for (int k = 0; k < 3; ++k) {
    const int a = axis_of[k];
    R.col(a) = V(a, k) < 0.0 ? am::Vec3(-V.col(k)) : am::Vec3(V.col(k));
    lambda(a) = ev(k);
  }
  if (R.determinant() < 0.0) {
    int a = 0;
    for (int b = 1; b < 3; ++b)
      if (std::fabs(R(b, b)) < std::fabs(R(a, a))) a = b;
    R.col(a) = -R.col(a);
  }
}

/* ----------------------------------------------------------------------
   R as a unit quaternion, q[0..3] = X Y Z W (Shoemake's order, OVITO's and
   Eigen's convention: R v = q v q*), with W >= 0 (q and -q are one rotation)
------------------------------------------------------------------------- */

void quaternion(const am::Mat3 &R, double *q)
{
  Eigen::Quaterniond quat(R);
  quat.normalize();
  double sign = quat.w() < 0.0 ? -1.0 : 1.0;
  if (quat.w() == 0.0) {    // 180 degrees: the first non-zero of X Y Z positive
    const double first = quat.x() != 0.0 ? quat.x() : (quat.y() != 0.0 ? quat.y() : quat.z());
    sign = first < 0.0 ? -1.0 : 1.0;
  }
  q[0] = sign * quat.x();
  q[1] = sign * quat.y();
  q[2] = sign * quat.z();
  q[3] = sign * quat.w();
}

}    // namespace

/* ---------------------------------------------------------------------- */

ComputeASPHAtom::ComputeASPHAtom(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), nmax(0), h_cr(H_CR_DEFAULT), h_cr_user(H_CR_DEFAULT),
    h_cr_given(0), scale(1.0), values(nullptr)
{
  if (!atom->style_match("asph"))
    error->all(FLERR, "compute asph/atom: requires atom_style asph, not '{}'", atom->atom_style);

  for (int iarg = 3; iarg < narg; iarg += 2) {
    const bool is_h_cr = strcmp(arg[iarg], "h_cr") == 0;
    if (!is_h_cr && strcmp(arg[iarg], "scale") != 0)
      error->all(FLERR, "compute asph/atom: unknown keyword '{}' (allowed: h_cr, scale)",
                 arg[iarg]);
    if (iarg + 1 >= narg)
      error->all(FLERR, "compute asph/atom: keyword '{}' needs a value", arg[iarg]);
    const char *text = arg[iarg + 1];
    const double value = asphtribo::args::finite_numeric(
        FLERR, lmp, std::string("compute asph/atom: ") + arg[iarg], text);
    if (is_h_cr) {
      if (!std::isfinite(value) || value < 1.0)
        error->all(FLERR, "compute asph/atom: h_cr = {} must be finite and >= 1", text);
      h_cr_user = value;
      h_cr_given = 1;
    } else {
      if (!std::isfinite(value) || value <= 0.0)
        error->all(FLERR, "compute asph/atom: scale = {} must be finite and > 0", text);
      scale = value;
    }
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
    am::Vec3 lambda;
    am::Mat3 R;
    eigenframe(am::symmetrize(G), lambda, R);
    for (int k = 0; k < 3; ++k) {
      out[19 + k] = semi_axis(1.0, lambda(k));
      out[23 + k] = semi_axis(scale, lambda(k));
    }
    std::sort(out + 19, out + 22, [](double a, double b) { return a > b; });
    out[22] = G.determinant();
    quaternion(R, out + 26);
  }
}

/* ---------------------------------------------------------------------- */

double ComputeASPHAtom::memory_usage()
{
  return (double) nmax * NCOLS * sizeof(double);
}
