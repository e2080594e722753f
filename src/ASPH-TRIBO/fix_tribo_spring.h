/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: fix tribo/spring, Prandtl-Tomlinson springs (paper eq. 18)
   with an optional constant normal load. See doc/fix_tribo_spring.md.

   fix ID group tribo/spring K V [components xyz|xy|xz|yz|x|y|z] [load Fz]

   F_i = K (x0_i + V t - x_i, y0_i - y_i, z0_i - z_i), x0 = atom->x0 (atom_style
   asph), x unwrapped, t = sliding time since the fix was defined (restart-safe).
   load Fz: a total force -Fz along z, Fz/N on each of the group's N atoms.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(tribo/spring,FixTriboSpring);
// clang-format on
#else

#ifndef LMP_FIX_TRIBO_SPRING_H
#define LMP_FIX_TRIBO_SPRING_H

#include "fix.h"

namespace LAMMPS_NS {

class FixTriboSpring : public Fix {
 public:
  FixTriboSpring(class LAMMPS *, int, char **);
  ~FixTriboSpring() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  double compute_scalar() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  void *extract(const char *, int &) override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  double memory_usage() override;

 private:
  double kspring;    // K (force/length)
  double vslide;     // V (velocity), along +x
  int on[3];         // components that have a spring
  double load;       // Fz: total force -Fz along z on the group (0: none)
  bigint natoms;     // atoms in the group (for the load share), set at init

  double t_slide;    // sliding time t at step t_step
  bigint t_step;

  double local[5], total[5];    // spring energy, total spring force (x, y, z), load energy
  int reduced;                  // 1 if total[] is up to date with local[]
  double work;                  // work of the anchors so far, this rank's share
  double fx_prev;               // this rank's spring x-force at the last post_force
  double **fspring;             // per-atom spring force (output array)

  double advance_time();
  void reduce();
};

}    // namespace LAMMPS_NS

#endif
#endif
