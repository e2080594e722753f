/* ASPH-TRIBO: GOT redirection of LAMMPS::post_create(); see asph_clear_hook.h. */

#include "asph_clear_hook.h"

#include <cstdint>
#include <cstring>
#include <dlfcn.h>
#include <elf.h>
#include <link.h>
#include <sys/mman.h>
#include <unistd.h>

namespace {

// Itanium C++ ABI name of LAMMPS_NS::LAMMPS::post_create(); a non-virtual member
// function, so it is called as a plain function taking `this`.
const char *const kPostCreate = "_ZN9LAMMPS_NS6LAMMPS11post_createEv";

typedef void (*PostCreateFn)(void *);
PostCreateFn original = nullptr;
asphtribo::PostCreateCallback callback = nullptr;
int nslots = 0;

void hooked_post_create(void *lmp)
{
  original(lmp);
  if (callback) callback(lmp);
}

#if defined(__x86_64__)
const unsigned kJumpSlot = R_X86_64_JUMP_SLOT, kGlobDat = R_X86_64_GLOB_DAT;
#elif defined(__aarch64__)
const unsigned kJumpSlot = R_AARCH64_JUMP_SLOT, kGlobDat = R_AARCH64_GLOB_DAT;
#else
#error "ASPH-TRIBO's clear hook supports x86_64 and aarch64 (RELA) only"
#endif

// glibc relocates d_ptr in memory on these targets; be safe if it did not.
ElfW(Addr) absolute(ElfW(Addr) base, ElfW(Addr) p) { return p < base ? p + base : p; }

void write_slot(void **slot, const dl_phdr_info *info)
{
  if (*slot == (void *) &hooked_post_create) {
    ++nslots;
    return;
  }
  // a slot inside PT_GNU_RELRO is read-only after relocation (full RELRO)
  bool relro = false;
  for (int i = 0; i < info->dlpi_phnum; ++i) {
    const ElfW(Phdr) &ph = info->dlpi_phdr[i];
    auto lo = info->dlpi_addr + ph.p_vaddr;
    if (ph.p_type == PT_GNU_RELRO && (ElfW(Addr)) slot >= lo && (ElfW(Addr)) slot < lo + ph.p_memsz)
      relro = true;
  }
  long page = sysconf(_SC_PAGESIZE);
  void *start = (void *) ((uintptr_t) slot & ~(uintptr_t) (page - 1));
  if (relro && mprotect(start, page, PROT_READ | PROT_WRITE) != 0) return;
  *slot = (void *) &hooked_post_create;
  if (relro) mprotect(start, page, PROT_READ);
  ++nslots;
}

int patch_object(dl_phdr_info *info, size_t, void *)
{
  const ElfW(Dyn) *dyn = nullptr;
  for (int i = 0; i < info->dlpi_phnum; ++i)
    if (info->dlpi_phdr[i].p_type == PT_DYNAMIC)
      dyn = (const ElfW(Dyn) *) (info->dlpi_addr + info->dlpi_phdr[i].p_vaddr);
  if (!dyn) return 0;

  const ElfW(Sym) *symtab = nullptr;
  const char *strtab = nullptr;
  const ElfW(Rela) *rel[2] = {nullptr, nullptr};
  size_t relsz[2] = {0, 0};
  for (const ElfW(Dyn) *d = dyn; d->d_tag != DT_NULL; ++d) {
    switch (d->d_tag) {
      case DT_SYMTAB: symtab = (const ElfW(Sym) *) absolute(info->dlpi_addr, d->d_un.d_ptr); break;
      case DT_STRTAB: strtab = (const char *) absolute(info->dlpi_addr, d->d_un.d_ptr); break;
      case DT_JMPREL: rel[0] = (const ElfW(Rela) *) absolute(info->dlpi_addr, d->d_un.d_ptr); break;
      case DT_PLTRELSZ: relsz[0] = d->d_un.d_val; break;
      case DT_RELA: rel[1] = (const ElfW(Rela) *) absolute(info->dlpi_addr, d->d_un.d_ptr); break;
      case DT_RELASZ: relsz[1] = d->d_un.d_val; break;
      default: break;
    }
  }
  if (!symtab || !strtab) return 0;
  for (int k = 0; k < 2; ++k) {
    if (!rel[k]) continue;
    for (size_t n = 0; n < relsz[k] / sizeof(ElfW(Rela)); ++n) {
      const ElfW(Rela) &r = rel[k][n];
      unsigned type = ELF64_R_TYPE(r.r_info);
      if (type != kJumpSlot && type != kGlobDat) continue;
      unsigned isym = ELF64_R_SYM(r.r_info);
      if (isym == 0 || strcmp(strtab + symtab[isym].st_name, kPostCreate) != 0) continue;
      write_slot((void **) (info->dlpi_addr + r.r_offset), info);
    }
  }
  return 0;
}

}    // namespace

int asphtribo::install_post_create_hook(PostCreateCallback after)
{
  callback = after;
  if (!original) {
    original = (PostCreateFn) dlsym(RTLD_DEFAULT, kPostCreate);
    if (!original) return 0;
  }
  nslots = 0;
  dl_iterate_phdr(patch_object, nullptr);
  return nslots;
}
