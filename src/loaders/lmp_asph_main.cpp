/* ASPH-TRIBO: lmp_asph, a drop-in for `lmp` with the package's styles built in,
   for LAMMPS libraries without the PLUGIN package. Same command line as lmp. */

#include "asph_register.h"

#include "input.h"
#include "lammps.h"

#include <cstdio>
#include <cstdlib>
#include <mpi.h>

using namespace LAMMPS_NS;

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  // before the constructor, so that -restart2data and -help see the styles
  asphtribo::install_clear_hook();
  try {
    auto *lmp = new LAMMPS(argc, argv, MPI_COMM_WORLD);
    asphtribo::load(lmp, "lmp_asph");
    lmp->input->file();
    delete lmp;
  } catch (std::exception &e) {
    fprintf(stderr, "lmp_asph: %s\n", e.what());
    exit(1);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  MPI_Finalize();
  return 0;
}
