/* ASPH-TRIBO: the package's style table and its registration into a LAMMPS
   instance. Shared by the three ways of loading the package: the plugin
   (lammpsplugin_init), the drop-in executable lmp_asph, and the Python module. */

#ifndef ASPHTRIBO_REGISTER_H
#define ASPHTRIBO_REGISTER_H

#include <string>

namespace LAMMPS_NS {
class LAMMPS;
}

namespace asphtribo {

constexpr const char *VERSION = "0.1.0";

// Put every style of the package into lmp's style maps; styles already there
// are left alone. With `regfunc` and `handle` (from lammpsplugin_init), the
// style kinds that LAMMPS' plugin registry knows go through it, so that
// `plugin list` and `plugin unload` see them.
// Returns the number of styles added.
int register_styles(LAMMPS_NS::LAMMPS *lmp, void *regfunc = nullptr, void *handle = nullptr);

// Make register_styles() run after every `clear` and in every LAMMPS instance
// created from now on. Returns the number of hooked call sites (0: not possible).
int install_clear_hook();

// register_styles() plus the clear hook, with one log line saying what was
// loaded and how (`how`: "plugin", "lmp_asph", "python").
void load(LAMMPS_NS::LAMMPS *lmp, const char *how, void *regfunc = nullptr,
          void *handle = nullptr);

// "atom style asph, pair style ..." for messages
std::string style_summary();

}    // namespace asphtribo

#endif
