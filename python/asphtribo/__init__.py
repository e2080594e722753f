"""ASPH-TRIBO in LAMMPS' Python module (Debian's python3-lammps).

    from lammps import lammps
    import asphtribo
    lmp = asphtribo.load(lammps())      # or: lmp = asphtribo.lammps()
    lmp.command("atom_style asph")

The styles are registered in the instance through the plugin library
(ctypes, the instance's handle) and stay registered after ``clear``.
"""

import ctypes
import os

from . import _config

__version__ = _config.VERSION

_lib = None


def plugin_path():
    """Path of asphtriboplugin.so (override with $ASPHTRIBO_PLUGIN)."""
    return os.environ.get("ASPHTRIBO_PLUGIN", _config.PLUGIN)


def _library():
    # loaded only once an instance exists: the plugin takes LAMMPS' symbols
    # from the liblammps that python3-lammps loaded with RTLD_GLOBAL
    global _lib
    if _lib is None:
        _lib = ctypes.CDLL(plugin_path(), mode=ctypes.RTLD_GLOBAL)
        _lib.asphtribo_register.argtypes = [ctypes.c_void_p]
        _lib.asphtribo_register.restype = ctypes.c_int
        _lib.asphtribo_version.restype = ctypes.c_char_p
    return _lib


def load(lmp):
    """Register ASPH-TRIBO's styles in the lammps.lammps() instance `lmp`; returns it."""
    handle = getattr(lmp, "lmp", None)
    if handle is None or getattr(handle, "value", handle) is None:
        raise ValueError("asphtribo.load: expected an open lammps.lammps() instance")
    if _library().asphtribo_register(handle) != 0:
        raise RuntimeError("asphtribo.load: registration failed")
    return lmp


def lammps(*args, **kwargs):
    """lammps.lammps(*args, **kwargs) with ASPH-TRIBO's styles registered."""
    from lammps import lammps as _lammps

    return load(_lammps(*args, **kwargs))
