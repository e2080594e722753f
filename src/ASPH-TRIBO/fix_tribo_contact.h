/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: fix tribo/contact, repulsive contact springs between the atoms
   of two groups (paper eq. 19). See doc/fix_tribo_contact.md.

   fix ID group tribo/contact group2-ID Kx Ky Kz rcut

   For i in group, j in group2, r = |x_i - x_j| < rcut:
     F_i^a = -K_a (r - rcut) (x_i - x_j)^a / r,   F_j = -F_i.
   Own full neighbour list (cutoff rcut + skin); each atom gets only its own
   force, so no reverse communication and no dependence on newton_pair.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(tribo/contact,FixTriboContact);
// clang-format on
#else

#ifndef LMP_FIX_TRIBO_CONTACT_H
#define LMP_FIX_TRIBO_CONTACT_H

#include "fix.h"

#include <string>

namespace LAMMPS_NS {

class FixTriboContact : public Fix {
 public:
  FixTriboContact(class LAMMPS *, int, char **);
  ~FixTriboContact() override;
  int setmask() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void setup(int) override;
  void post_force(int) override;
  double compute_scalar() override;
  double compute_vector(int) override;
  void *extract(const char *, int &) override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  double memory_usage() override;

 private:
  std::string group2;    // substrate contact layer
  int group2bit;
  double kc[3];          // K_x, K_y, K_z (force/length)
  double rcut;

  class NeighList *list;
  int warned_delay;             // the neighbour-list delay warning was given
  double local[5], total[5];    // energy, total force on group (x, y, z), contact pairs
  int reduced;
  double **fcontact;            // per-atom contact force (output array)

  void reduce();
};

}    // namespace LAMMPS_NS

#endif
#endif
