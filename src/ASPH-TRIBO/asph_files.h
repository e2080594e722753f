/* ASPH-TRIBO: where material files are looked for.

   LAMMPS' own search (utils::get_potential_file_path) takes the name as given,
   then $LAMMPS_POTENTIALS; Debian's build replaces the variable by the fixed
   /usr/share/lammps/potentials. So the package adds its own places, in order:
   $ASPHTRIBO_POTENTIALS, then the two folders the build names: the installed
   share/asphtribo/potentials and this source tree's potentials/ (for runs from the
   build tree); built into LAMMPS (cmake/in-lammps/ASPH-TRIBO.cmake), LAMMPS'
   installed share/lammps/potentials and its source tree's potentials/. */

#ifndef ASPHTRIBO_FILES_H
#define ASPHTRIBO_FILES_H

#include "asph_compat.h"
#include "utils.h"

#include <cstdlib>
#include <string>

namespace asphtribo {

inline std::string find_material_file(const std::string &name)
{
  std::string path = LAMMPS_NS::utils::get_potential_file_path(name);
  if (!path.empty()) return path;
  const char *env = getenv("ASPHTRIBO_POTENTIALS");
  const std::string dirs[] = {env ? env : "",
#ifdef ASPHTRIBO_INSTALL_POTENTIALS
                              ASPHTRIBO_INSTALL_POTENTIALS,
#endif
#ifdef ASPHTRIBO_SOURCE_POTENTIALS
                              ASPHTRIBO_SOURCE_POTENTIALS,
#endif
                              ""};
  for (const std::string &dir : dirs) {
    if (dir.empty()) continue;
    path = asphtribo::compat::files::path_join(dir, name);
    if (asphtribo::compat::files::file_is_readable(path)) return path;
  }
  return "";
}

}    // namespace asphtribo

#endif
