/* ASPH-TRIBO: the one place that fixes how tensors are stored per atom.
   G: full 3x3, row-major, 9 doubles (G[3*a+b] = G_ab).
   S: symmetric, 6 doubles in Voigt order xx yy zz xy xz yz.
   No LAMMPS includes: used by the styles and by the unit tests alike. */

#ifndef ASPHTRIBO_LAYOUT_H
#define ASPHTRIBO_LAYOUT_H

#include <Eigen/Dense>

#include <cmath>
#include <cstdio>
#include <string>

namespace asphtribo {
namespace layout {

  constexpr int NG = 9;    // columns of G
  constexpr int NS = 6;    // columns of S
  // Voigt index of the symmetric pair (a, b)
  constexpr int voigt(int a, int b)
  {
    return a == b ? a : (a + b == 1 ? 3 : (a + b == 2 ? 4 : 5));
  }

  inline Eigen::Matrix3d load_G(const double *g)
  {
    return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(g);
  }
  inline void store_G(const Eigen::Matrix3d &m, double *g)
  {
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> out(g);
    out = m;
  }
  inline Eigen::Matrix3d load_S(const double *s)
  {
    Eigen::Matrix3d m;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) m(a, b) = s[voigt(a, b)];
    return m;
  }
  inline void store_S(const Eigen::Matrix3d &m, double *s)
  {
    for (int a = 0; a < 3; ++a)
      for (int b = a; b < 3; ++b) s[voigt(a, b)] = 0.5 * (m(a, b) + m(b, a));
  }

  // nullptr if G is usable: all zero (not yet set) or symmetric positive
  // definite; otherwise the reason, for an error message.
  inline const char *check_G(const double *g)
  {
    double gmax = 0.0;
    for (int k = 0; k < NG; ++k) gmax = std::fmax(gmax, std::fabs(g[k]));
    if (gmax == 0.0) return nullptr;
    const Eigen::Matrix3d m = load_G(g);
    if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-8 * gmax) return "is not symmetric";
    Eigen::LLT<Eigen::Matrix3d> llt(0.5 * (m + m.transpose()));
    if (llt.info() != Eigen::Success) return "is not positive definite";
    return nullptr;
  }
  inline bool is_unset_G(const double *g)
  {
    for (int k = 0; k < NG; ++k)
      if (g[k] != 0.0) return false;
    return true;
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
