/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: compute tribo/energy, the energy balance of a sliding run.
   See doc/compute_tribo_energy.md.

   compute ID group tribo/energy fix-ID ...

   The fixes may be tribo/spring, tribo/contact, tribo/damp, asph and addforce;
   each contributes what its style has. Global vector (energy units):
     1 W_in    work of the spring anchors (cumulative)
     2 E_damp  energy removed by the damping fixes (cumulative)
     3 Q_out   energy the pair gave to atoms fix asph does not integrate (cumulative)
     4 KE      kinetic energy of the group
     5 U       internal energy sum m u of the group
     6 U_spr   spring energy
     7 U_con   contact energy
     8 U_load  potential energy of the load (tribo/spring load, fix addforce)
     9 Q_visc  viscous heating, part of U (cumulative)
    10 E_bal   KE + U + U_spr + U_con + U_load + E_damp + Q_out - W_in:
               constant while the balance closes
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(tribo/energy,ComputeTriboEnergy);
// clang-format on
#else

#ifndef LMP_COMPUTE_TRIBO_ENERGY_H
#define LMP_COMPUTE_TRIBO_ENERGY_H

#include "compute.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class ComputeTriboEnergy : public Compute {
 public:
  static constexpr int NVALUES = 10;

  ComputeTriboEnergy(class LAMMPS *, int, char **);
  ~ComputeTriboEnergy() override;
  void init() override;
  void compute_vector() override;

 private:
  std::vector<std::string> fix_ids;
  std::vector<class Fix *> fixes;

  void find_fixes();
};

}    // namespace LAMMPS_NS

#endif
#endif
