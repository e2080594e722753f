/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: the settings of pair_style asph (its keywords and their checks),
   without LAMMPS or Eigen, so that pair_asph.h can hold them.
------------------------------------------------------------------------- */

#ifndef ASPHTRIBO_ASPH_PARAMS_H
#define ASPHTRIBO_ASPH_PARAMS_H

#include <cstdio>
#include <string>

namespace asphtribo {

namespace params {

  // material and model parameters (pair_style asph keywords, doc/model.md sections 2-5)
  struct Params {
    double alpha_W;     // kernel exponent, eq. 10
    double h_cr;        // heat capacity ratio of the EOS, p = (h_cr - 1) rho u
    double alpha_Pi;    // linear artificial viscosity, eq. 12
    double beta_Pi;     // quadratic artificial viscosity, eq. 12
    double eps;         // regulariser of mu_i, eq. 12
    double shear;       // shear modulus mu_s, eq. 14
    double eta_cut;     // kernel truncation |G r| < eta_cut
    int visc;           // VISC_DISSIPATIVE or VISC_PAPER (keyword visc)
    int precision;      // PRECISION_DOUBLE or PRECISION_MIXED (keyword precision)
  };
  enum { VISC_PAPER = 0, VISC_DISSIPATIVE = 1 };
  enum { PRECISION_DOUBLE = 0, PRECISION_MIXED = 1 };

  // defaults: the paper's values, eps of doc/model.md section 4; shear, eta_cut < 0: not set yet
  constexpr Params DEFAULTS = {0.1,  1.4,  2.0, 5.0, 0.01, -1.0, -1.0, VISC_DISSIPATIVE,
                               PRECISION_DOUBLE};

  // one settable parameter: name, member, lower bound (strict or not), and
  // whether a material file must give it
  struct ParamSpec {
    const char *name;
    double Params::*member;
    double lower;
    bool strict, required_in_file;
  };

  constexpr ParamSpec param_specs[] = {
      {"alpha_W", &Params::alpha_W, 0.0, true, true},
      {"h_cr", &Params::h_cr, 1.0, false, true},
      {"alpha_Pi", &Params::alpha_Pi, 0.0, false, true},
      {"beta_Pi", &Params::beta_Pi, 0.0, false, true},
      {"eps", &Params::eps, 0.0, true, true},
      {"shear", &Params::shear, 0.0, false, true},
      {"eta_cut", &Params::eta_cut, 0.0, true, false},
  };
  constexpr int NPARAM = sizeof(param_specs) / sizeof(param_specs[0]);

  // material-file entries for the set-up tools, not used by the pair
  inline bool is_info_key(const std::string &key)
  {
    return key == "density" || key == "mass";
  }

  inline int param_index(const std::string &key)
  {
    for (int k = 0; k < NPARAM; ++k)
      if (key == param_specs[k].name) return k;
    return -1;
  }

  // "" if the number v is in the range of parameter k, else what is wrong
  inline std::string check_range(int k, double v)
  {
    const ParamSpec &p = param_specs[k];
    if (p.strict ? v > p.lower : v >= p.lower) return "";
    char buf[32];
    snprintf(buf, sizeof(buf), "must be %s %g", p.strict ? ">" : ">=", p.lower);
    return buf;
  }

}    // namespace params
}    // namespace asphtribo

#endif
