/* ASPH-TRIBO: keep the package's styles across `clear`.

   LAMMPS' `clear` deletes and re-creates Force, Modify and Atom, and with them
   every style map; in 29Sep2021 it also unloads every plugin. After re-creating
   them, Input::clear() calls LAMMPS::post_create(), and so does the LAMMPS
   constructor. Both calls go through the PLT of the LAMMPS shared library, so the
   package redirects that one GOT slot to a function that calls the original and
   then registers the styles again. This is the only version-dependent trick of
   the loading code; it is kept here, with its symbol name. */

#ifndef ASPHTRIBO_CLEAR_HOOK_H
#define ASPHTRIBO_CLEAR_HOOK_H

namespace asphtribo {

typedef void (*PostCreateCallback)(void *lmp);

// Redirect LAMMPS::post_create() in every loaded object that calls it through
// its GOT, so that `after` runs after each call. Idempotent. Returns the number
// of GOT slots that point at the hook (0: the styles will not survive `clear`,
// e.g. for a statically linked LAMMPS).
int install_post_create_hook(PostCreateCallback after);

}    // namespace asphtribo

#endif
