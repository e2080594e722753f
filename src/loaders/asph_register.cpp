/* ASPH-TRIBO: style table and registration; see asph_register.h. */

#include "asph_register.h"

#include "asph_clear_hook.h"
#include "asph_compat.h"
#include "asph_shape.h"
#include "atom_vec_asph.h"
#include "command_plugin_shim.h"
#include "fix_asph.h"
#include "pair_asph.h"
#include "compute_asph_atom.h"
#include "compute_tribo_energy.h"
#include "compute_tribo_friction.h"
#include "fix_tribo_contact.h"
#include "fix_tribo_damp.h"
#include "fix_tribo_spring.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "input.h"
#include "lammpsplugin.h"
#include "modify.h"
#include "utils.h"

#include <cstring>

// LAMMPS_PLUGIN_PATH: PLUGIN auto-loads *plugin.so at start and after `clear` (2022+)
#define ASPHTRIBO_LAMMPS_PLUGIN_AUTOLOAD (ASPHTRIBO_LAMMPS_VERSION >= 20220623)

using namespace LAMMPS_NS;

namespace {

template <class T> void *make1(void *lmp)
{
  return (void *) new T((LAMMPS *) lmp);
}
template <class T> void *make2(void *lmp, int narg, char **arg)
{
  return (void *) new T((LAMMPS *) lmp, narg, arg);
}

struct Style {
  const char *kind;    // atom, pair, fix, compute, command
  const char *name;
  const char *info;
  lammpsplugin_factory1 *make1;    // atom, pair, command: T(LAMMPS *)
  lammpsplugin_factory2 *make2;    // fix, compute: T(LAMMPS *, narg, arg)
};

// Every style of the package, in the order `plugin list` shows them.
const Style styles[] = {
    {"atom", "asph", "ASPH solid: rho, u, G, S, x0", &make1<AtomVecASPH>, nullptr},
    {"pair", "asph", "ASPH solid: forces, drho, du, L, dS/dt, dG/dt", &make1<PairASPH>, nullptr},
    {"fix", "asph", "ASPH time integration of x, v, rho, u, S, G", nullptr, &make2<FixASPH>},
    {"command", "asph_shape", "set ASPH kernel shape G (eq. 7-9)", &make1<ASPHShape>, nullptr},
    {"compute", "asph/atom", "per-atom G, S, rho, u, p, c, kernel ellipsoid (OVITO)", nullptr,
     &make2<ComputeASPHAtom>},
    {"fix", "tribo/spring", "PT springs and load (eq. 18)", nullptr, &make2<FixTriboSpring>},
    {"fix", "tribo/damp", "dissipation to a velocity (eq. 17)", nullptr, &make2<FixTriboDamp>},
    {"fix", "tribo/contact", "contact springs (eq. 19)", nullptr, &make2<FixTriboContact>},
    {"compute", "tribo/friction", "mu (eq. 20-22)", nullptr, &make2<ComputeTriboFriction>},
    {"compute", "tribo/energy", "energy balance of a sliding run", nullptr,
     &make2<ComputeTriboEnergy>},
};

bool present(LAMMPS *lmp, const Style &s)
{
  const std::string name = s.name;
  if (!strcmp(s.kind, "atom")) return lmp->atom->avec_map->count(name) > 0;
  if (!strcmp(s.kind, "pair")) return lmp->force->pair_map->count(name) > 0;
  if (!strcmp(s.kind, "fix")) return lmp->modify->fix_map->count(name) > 0;
  if (!strcmp(s.kind, "compute")) return lmp->modify->compute_map->count(name) > 0;
  return lmp->input->command_map->count(name) > 0;
}

void insert(LAMMPS *lmp, const Style &s)
{
  const std::string name = s.name;
  if (!strcmp(s.kind, "atom"))
    (*lmp->atom->avec_map)[name] = (Atom::AtomVecCreator) s.make1;
  else if (!strcmp(s.kind, "pair"))
    (*lmp->force->pair_map)[name] = (Force::PairCreator) s.make1;
  else if (!strcmp(s.kind, "fix"))
    (*lmp->modify->fix_map)[name] = (Modify::FixCreator) s.make2;
  else if (!strcmp(s.kind, "compute"))
    (*lmp->modify->compute_map)[name] = (Modify::ComputeCreator) s.make2;
  else
    (*lmp->input->command_map)[name] = (Input::CommandCreator) s.make1;
}

void reregister_after_clear(void *lmp)
{
  asphtribo::register_styles((LAMMPS *) lmp);
}

}    // namespace

int asphtribo::register_styles(LAMMPS *lmp, void *regfunc, void *handle)
{
  int added = 0;
  for (const Style &s : styles) {
    if (present(lmp, s)) continue;
    if (regfunc && strcmp(s.kind, "atom") != 0) {
      // LAMMPS' registry has no atom-style kind: those go straight into the map
      lammpsplugin_t p;
      p.version = lmp->version;
      p.style = s.kind;
      p.name = s.name;
      p.info = s.info;
      p.author = "ASPH-TRIBO developers";
      if (s.make1)
        p.creator.v1 = s.make1;
      else
        p.creator.v2 = s.make2;
      p.handle = handle;
      ((lammpsplugin_regfunc) regfunc)(&p, (void *) lmp);
    } else {
      insert(lmp, s);
    }
    ++added;
  }
  // LAMMPS without the PLUGIN package: accept `plugin load asphtriboplugin.so`
  if (!lmp->input->command_map->count("plugin")) {
    (*lmp->input->command_map)["plugin"] = (Input::CommandCreator) &make1<CommandPluginShim>;
  }
  return added;
}

std::string asphtribo::style_summary()
{
  std::string out;
  for (const Style &s : styles) {
    if (!out.empty()) out += ", ";
    out += std::string(s.kind) + " style " + s.name;
  }
  return out;
}

int asphtribo::install_clear_hook()
{
  return install_post_create_hook(&reregister_after_clear);
}

void asphtribo::load(LAMMPS *lmp, const char *how, void *regfunc, void *handle)
{
  const int added = register_styles(lmp, regfunc, handle);
#if ASPHTRIBO_LAMMPS_PLUGIN_AUTOLOAD
  // LAMMPS 2022+: `clear` unloads every plugin, and LAMMPS_PLUGIN_PATH loads them
  // again after it; a plugin follows that native life cycle, unhooked
  const bool hook = strcmp(how, "plugin") != 0;
#else
  const bool hook = true;
#endif
  const int slots = hook ? install_clear_hook() : -1;
  if (lmp->comm->me != 0) return;
  utils::logmesg(lmp, "ASPH-TRIBO {} loaded ({}{}) into LAMMPS {}: {}\n", VERSION, how,
                 added ? "" : ", styles present already", lmp->version, style_summary());
  if (slots == 0)
    lmp->error->warning(FLERR, "ASPH-TRIBO cannot hook LAMMPS::post_create() in this LAMMPS "
                          "(statically linked?): its styles will not survive 'clear'");
}
