/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: a command argument as a finite number, read by LAMMPS' own
   utils::numeric (whose error names the text when it is not a number). The
   finiteness check is ours: LAMMPS 2021 reads "1e400" as inf without a word.
------------------------------------------------------------------------- */

#ifndef ASPHTRIBO_ASPH_ARGS_H
#define ASPHTRIBO_ASPH_ARGS_H

#include "error.h"
#include "lammps.h"
#include "utils.h"

#include <cmath>
#include <string>

namespace asphtribo {
namespace args {

  // `what` names the command and the argument in the error, e.g. "fix tribo/spring: K"
  inline double finite_numeric(const char *file, int line, LAMMPS_NS::LAMMPS *lmp,
                               const std::string &what, const char *text)
  {
    const double x = LAMMPS_NS::utils::numeric(file, line, text, false, lmp);
    if (!std::isfinite(x)) lmp->error->all(file, line, "{} = '{}' is not a finite number", what, text);
    return x;
  }

}    // namespace args
}    // namespace asphtribo

#endif
