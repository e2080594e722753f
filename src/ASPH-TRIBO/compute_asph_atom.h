/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: compute asph/atom (doc/compute_asph_atom.md).

   compute ID group-ID asph/atom [h_cr value] [scale value]

   Per-atom array, 30 columns:
     1-9   G (row-major)            10-15 S (xx yy zz xy xz yz)
     16    rho      17 u      18 p = (h_cr - 1) rho u      19 c = sqrt(h_cr p / rho)
     20-22 real-space semi-axes 1/lambda_i(G) of the ellipsoid |G r| = 1, descending
     23    det G
     24-26 radii scale/lambda_k of the ellipsoid |G r| = scale along the body axes
           x, y, z of 27-30 (OVITO's Aspherical Shape)
     27-30 unit quaternion X Y Z W turning the lab axes into G's eigenframe nearest
           them (OVITO's Orientation): G = R diag(scale/r_k) R^T
   Atoms outside the group get zeros (quaternion 0 0 0 0).
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(asph/atom,ComputeASPHAtom);
// clang-format on
#else

#ifndef LMP_COMPUTE_ASPH_ATOM_H
#define LMP_COMPUTE_ASPH_ATOM_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeASPHAtom : public Compute {
 public:
  static constexpr int NCOLS = 30;

  ComputeASPHAtom(class LAMMPS *, int, char **);
  ~ComputeASPHAtom() override;
  void init() override;
  void compute_peratom() override;
  double memory_usage() override;

 private:
  int nmax;
  double h_cr;         // ideal-gas constant in use: pair asph's, else h_cr_user
  double h_cr_user;    // the h_cr keyword (default 1.4)
  int h_cr_given;      // 1 if the keyword was given
  double scale;        // columns 24-26 are the radii of |G r| = scale
  double **values;
};

}    // namespace LAMMPS_NS

#endif
#endif
