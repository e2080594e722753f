/* ASPH-TRIBO: a `plugin` command for LAMMPS libraries built without the
   PLUGIN package (Debian's), so that input scripts that start with
   `plugin load asphtriboplugin.so` run unchanged in lmp_asph and from Python,
   where the package's styles are present already. */

#ifndef LMP_COMMAND_PLUGIN_SHIM_H
#define LMP_COMMAND_PLUGIN_SHIM_H

#include "command.h"

namespace LAMMPS_NS {

class CommandPluginShim : public Command {
 public:
  CommandPluginShim(class LAMMPS *lmp) : Command(lmp) {}
  void command(int, char **) override;
};

}    // namespace LAMMPS_NS

#endif
