/* ASPH-TRIBO: `plugin` command stand-in; see command_plugin_shim.h. */

#include "command_plugin_shim.h"

#include "asph_compat.h"
#include "asph_register.h"

#include "comm.h"
#include "error.h"
#include "utils.h"

#include <string>

using namespace LAMMPS_NS;

void CommandPluginShim::command(int narg, char **arg)
{
  if (narg < 1) error->all(FLERR, "Illegal plugin command: expected load, list, unload or clear");
  const std::string cmd = arg[0];
  if (cmd == "load") {
    if (narg < 2) error->all(FLERR, "Illegal plugin load command: no file name");
    for (int i = 1; i < narg; ++i) {
      if (asphtribo::compat::files::path_basename(arg[i]) != "asphtriboplugin.so")
        error->all(FLERR,
                   "plugin load {}: this LAMMPS was built without the PLUGIN package; "
                   "only asphtriboplugin.so (whose styles are built in) can be named here",
                   arg[i]);
      if (comm->me == 0)
        utils::logmesg(lmp, "plugin load {}: ASPH-TRIBO {} styles are present already\n", arg[i],
                       asphtribo::VERSION);
    }
  } else if (cmd == "list") {
    if (narg != 1) error->all(FLERR, "Illegal plugin list command: takes no arguments");
    if (comm->me == 0)
      utils::logmesg(lmp, "ASPH-TRIBO {} styles (built in): {}\n", asphtribo::VERSION,
                     asphtribo::style_summary());
  } else if (cmd == "unload" || cmd == "clear") {
    error->all(FLERR, "plugin {}: this LAMMPS was built without the PLUGIN package; "
                      "ASPH-TRIBO's styles are built in and cannot be unloaded", cmd);
  } else {
    error->all(FLERR, "Illegal plugin command: unknown keyword '{}'", cmd);
  }
}
