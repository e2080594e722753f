/* -*- c++ -*- ----------------------------------------------------------
   ASPH-TRIBO: fix asph, time integration of x, v, rho, u, S, G of an ASPH
   solid (pair_style asph supplies the rates); optional CFL-adaptive time
   step. See doc/fix_asph.md for the scheme.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(asph,FixASPH);
// clang-format on
#else

#ifndef LMP_FIX_ASPH_H
#define LMP_FIX_ASPH_H

#include "fix.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class PairASPH;

class FixASPH : public Fix {
 public:
  FixASPH(class LAMMPS *, int, char **);
  ~FixASPH() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void final_integrate() override;
  void end_of_step() override;
  double compute_scalar() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  void *extract(const char *, int &) override;
  void post_run() override;
  void setup_pre_exchange() override;
  void pre_exchange() override;
  void setup_pre_neighbor() override;
  void pre_neighbor() override;

  // cfl: set update->dt to the CFL step of the state a run starts from, before any
  // fix reads it in its init() (pair_style asph calls this from its init_style(),
  // which LAMMPS runs before the fixes' init())
  void start_timestep();

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  double memory_usage() override;

 private:
  double cfl;         // Courant number C
  int adaptive;       // 1: reset update->dt to the CFL estimate every step
  double dtmax;       // upper bound of the adaptive step (0: none)
  double dt_cfl;      // last estimate
  bigint cfl_step;    // step of that estimate
  tagint cfl_tag;     // atom that limits it (logged estimates only)
  int fault_warn;     // faults warn: warn and count instead of an error
  int dt_error;       // dtcheck error: a time step above dt_cfl is an error
  int g_evolve;       // G evolve (1, the default): integrate dG/dt; G fixed (0): keep G
  int fixed_dim[3][2];    // 1 where a box side is a fixed ('f') boundary
  int vest_remap;         // 1: this fix shifts vest with v across periodic boundaries (remap v)
  bigint nfault;          // faults detected on this rank (faults warn)
  bigint nfault_run;      // ... at the start of the run

  std::vector<PairASPH *> owner;    // per atom type: the pair_style asph that has it
  std::vector<PairASPH *> pairs;    // the pair_style asph instances
  double qout, qvisc;               // cumulative energies of this rank (compute_vector 4, 5)
  double rate_out, rate_visc;       // their rates at the last force computation
  double **rate0;                   // rates at the start of the step: drho, du, dS (6), dG (9)
  double **vgrad;                   // per-atom output: L (9, row-major)
  double **gdot;                    // dG/dt at the last force evaluation (9, row-major)

  double cfl_estimate(bool log);
  void find_pairs();
  void check_variable_step(double dt_old, double dt_new);
  void vest_relative(int n, double sign);
  void check_state(int i, const char *when, bool force);
  void check_lost(int i);
  void fault(const std::string &msg);
  void energy_rates(double &out, double &visc) const;
  void copy_velgrad();
  void g_rate(int i, const PairASPH *p);
};

}    // namespace LAMMPS_NS

#endif
#endif
