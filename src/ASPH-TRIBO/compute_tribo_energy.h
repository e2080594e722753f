/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: compute tribo/energy, the energy balance of a sliding run.
   See doc/compute_tribo_energy.md.

   compute ID group tribo/energy fix-ID ...

   Each fix contributes the quantities it names through Fix::extract() (this
   rank's share, dim 0; the names are in the table below and on the fixes' doc
   pages); a fix that names none but has a potential energy (LAMMPS'
   energy_global_flag, e.g. fix addforce) adds its scalar to U_load. Global
   vector (energy units), with the extract() name of each input:
     1 W_in    work of the spring anchors (cumulative)              work_in
     2 E_damp  energy removed by the damping fixes (cumulative)     energy_removed
     3 Q_out   energy the pair gave to atoms fix asph does not      heat_out
               integrate (cumulative)
     4 KE      kinetic energy of the group
     5 U       internal energy sum m u of the group
     6 U_spr   spring energy                                        energy_spring
     7 U_con   contact energy                                       energy_contact
     8 U_load  potential energy of the load and other external      energy_load
               potentials (fixes with a potential energy)
     9 Q_visc  viscous heating, part of U (cumulative)              heat_visc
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
  // per fix: the address of each named input (null: not given), or the fix's scalar
  // as a potential energy (external[f] = 1)
  std::vector<const double *> inputs;    // fixes.size() x NVALUES
  std::vector<int> external;

  void find_fixes();
};

}    // namespace LAMMPS_NS

#endif
#endif
