/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: the LAMMPS calls whose names or signatures changed between
   LAMMPS versions, in one place. Written for 29 Sep 2021 (Debian 12); the
   2022 equivalents are noted beside each call.
------------------------------------------------------------------------- */

#ifndef ASPHTRIBO_ASPH_COMPAT_H
#define ASPHTRIBO_ASPH_COMPAT_H

#include "comm.h"
#include "fix.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "pair.h"

namespace asphtribo {
namespace compat {

  // 2022+: comm->reverse_comm(pair);
  inline void reverse_comm_pair(LAMMPS_NS::Comm *comm, LAMMPS_NS::Pair *pair)
  {
    comm->reverse_comm_pair(pair);
  }

  // perpetual full neighbour list for a fix, with its own cutoff (skin included)
  // 2022+: neighbor->add_request(fix, NeighConst::REQ_FULL)->set_cutoff(cutoff);
  inline void request_full_list_fix(LAMMPS_NS::Neighbor *neighbor, LAMMPS_NS::Fix *fix,
                                    int instance_me, double cutoff)
  {
    const int irequest = neighbor->request(fix, instance_me);
    LAMMPS_NS::NeighRequest *req = neighbor->requests[irequest];
    req->pair = 0;
    req->fix = 1;
    req->half = 0;
    req->full = 1;
    req->cut = 1;
    req->cutoff = cutoff;
  }

}    // namespace compat
}    // namespace asphtribo

#endif
