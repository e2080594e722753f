/* ASPH-TRIBO: atom style asph.

   Per-atom state of an ASPH solid (doc/model.md section 1), kept in arrays that LAMMPS'
   Atom class already declares, so that they migrate, reach ghosts and go into
   restart and data files through LAMMPS' generic AtomVec machinery:
     rho   density                       atom->rho
     u     specific internal energy      atom->esph
     G     kernel tensor, 3x3 row-major  atom->smd_data_9  (9 columns)
     S     deviatoric stress, Voigt      atom->smd_stress  (6: xx yy zz xy xz yz)
     x0    reference position (unwrapped) atom->x0
     vest  velocity extrapolated to the full step, for the pair style
   and the rates drho/dt (atom->drho) and du/dt (atom->desph), which are summed
   over ghosts by reverse communication.
   Data files: the Atoms line has no room for G and S (LAMMPS reads at most 255
   characters of a line); they go into the sections of two fix property/atom
   whose vectors have the names below, filled from G and S when write_data packs
   the atoms, and copied into G and S at the next init() after read_data. */

#ifdef ATOM_CLASS
// clang-format off
AtomStyle(asph,AtomVecASPH);
// clang-format on
#else

#ifndef LMP_ATOM_VEC_ASPH_H
#define LMP_ATOM_VEC_ASPH_H

#include "atom_vec.h"

#include <string>

// ASPHTRIBO_LAMMPS_VERSION (YYYYMMDD) is set by the build (asph_compat.h says more)
#ifndef ASPHTRIBO_LAMMPS_VERSION
#error "ASPHTRIBO_LAMMPS_VERSION (LAMMPS' version as YYYYMMDD) must be defined by the build"
#endif

namespace LAMMPS_NS {

class AtomVecASPH : public AtomVec {
 public:
  AtomVecASPH(class LAMMPS *);

  void process_args(int, char **) override;
  void init() override;
  void grow_pointers() override;
  void force_clear(int, size_t) override;
  void create_atom_post(int) override;
  void data_atom_post(int) override;
  void pack_data_pre(int) override;
#if ASPHTRIBO_LAMMPS_VERSION >= 20220623
  void write_data(FILE *, int, double **) override;
  int property_atom(const std::string &) override;
#else
  int property_atom(char *) override;
#endif
  void pack_property_atom(int, double *, int, int) override;
  int pack_comm_vel(int, int *, double *, int, int *) override;
  int pack_border_vel(int, int *, double *, int, int *) override;

  // 1 while fix asph keeps vest - v in vest (remap v, while LAMMPS re-neighbours; see
  // FixASPH::vest_relative): vest is then not shifted in communication
  int vest_relative = 0;

 private:
  double *rho, *drho, *esph, *desph;
  double **x0, **vest, **gmat, **stress;

  // data files: G and S travel in the d_asph_* vectors of two fix property/atom
  // (see doc/atom_style_asph.md); column k of G/S <-> carrier[k], or null
  bool find_carrier(double *g[], double *s[]);
  bool have_carrier = false;
  static constexpr int NG = 9, NS = 6;    // columns of G and S (asph_layout.h)
  double *carrier_g[NG], *carrier_s[NS];

  // remap v: vest of ghosts across a periodic boundary gets the box's velocity, as v
  // does in AtomVec; where vest starts in the packed buffers, in units of the atom count
  int vest_comm_at = -1, vest_border_at = -1;
  int vest_at(const Method &m, int nfield, int start) const;
  void shift_vest(int n, const int *list, double *at, const int *pbc) const;
};

}    // namespace LAMMPS_NS

#endif
#endif
