/* ASPH-TRIBO: atom style asph.

   Per-atom state of an ASPH solid (model.md 1), kept in arrays that LAMMPS'
   Atom class already declares, so that they migrate, reach ghosts and go into
   restart and data files through LAMMPS' generic AtomVec machinery:
     rho   density                       atom->rho
     u     specific internal energy      atom->esph
     G     kernel tensor, 3x3 row-major  atom->smd_data_9  (9 columns)
     S     deviatoric stress, Voigt      atom->smd_stress  (6: xx yy zz xy xz yz)
     x0    reference position (unwrapped) atom->x0
     vest  velocity extrapolated to the full step, for the pair style
   and the rates drho/dt (atom->drho) and du/dt (atom->desph), which are summed
   over ghosts by reverse communication. */

#ifndef LMP_ATOM_VEC_ASPH_H
#define LMP_ATOM_VEC_ASPH_H

#include "atom_vec.h"

namespace LAMMPS_NS {

class AtomVecASPH : public AtomVec {
 public:
  AtomVecASPH(class LAMMPS *);

  void process_args(int, char **) override;
  void grow_pointers() override;
  void force_clear(int, size_t) override;
  void create_atom_post(int) override;
  void data_atom_post(int) override;
  int property_atom(char *) override;
  void pack_property_atom(int, double *, int, int) override;

 private:
  double *rho, *drho, *esph, *desph;
  double **x0, **vest, **gmat, **stress;
};

}    // namespace LAMMPS_NS

#endif
