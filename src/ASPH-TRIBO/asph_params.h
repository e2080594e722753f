/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: the settings of pair_style asph (its keywords and their checks),
   without LAMMPS or Eigen, so that pair_asph.h can hold them.
------------------------------------------------------------------------- */

#ifndef ASPHTRIBO_ASPH_PARAMS_H
#define ASPHTRIBO_ASPH_PARAMS_H

#include <cmath>
#include <cstdio>
#include <cstdlib>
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

  // the whole string as a number (inf and nan included): true and `out`
  inline bool parse_number(const std::string &s, double &out)
  {
    char *end = nullptr;
    out = std::strtod(s.c_str(), &end);
    return !s.empty() && end && *end == '\0';
  }

  // "" if `value` is valid for parameter k (stored in out), else what is wrong
  inline std::string check_value(int k, const std::string &value, double &out)
  {
    const ParamSpec &p = param_specs[k];
    if (!parse_number(value, out)) return "is not a number";
    if (!std::isfinite(out)) return "is not finite";
    if (p.strict ? out > p.lower : out >= p.lower) return "";
    char buf[32];
    snprintf(buf, sizeof(buf), "must be %s %g", p.strict ? ">" : ">=", p.lower);
    return buf;
  }

  // a LAMMPS type range: "3", "*", "2*", "*4", "2*4"; false if malformed or
  // outside 1..ntypes
  inline bool parse_type_range(const std::string &s, int ntypes, int &lo, int &hi)
  {
    auto number = [](const std::string &t, int &v) {
      if (t.empty() || t.size() > 9 || t.find_first_not_of("0123456789") != std::string::npos)
        return false;
      v = std::atoi(t.c_str());
      return true;
    };
    const auto star = s.find('*');
    if (star == std::string::npos) {
      if (!number(s, lo)) return false;
      hi = lo;
    } else {
      lo = 1;
      hi = ntypes;
      if (star > 0 && !number(s.substr(0, star), lo)) return false;
      if (star + 1 < s.size() && !number(s.substr(star + 1), hi)) return false;
    }
    return lo >= 1 && hi <= ntypes && lo <= hi;
  }

}    // namespace params
}    // namespace asphtribo

#endif
