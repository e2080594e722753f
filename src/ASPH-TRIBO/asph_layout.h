/* ASPH-TRIBO: per-atom column counts and checks of the stored G tensor, for the
   styles' error messages. The layout itself (G row-major 9, S Voigt 6) is
   written down, with its only load/store helpers, in asph_math.h. */

#ifndef ASPHTRIBO_LAYOUT_H
#define ASPHTRIBO_LAYOUT_H

#include "asph_math.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace asphtribo {
namespace layout {

  constexpr int NG = 9;    // columns of G (atom->smd_data_9)
  constexpr int NS = 6;    // columns of S (atom->smd_stress)

  inline bool is_unset_G(const double *g)
  {
    for (int k = 0; k < NG; ++k)
      if (g[k] != 0.0) return false;
    return true;
  }

  // nullptr if G is usable: all zero (not yet set) or symmetric positive
  // definite; otherwise the reason, for an error message.
  inline const char *check_G(const double *g)
  {
    if (is_unset_G(g)) return nullptr;
    double gmax = 0.0;
    for (int k = 0; k < NG; ++k) {
      if (!std::isfinite(g[k])) return "is not finite";
      gmax = std::fmax(gmax, std::fabs(g[k]));
    }
    const math::Mat3 m = math::load_mat9(g);
    if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-8 * gmax) return "is not symmetric";
    if (math::symmetrize(m).llt().info() != Eigen::Success) return "is not positive definite";
    return nullptr;
  }

  inline std::string format_G(const double *g)
  {
    std::string out;
    char buf[32];
    for (int k = 0; k < NG; ++k) {
      snprintf(buf, sizeof(buf), k ? " %g" : "%g", g[k]);
      out += buf;
    }
    return out;
  }

}    // namespace layout
}    // namespace asphtribo

#endif
