/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: command asph_shape (doc/asph_shape.md).

   asph_shape group-ID G11 G22 G33 phi psi theta [rho value] [u value] [x0 yes|no]

   Sets the kernel tensor of every atom of the group to
   G = T^T diag(G11, G22, G33) T  (paper eq. 7-9, with doc/model.md section 7's erratum of
   the (3,1) element of T), and optionally the initial rho, u and x0.
------------------------------------------------------------------------- */

#ifdef COMMAND_CLASS
// clang-format off
CommandStyle(asph_shape,ASPHShape);
// clang-format on
#else

#ifndef LMP_ASPH_SHAPE_H
#define LMP_ASPH_SHAPE_H

#include "command.h"

namespace LAMMPS_NS {

class ASPHShape : public Command {
 public:
  ASPHShape(class LAMMPS *lmp) : Command(lmp) {}
  void command(int, char **) override;

 private:
  double number(const char *what, const char *str);
};

}    // namespace LAMMPS_NS

#endif
#endif
