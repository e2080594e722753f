/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: compute tribo/friction, friction force, normal force and
   friction coefficient (paper eq. 20-22). See doc/compute_tribo_friction.md.

   compute ID group tribo/friction spring-fix-ID contact-fix-ID

   Global vector over the atoms of the group, from the per-atom forces of a
   fix tribo/spring (F_spr) and a fix tribo/contact (F_int):
     1 F_fri = sum (F_spr^x + F_int^x)      4 F_fri spring part    5 F_fri contact part
     2 F_nor = sum (F_spr^z + F_int^z)      6 F_nor spring part    7 F_nor contact part
     3 mu    = F_fri / F_nor (0 if F_nor = 0)
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(tribo/friction,ComputeTriboFriction);
// clang-format on
#else

#ifndef LMP_COMPUTE_TRIBO_FRICTION_H
#define LMP_COMPUTE_TRIBO_FRICTION_H

#include "compute.h"

#include <string>

namespace LAMMPS_NS {

class ComputeTriboFriction : public Compute {
 public:
  static constexpr int NVALUES = 7;

  ComputeTriboFriction(class LAMMPS *, int, char **);
  ~ComputeTriboFriction() override;
  void init() override;
  void compute_vector() override;

 private:
  std::string spring_id, contact_id;
  class Fix *spring, *contact;

  class Fix *find(const std::string &fix_id, const char *style, const char *role);
};

}    // namespace LAMMPS_NS

#endif
#endif
