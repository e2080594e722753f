/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: the LAMMPS calls whose names or signatures changed between
   LAMMPS versions, in one place. ASPHTRIBO_LAMMPS_VERSION is LAMMPS' own
   version (version.h) as YYYYMMDD, set by the build (cmake/LAMMPSSource.cmake;
   built into LAMMPS, cmake/in-lammps/ASPH-TRIBO.cmake).
   Built and tested: 29 Sep 2021 (Debian 12) and 4 Feb 2025 (Debian 13).
   The API changes that matter here came in 2022 feature releases (comm and
   neighbour requests 24 Mar 2022, the AtomVec field lists in the same year); the
   cut-over is the stable release 23 Jun 2022. Releases between the two tested ones
   are not tested. The loaders' own version switches are in src/loaders.
------------------------------------------------------------------------- */

#ifndef ASPHTRIBO_ASPH_COMPAT_H
#define ASPHTRIBO_ASPH_COMPAT_H

#include "comm.h"
#include "error.h"
#include "lammps.h"
#include "fix.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "pair.h"
#include "utils.h"
#if ASPHTRIBO_LAMMPS_VERSION >= 20220623
#include "platform.h"
#endif

#include <string>
#include <vector>

#ifndef ASPHTRIBO_LAMMPS_VERSION
#error "ASPHTRIBO_LAMMPS_VERSION (LAMMPS' version as YYYYMMDD) must be defined by the build"
#endif

// AtomVec field lists are std::vector<std::string>, property_atom takes a std::string,
// comm->reverse_comm() is overloaded, neighbor->add_request() replaces request()
#define ASPHTRIBO_LAMMPS_2022 (ASPHTRIBO_LAMMPS_VERSION >= 20220623)

namespace asphtribo {
namespace compat {

  // AtomVec::fields_*: one string of names (2021) or a list of names (2022+)
#if ASPHTRIBO_LAMMPS_2022
  inline void set_fields(std::vector<std::string> &list, const char *names)
  {
    list = LAMMPS_NS::utils::split_words(names);
  }
  typedef const std::string &PropertyName;    // AtomVec::property_atom()'s argument
#else
  inline void set_fields(char *&list, const char *names) { list = (char *) names; }
  typedef char *PropertyName;
#endif

  // file-name helpers: utils:: (2021), platform:: (2022+)
#if ASPHTRIBO_LAMMPS_2022
  namespace files = LAMMPS_NS::platform;
#else
  namespace files = LAMMPS_NS::utils;
#endif

  inline void reverse_comm_pair(LAMMPS_NS::Comm *comm, LAMMPS_NS::Pair *pair)
  {
#if ASPHTRIBO_LAMMPS_2022
    comm->reverse_comm(pair);
#else
    comm->reverse_comm_pair(pair);
#endif
  }

  // perpetual full neighbour list for a fix, with its own cutoff (the skin is added
  // here for 2021; LAMMPS 2022+ adds it itself to a perpetual list's custom cutoff)
  inline void request_full_list_fix(LAMMPS_NS::Neighbor *neighbor, LAMMPS_NS::Fix *fix,
                                    int instance_me, double cutoff)
  {
#if ASPHTRIBO_LAMMPS_2022
    neighbor->add_request(fix, LAMMPS_NS::NeighConst::REQ_FULL)->set_cutoff(cutoff);
    (void) instance_me;
#else
    const int irequest = neighbor->request(fix, instance_me);
    LAMMPS_NS::NeighRequest *req = neighbor->requests[irequest];
    req->pair = 0;
    req->fix = 1;
    req->half = 0;
    req->full = 1;
    req->cut = 1;
    req->cutoff = cutoff + neighbor->skin;
#endif
  }

  // a yes/no argument: LAMMPS' utils::logical (2022+), or the same rule and message
  // for 2021, which lacks it (yes, on, true, 1 and no, off, false, 0)
  inline bool logical(const char *file, int line, const std::string &text,
                      LAMMPS_NS::LAMMPS *lmp)
  {
#if ASPHTRIBO_LAMMPS_2022
    return LAMMPS_NS::utils::logical(file, line, text, false, lmp) != 0;
#else
    for (const char *yes : {"yes", "on", "true", "1"})
      if (text == yes) return true;
    for (const char *no : {"no", "off", "false", "0"})
      if (text == no) return false;
    lmp->error->all(file, line, "Expected boolean parameter instead of '{}' in input script or "
                    "data file", text);
    return false;
#endif
  }

}    // namespace compat
}    // namespace asphtribo

#endif
