/* ----------------------------------------------------------------------
   ASPH-TRIBO: fix tribo/contact; see fix_tribo_contact.h and
   doc/fix_tribo_contact.md.

   Parallel scheme: a full neighbour list lists every pair (i, j) under both
   of its atoms, on the ranks that own them (j may be a ghost). Each owned
   atom in either group sums the eq. 19 force from its partners in the other
   group onto itself only. F_j = -F_i follows because the same expression is
   evaluated with del -> -del. Energy and virial are tallied half per side.
------------------------------------------------------------------------- */

#include "fix_tribo_contact.h"

#include "asph_args.h"
#include "asph_compat.h"
#include "tribo_math.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "pair.h"
#include "group.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;
namespace tmath = asphtribo::tribo;

static constexpr const char *USAGE = "fix ID group tribo/contact group2-ID Kx Ky Kz rcut";

/* ---------------------------------------------------------------------- */

FixTriboContact::FixTriboContact(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), group2bit(0), kc{0.0, 0.0, 0.0}, rcut(0.0), list(nullptr), warned_delay(0),
    local{0.0, 0.0, 0.0, 0.0, 0.0}, total{0.0, 0.0, 0.0, 0.0, 0.0}, reduced(0),
    fcontact(nullptr)
{
  if (narg != 8)
    error->all(FLERR, "fix tribo/contact: expected 5 arguments after the style, got {}; "
               "usage: {}", narg - 3, USAGE);

  group2 = arg[3];
  if (group->find(group2) < 0)
    error->all(FLERR, "fix tribo/contact: group2 '{}' does not exist", group2);

  using asphtribo::args::finite_numeric;
  const char *kname[3] = {"Kx", "Ky", "Kz"};
  for (int a = 0; a < 3; ++a) {
    kc[a] = finite_numeric(FLERR, lmp, std::string("fix tribo/contact: ") + kname[a], arg[4 + a]);
    if (kc[a] < 0.0)
      error->all(FLERR, "fix tribo/contact: {} = {} must be >= 0", kname[a], arg[4 + a]);
  }
  if (kc[0] == 0.0 && kc[1] == 0.0 && kc[2] == 0.0)
    error->all(FLERR, "fix tribo/contact: Kx, Ky, Kz are all 0 (no contact force)");
  rcut = finite_numeric(FLERR, lmp, "fix tribo/contact: rcut", arg[7]);
  if (!(rcut > 0.0)) error->all(FLERR, "fix tribo/contact: rcut = {} must be > 0", arg[7]);

  scalar_flag = 1;    // contact energy
  extscalar = 1;
  vector_flag = 1;    // total contact force on group (x, y, z), number of contact pairs
  size_vector = 4;
  extvector = 1;
  global_freq = 1;
  peratom_flag = 1;    // contact force on each atom of either group
  size_peratom_cols = 3;
  peratom_freq = 1;
  energy_global_flag = 1;
  virial_global_flag = virial_peratom_flag = 1;

  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  for (int i = 0; i < atom->nmax; ++i) fcontact[i][0] = fcontact[i][1] = fcontact[i][2] = 0.0;
}

FixTriboContact::~FixTriboContact()
{
  atom->delete_callback(id, Atom::GROW);
  memory->destroy(fcontact);
}

int FixTriboContact::setmask()
{
  return POST_FORCE;
}

/* ----------------------------------------------------------------------
   the groups must exist, have atoms, and not share any
------------------------------------------------------------------------- */

void FixTriboContact::init()
{
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "fix tribo/contact does not support run_style respa");

  const int igroup2 = group->find(group2);
  if (igroup2 < 0) error->all(FLERR, "fix tribo/contact: group2 '{}' does not exist", group2);
  group2bit = group->bitmask[igroup2];
  if (group->count(igroup) == 0)
    error->all(FLERR, "fix tribo/contact: group {} has no atoms", group->names[igroup]);
  if (group->count(igroup2) == 0)
    error->all(FLERR, "fix tribo/contact: group2 {} has no atoms", group2);

  bigint nboth = 0;
  tagint first = MAXTAGINT;
  for (int i = 0; i < atom->nlocal; ++i)
    if ((atom->mask[i] & groupbit) && (atom->mask[i] & group2bit)) {
      ++nboth;
      first = MIN(first, atom->tag[i]);
    }
  bigint nboth_all;
  tagint first_all;
  MPI_Allreduce(&nboth, &nboth_all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  MPI_Allreduce(&first, &first_all, 1, MPI_LMP_TAGINT, MPI_MIN, world);
  if (nboth_all > 0)
    error->all(FLERR, "fix tribo/contact: groups {} and {} overlap: {} atoms are in both "
               "(the first has ID {})", group->names[igroup], group2, nboth_all, first_all);

  // the list reaches rcut + skin only if ghost atoms do (checked here, before LAMMPS
  // 2022+'s own, terser check of the same in Neighbor::init); force->init() has set
  // the pair's cutforce, from which Neighbor takes its cutoff + skin
  const double cutpair = force->pair ? force->pair->cutforce : 0.0;
  const double cutghost = MAX(cutpair > 0.0 ? cutpair + neighbor->skin : 0.0, comm->cutghostuser);
  const double need = rcut + neighbor->skin;
  if (need > cutghost)
    error->all(FLERR, "fix tribo/contact: rcut + skin = {} exceeds the ghost-atom cutoff {} "
               "(pair cutoff + skin, or comm_modify cutoff); use comm_modify cutoff {} or more",
               need, cutghost, need);

  asphtribo::compat::request_full_list_fix(neighbor, this, instance_me, rcut);
}

void FixTriboContact::init_list(int /*id*/, NeighList *ptr)
{
  list = ptr;
}

/* ----------------------------------------------------------------------
   the forces of the set-up
------------------------------------------------------------------------- */

void FixTriboContact::setup(int vflag)
{
  // contacts form between bodies in relative motion: a list kept `delay` steps
  // misses pairs once they move more than skin/2 in that time
  if ((neighbor->delay > 0 || neighbor->every > 1) && !warned_delay++ && comm->me == 0)
    error->warning(FLERR, "fix tribo/contact: neighbour lists are rebuilt at most every {} "
                   "steps (neigh_modify delay {} every {}): a slider that moves more than "
                   "skin/2 = {} in that time misses contacts; neigh_modify delay 0 every 1 "
                   "check yes is safe", MAX(neighbor->delay, neighbor->every), neighbor->delay,
                   neighbor->every, 0.5 * neighbor->skin);
  post_force(vflag);
}

/* ---------------------------------------------------------------------- */

void FixTriboContact::post_force(int vflag)
{
  double **x = atom->x, **f = atom->f;
  const int *mask = atom->mask;
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const double rcutsq = rcut * rcut;

  v_init(vflag);
  local[0] = local[1] = local[2] = local[3] = local[4] = 0.0;
  reduced = 0;
  for (int i = 0; i < nlocal; ++i) fcontact[i][0] = fcontact[i][1] = fcontact[i][2] = 0.0;

  for (int ii = 0; ii < list->inum; ++ii) {
    const int i = list->ilist[ii];
    const bool in1 = mask[i] & groupbit;
    if (!in1 && !(mask[i] & group2bit)) continue;
    const int partnerbit = in1 ? group2bit : groupbit;
    const int *jlist = list->firstneigh[i];
    const int jnum = list->numneigh[i];

    for (int jj = 0; jj < jnum; ++jj) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!(mask[j] & partnerbit)) continue;
      const double del[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
      const double rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
      if (rsq >= rcutsq) continue;
      if (rsq == 0.0)
        error->one(FLERR, "fix tribo/contact: atoms {} and {} are at the same position at step "
                   "{} (no contact direction)", tag[i], tag[j], update->ntimestep);

      double fc[3];
      const double e = tmath::contact_force(kc, rcut, del, std::sqrt(rsq), fc);
      for (int a = 0; a < 3; ++a) {
        f[i][a] += fc[a];
        fcontact[i][a] += fc[a];
      }
      local[0] += 0.5 * e;    // the pair is visited once from each side
      if (in1) {
        for (int a = 0; a < 3; ++a) local[1 + a] += fc[a];
        local[4] += 1.0;
      }
      if (evflag) {
        // pair virial del (x) F_i, half from each side
        double v[6] = {0.5 * del[0] * fc[0], 0.5 * del[1] * fc[1], 0.5 * del[2] * fc[2],
                       0.5 * del[0] * fc[1], 0.5 * del[0] * fc[2], 0.5 * del[1] * fc[2]};
        v_tally(i, v);
      }
    }
  }
}

/* ---------------------------------------------------------------------- */

void FixTriboContact::reduce()
{
  if (reduced) return;
  MPI_Allreduce(local, total, 5, MPI_DOUBLE, MPI_SUM, world);
  reduced = 1;
}

double FixTriboContact::compute_scalar()
{
  reduce();
  return total[0];
}

double FixTriboContact::compute_vector(int n)
{
  reduce();
  return total[1 + n];
}

// the energy balance's quantity by name (compute tribo/energy): this rank's share
void *FixTriboContact::extract(const char *name, int &dim)
{
  dim = 0;
  return strcmp(name, "energy_contact") == 0 ? &local[0] : nullptr;
}

/* ---------------------------------------------------------------------- */

void FixTriboContact::grow_arrays(int nmax)
{
  memory->grow(fcontact, nmax, 3, "tribo/contact:fcontact");
  array_atom = fcontact;
}

void FixTriboContact::copy_arrays(int i, int j, int /*delflag*/)
{
  for (int a = 0; a < 3; ++a) fcontact[j][a] = fcontact[i][a];
}

int FixTriboContact::pack_exchange(int i, double *buf)
{
  for (int a = 0; a < 3; ++a) buf[a] = fcontact[i][a];
  return 3;
}

int FixTriboContact::unpack_exchange(int nlocal, double *buf)
{
  for (int a = 0; a < 3; ++a) fcontact[nlocal][a] = buf[a];
  return 3;
}

double FixTriboContact::memory_usage()
{
  return (double) atom->nmax * 3 * sizeof(double);
}
