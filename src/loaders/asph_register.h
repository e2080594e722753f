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

// the package version: CMake's PROJECT_VERSION (CMakeLists.txt), the one source of it
#ifndef ASPHTRIBO_VERSION
#error "ASPHTRIBO_VERSION is not defined: build with CMake (CMakeLists.txt sets it)"
#endif
constexpr const char *VERSION = ASPHTRIBO_VERSION;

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
// loaded, its version, how (`how`: "plugin", "lmp_asph", "python") and into which
// LAMMPS: "ASPH-TRIBO 0.2.0 loaded (plugin) into LAMMPS 29 Sep 2021: atom style ...".
void load(LAMMPS_NS::LAMMPS *lmp, const char *how, void *regfunc = nullptr,
          void *handle = nullptr);

// "atom style asph, pair style ..." for messages
std::string style_summary();

}    // namespace asphtribo

#endif
