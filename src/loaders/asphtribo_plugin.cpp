/* ASPH-TRIBO: entry points of asphtriboplugin.so.
   lammpsplugin_init: called by `plugin load` in a LAMMPS with the PLUGIN package.
   asphtribo_register: called by the Python module (ctypes) with a lammps
   instance's handle. The plugin links no liblammps: LAMMPS' symbols come from
   the host process. */

#include "asph_register.h"

#include <dlfcn.h>

namespace {

// The clear hook and the styles' code must stay mapped after LAMMPS' `clear`
// dlclose()s the plugin (29Sep2021 unloads every plugin at `clear`).
void pin_in_memory()
{
  Dl_info info;
  if (dladdr((void *) &pin_in_memory, &info) && info.dli_fname)
    dlopen(info.dli_fname, RTLD_NOW | RTLD_GLOBAL | RTLD_NOLOAD | RTLD_NODELETE);
}

}    // namespace

extern "C" {

void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  pin_in_memory();
  asphtribo::load((LAMMPS_NS::LAMMPS *) lmp, "plugin", regfunc, handle);
}

int asphtribo_register(void *lmp)
{
  if (!lmp) return 1;
  pin_in_memory();
  asphtribo::load((LAMMPS_NS::LAMMPS *) lmp, "python");
  return 0;
}

const char *asphtribo_version()
{
  return asphtribo::VERSION;
}
}
