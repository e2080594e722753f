/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: fix tribo/damp, dissipation towards a reference velocity
   (paper eq. 17). See doc/fix_tribo_damp.md.

   fix ID group tribo/damp gamma Vx Vy Vz [integrate exact|force] [components xyz|...]

   exact (default): v <- V + (v - V) exp(-gamma dt) at the end of each step,
                    after the integrator; stable for any gamma dt
   force:           F = -m gamma (v - V) added in post_force; needs gamma dt < 2
   Global scalar: energy removed from the atoms, cumulative (restart-safe).
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(tribo/damp,FixTriboDamp);
// clang-format on
#else

#ifndef LMP_FIX_TRIBO_DAMP_H
#define LMP_FIX_TRIBO_DAMP_H

#include "fix.h"

namespace LAMMPS_NS {

class FixTriboDamp : public Fix {
 public:
  FixTriboDamp(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_integrate() override;
  void post_force(int) override;
  void end_of_step() override;
  double compute_scalar() override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  void *extract(const char *, int &) override;

 private:
  double gamma;       // gamma_dis (1/time)
  double vref[3];     // V_dis
  int on[3];          // the damped components (keyword components; default all three)
  int exact;          // 1: exact exponential update, 0: explicit force
  double eremoved;    // energy removed by this rank's atoms, cumulative
  int warned;         // gamma dt > 1 warning given this run
  double dt_step;     // the dt of the current step (an adaptive fix may change
                      // update->dt in end_of_step before this fix runs)

  void check_step();
};

}    // namespace LAMMPS_NS

#endif
#endif
