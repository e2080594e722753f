"""Slider/substrate systems of coarse-grained alpha-SiO2 (doc/model.md section 9), as LAMMPS data
files for ``atom_style asph`` (units micro).

Lattice. The coarse-grained (CG) cell is spanned by (doc/model.md section 9, paper sec. 2.2)

    l_a = (0.7374, 0, 0),  l_b = (-0.3687, 0.7374, 0),  l_c = (0, 0, 0.7373)  um

and carries ONE CG particle: M_CG = n_x n_y n_z (3 m_Si + 6 m_O) = 1.061 pg is the mass
of n_x n_y n_z alpha-quartz unit cells (3 SiO2 each), and the CG cell is those n_x n_y n_z
unit cells (l_a = n_x a, l_b = n_x b_1 i + n_y b_2 j, l_c = n_z c), so
M_CG / |l_a x l_b . l_c| = 1.061 / 0.40091 = 2.6465 pg/um^3, the density 2.648 of
alpha-SiO2 (to the rounding of the printed cell). Two particles per cell would double
the density. Sites are r = i l_a + j l_b + k l_c: rows (fixed j) are l_b_y = 0.7374 um
apart in y and shifted by l_b_x = -a/2 in x from row to row, so a periodic box needs an
even number of rows (two rows shift by a whole l_a); layers are |l_c| apart in z.

Sizes are counts of lattice sites: ``nx`` particles per row, ``ny`` rows, ``nz`` layers.
In um (``size_from_um``) a length is read as the extent between the outermost particle
centres, n = round(L / spacing) + 1: the paper's y and z sizes are then whole numbers of
spacings (21.3839 = 29 x 0.737378, 36.1315 = 49 x 0.737378, 6.6356 = 9 x 0.737297 with
the unrounded n_y b_2 and n_z c), and its x sizes are not (33.7306 / 0.7374 = 45.74,
79.1151 / 0.7374 = 107.29). The paper's counts 9000 = 30 x 30 x 10 and
40000 = 80 x 50 x 10 fit its y and z sizes but not its x sizes; the builder builds what
the sizes say and reports both (doc/model.md section 9: the counts do not follow exactly).

Contact. The substrate is the lower body (periodic in x and y, its lowest layer held
fixed); the slider is a finite block above it, centred in x and y, on the same lattice
(each slider column above a substrate column). The initial gap is the vertical
distance between facing particles, |l_c| by default (the paper's "initial distance").

Sinusoidal contact (paper Fig. 5): z = N_am |l_c| sin(2 pi y / (N_wl |l_b|)), with
|l_b| = 0.7374 um (the paper's value, = the row spacing l_b_y; doc/model.md section 9 lattice
notes), y from the box's lower y edge. The paper gives this one profile for "the
contact" of its gouge-like systems, so by default (``rough="both"``) both facing
surfaces carry it: the lattice is cut along z_s(y) = z_m + N_am |l_c| sin(...), sites
below go to the substrate and sites above to the slider, so the slider's lower
surface is the substrate's upper surface one gap higher (conformal, interlocking).
``rough="substrate"`` roughens only the substrate (flat-bottomed slider resting on
the crests), ``rough="slider"`` only the slider (flat substrate). The surface is the
sinusoid sampled at each row and quantised to whole layers: a column's top substrate
site is the highest lattice site below z_s(y). z_m = (nz_sub - 1/2) |l_c| above the
bottom layer, so nz_sub is the substrate's thickness at the mean plane (its thickness
everywhere when smooth); nz_slider is the slider's thickness where it is thinnest
(everywhere when its lower surface is flat).
``wave_axis="x"`` turns the same wave to run along x, the sliding direction:
z = N_am |l_c| sin(2 pi x / (N_wl |l_a|)), sampled at each column (crests across the
sliding direction, not the paper's); the box must hold whole wavelengths in x.

Atom types:

    1  substrate bulk
    2  substrate contact layer
    3  substrate fixed bottom layer (lowest layer)
    4  slider bulk
    5  slider contact layer

A contact-layer particle is within ``contact_layers`` (default 1) layers of its own
body's contact surface or of the other body's facing surface (counted in lattice
layers before the ``gap`` shift), in its own column or in a neighbouring row's column
(rows j-1, j+1: the only other rows within r_cut = sqrt(2)|l_a| = 1.043 um). So the
flanks of a steep sinusoid and the slider's edge rows that face the other body join
the layer, and every particle within r_cut of the other body is in it (tested); for a
smooth contact the layer is exactly the facing layer of each body.

That is the "surface" layer. The "band" layer (doc/tools.md, ``band_masks``) is the band
the interface spans: every slider particle lower than the highest mobile substrate
particle + gap, every mobile substrate particle higher than the lowest slider particle
- gap; (1 + N_am) particles per column on average for a conformal wave. The groups
file names both (``write_groups``); the atom types are those of the surface layer.
"""

import json
import math
import os
import sys

import numpy as np

# doc/model.md section 9 (micro units: um, pg)
L_A = np.array([0.7374, 0.0, 0.0])
L_B = np.array([-0.3687, 0.7374, 0.0])
L_C = np.array([0.0, 0.0, 0.7373])
MASS = 1.061           # pg, one CG particle
RHO = 2.648            # pg/um^3 (g/cm^3)
U_DEFAULT = 0.0        # the paper gives no initial u (doc/model.md section 4); asph_shape doc uses 0
R_CUT = math.sqrt(2.0) * 0.7374
B_PAPER = 0.7374       # the paper's |l_b| in the sinusoid (= L_B[1])

A_X = L_A[0]           # spacing in a row
B_Y = L_B[1]           # row spacing
B_X = L_B[0]           # x shift from row to row (-A_X/2)
C_Z = L_C[2]           # layer spacing

# the paper's system (sec. 2.2), um: slider and substrate x, y, z
PAPER_SLIDER_UM = (33.7306, 21.3839, 6.6356)
PAPER_SUBSTRATE_UM = (79.1151, 36.1315, 6.6356)
PAPER_COUNTS = {"slider": 9000, "substrate": 40000}

TYPE_NAMES = {1: "substrate bulk", 2: "substrate contact layer",
              3: "substrate fixed bottom layer", 4: "slider bulk",
              5: "slider contact layer"}
GROUPS = [("substrate_bulk", [1]), ("substrate_contact", [2]), ("substrate_fixed", [3]),
          ("slider_bulk", [4]), ("slider_contact", [5]),
          ("substrate", [1, 2, 3]), ("substrate_mobile", [1, 2]), ("slider", [4, 5]),
          ("contact", [2, 5]), ("mobile", [1, 2, 4, 5])]


class BuildError(ValueError):
    """A set-up that cannot be built (the message says why and what would work)."""


def cell_volume():
    return float(abs(np.dot(np.cross(L_A, L_B), L_C)))


def size_from_um(lengths):
    """(Lx, Ly, Lz) in um, read as extents between outermost particle centres,
    -> (nx, ny, nz) site counts: n = round(L/spacing) + 1."""
    sp = (A_X, B_Y, C_Z)
    out = []
    for L, s in zip(lengths, sp):
        if not (L >= 0 and math.isfinite(L)):
            raise BuildError("size %r um: must be a finite length >= 0" % (L,))
        out.append(int(round(L / s)) + 1)
    return tuple(out)


def sinusoid(y, n_am, n_wl, axis="y"):
    """The paper's profile N_am |l_c| sin(2 pi y / (N_wl |l_b|)), um; with axis "x"
    the same wave along x, N_am |l_c| sin(2 pi x / (N_wl |l_a|)) (y is then x)."""
    if n_am == 0:
        return np.zeros_like(np.asarray(y, dtype=float))
    unit = B_PAPER if axis == "y" else A_X
    return n_am * C_Z * np.sin(2.0 * np.pi * np.asarray(y, dtype=float) / (n_wl * unit))


class System:
    """A built system: positions (N,3), types (N,), box, and what was asked for."""

    def __init__(self, x, types, box, info):
        self.x = x
        self.types = types
        self.box = box          # ((xlo,xhi),(ylo,yhi),(zlo,zhi))
        self.info = info

    def count(self, *types):
        return int(np.isin(self.types, types).sum())


def build(slider=(30, 30, 10), substrate=(80, 50, 10), n_am=0.0, n_wl=None,
          rough="both", gap=None, contact_layers=1, zpad=None, center=True,
          wave_axis="y"):
    """Build the system. slider, substrate: (nx, ny, nz) site counts.
    n_am, n_wl: the sinusoid (n_am = 0: smooth). rough: 'both' | 'substrate' | 'slider'.
    gap: vertical distance between facing particles (um, default |l_c|).
    contact_layers: thickness of each contact layer, in layers (>= 1).
    zpad: empty space below the substrate and above the slider (um, default 3 |l_c|)."""
    nxs, nys, nzs = (int(v) for v in substrate)
    nxl, nyl, nzl = (int(v) for v in slider)
    gap = C_Z if gap is None else float(gap)
    zpad = 3.0 * C_Z if zpad is None else float(zpad)
    contact_layers = int(contact_layers)
    n_am = float(n_am)
    _check(substrate=(nxs, nys, nzs), slider=(nxl, nyl, nzl), n_am=n_am, n_wl=n_wl,
           rough=rough, gap=gap, contact_layers=contact_layers, zpad=zpad,
           wave_axis=wave_axis)
    s = _Surfaces(nxs, nys, nzs, n_am, n_wl, rough, wave_axis)
    s.place_slider(nxl, nyl, nzl, center)
    xs, ts = s.substrate_sites(contact_layers)
    nsub = sum(len(t) for t in ts)
    more_x, more_t = s.slider_sites(contact_layers, gap)
    x = np.concatenate(xs + more_x)
    types = np.concatenate(ts + more_t).astype(int)
    zlo = -zpad if zpad > 0 else -1e-6
    zhi = float(x[:, 2].max()) + (zpad if zpad > 0 else 1e-6)
    box = ((0.0, s.Lx), (0.0, s.Ly), (zlo, zhi))
    info = _info(s, x, types, nsub, box, gap=gap, rough=rough, n_am=n_am, n_wl=n_wl,
                 wave_axis=wave_axis, contact_layers=contact_layers)
    system = System(x, types, box, info)
    system.band = band_masks(x, types, gap)
    for name, sel in (("slider", types >= 4), ("substrate", (types == 1) | (types == 2))):
        info["contact_counts"][name] = {
            "surface": int((types == (5 if name == "slider" else 2)).sum()),
            "band": int(system.band[name].sum()), "columns": n_columns(x[sel])}
    return system


def _check(substrate, slider, n_am, n_wl, rough, gap, contact_layers, zpad, wave_axis):
    """BuildError for a set-up that cannot be built (all but the amplitude's depth,
    which needs the surface: _Surfaces.place_slider)."""
    nxs, nys, nzs = substrate
    nxl, nyl, nzl = slider
    if min(nxs, nys) < 1 or nzs < 2:
        raise BuildError("substrate %d x %d x %d: need nx, ny >= 1 and nz >= 2 (a fixed "
                         "bottom layer and a contact layer)" % (nxs, nys, nzs))
    if min(nxl, nyl) < 1 or nzl < 2:
        raise BuildError("slider %d x %d x %d: need nx, ny >= 1 and nz >= 2 (bulk and "
                         "contact layer)" % (nxl, nyl, nzl))
    if nys % 2:
        raise BuildError("substrate ny = %d rows: must be even, since the lattice repeats "
                         "in y only every 2 rows (l_b is shifted by -|l_a|/2 in x); "
                         "use %d or %d" % (nys, nys - 1, nys + 1))
    if nxl > nxs or nyl > nys:
        raise BuildError("slider %d x %d sites is larger than the substrate %d x %d in x "
                         "or y" % (nxl, nyl, nxs, nys))
    if gap <= 0:
        raise BuildError("gap %g um: must be > 0" % gap)
    if contact_layers < 1:
        raise BuildError("contact_layers %d: must be >= 1" % contact_layers)
    if zpad < 0:
        raise BuildError("zpad %g um: must be >= 0" % zpad)
    if rough not in ("both", "substrate", "slider"):
        raise BuildError("rough %r: must be both, substrate or slider" % (rough,))
    if n_am < 0 or not math.isfinite(n_am):
        raise BuildError("N_am %r: must be >= 0" % (n_am,))
    if n_am > 0 and (n_wl is None or not (float(n_wl) > 0)):
        raise BuildError("N_wl %r: a sinusoidal contact needs N_wl > 0" % (n_wl,))
    if wave_axis not in ("x", "y"):
        raise BuildError("wave axis %r: must be x or y" % (wave_axis,))
    if (n_am > 0 and wave_axis == "x"
            and abs(nxs / float(n_wl) - round(nxs / float(n_wl))) > 1e-9):
        raise BuildError("a wave along x must be periodic in the box: NX_sub = %d sites "
                         "is not a whole number of wavelengths N_wl = %g |l_a|"
                         % (nxs, float(n_wl)))


def _row_x(j, i_lo, n):
    """x of the sites i_lo .. i_lo + n - 1 of row j: x = i a + j b_x (mod Lx), shifted
    by a/4 off the box edge."""
    frac = (0.25 - 0.5 * (j % 2)) % 1.0
    return (np.arange(i_lo, i_lo + n) + frac) * A_X


class _Surfaces:
    """The two facing surfaces, column by column (row j, site i): ktop, the highest
    substrate layer, and kbot, the lowest slider layer, conformal to the sinusoid."""

    def __init__(self, nxs, nys, nzs, n_am, n_wl, rough, wave_axis):
        self.nxs, self.nys, self.nzs = nxs, nys, nzs
        self.n_am = n_am
        self.Lx, self.Ly = nxs * A_X, nys * B_Y
        self.jrows = np.arange(nys)
        self.yrow = (self.jrows + 0.5) * B_Y
        # index of the highest substrate layer below z_s(y), or z_s(x) for the wave
        # along x
        xcol = np.array([_row_x(j, 0, nxs) for j in self.jrows])
        ycol = np.repeat(self.yrow[:, None], nxs, axis=1)
        zs = (nzs - 0.5) * C_Z + sinusoid(xcol if wave_axis == "x" else ycol, n_am, n_wl,
                                          wave_axis)
        p = np.ceil(zs / C_Z - 1e-9).astype(int) - 1
        self.p = p
        self.warnings = wave_warnings(p, n_am, n_wl)
        if rough == "both":
            self.ktop, self.kbot = p, p + 1
        elif rough == "substrate":
            self.ktop, self.kbot = p, np.full(p.shape, p.max() + 1)
        else:  # slider
            self.ktop = np.full(p.shape, nzs - 1)
            self.kbot = p - p.min() + nzs

    def place_slider(self, nxl, nyl, nzl, center):
        """The slider's first row j0 and site i0, its top layer; the depth of each
        column's contact with its neighbours (the contact layers' extent)."""
        nxs, nys, nzs = self.nxs, self.nys, self.nzs
        ktop, kbot = self.ktop, self.kbot
        self.nxl, self.nyl, self.nzl = nxl, nyl, nzl
        self.j0 = j0 = (nys - nyl) // 2 if center else 0
        self.i0 = i0 = (nxs - nxl) // 2 if center else 0
        self.ksl_top = int(kbot[j0:j0 + nyl, i0:i0 + nxl].max()) + nzl - 1
        if ktop.min() < 1:
            raise BuildError("substrate nz = %d layers is too thin for amplitude N_am = %g "
                             "(%.4g um): its surface reaches the fixed bottom layer; need "
                             "nz >= %d" % (nzs, self.n_am, self.n_am * C_Z,
                                           nzs + 1 - int(ktop.min())))
        # the columns within r_cut in the plane: its own, the two beside it in its row
        # and the two nearest in each neighbouring row (those are a/2 off in x: even rows
        # meet sites i-1, i of the odd rows, odd rows sites i, i+1 of the even rows)
        jj = np.arange(nys)[:, None, None]
        ii = np.arange(nxs)[None, :, None]
        dj = np.array([0, 0, 0, -1, -1, 1, 1])[None, None, :]
        dio = np.array([0, -1, 1, 0, 1, 0, 1])[None, None, :] * (jj % 2)
        die = np.array([0, -1, 1, -1, 0, -1, 0])[None, None, :] * (1 - jj % 2)
        nb_j, nb_i = jj + dj, ii + dio + die                       # unwrapped
        nb_jw, nb_iw = nb_j % nys, nb_i % nxs
        in_rows = (nb_jw >= j0) & (nb_jw < j0 + nyl)               # rows under the slider
        in_slider = (nb_j >= j0) & (nb_j < j0 + nyl) & (nb_i >= i0) & (nb_i < i0 + nxl)
        big = np.iinfo(int).max // 2
        self.sub_own = ktop[nb_jw, nb_iw].min(axis=2)
        self.sub_other = np.where(in_rows, kbot[nb_jw, nb_iw], big).min(axis=2)
        self.sl_own = np.where(in_slider, kbot[nb_jw, nb_iw], -big).max(axis=2)
        self.sl_other = ktop[nb_jw, nb_iw].max(axis=2)

    def substrate_sites(self, contact_layers):
        """Positions and types of the substrate, layer by layer of each row."""
        xs, ts = [], []
        nxs = self.nxs
        for j in self.jrows:
            xr = _row_x(j, 0, nxs)
            for k in range(0, int(self.ktop[j].max()) + 1):
                on = k <= self.ktop[j]
                t = np.where((k > self.sub_own[j] - contact_layers)
                             | (k > self.sub_other[j] - 1 - contact_layers), 2, 1)
                if k == 0:
                    t = np.full(nxs, 3)
                xs.append(np.column_stack([xr, np.full(nxs, self.yrow[j]),
                                           np.full(nxs, k * C_Z)])[on])
                ts.append(t[on])
        return xs, ts

    def slider_sites(self, contact_layers, gap):
        """Positions and types of the slider, `gap` above the substrate."""
        xs, ts = [], []
        nxl, i0 = self.nxl, self.i0
        shift = np.array([0.0, 0.0, gap - C_Z])
        sl_cols = slice(i0, i0 + nxl)
        for j in np.arange(self.j0, self.j0 + self.nyl):
            xr = _row_x(j, i0, nxl)
            kb = self.kbot[j, sl_cols]
            for k in range(int(kb.min()), self.ksl_top + 1):
                on = k >= kb
                t = np.where((k < self.sl_own[j, sl_cols] + contact_layers)
                             | (k < self.sl_other[j, sl_cols] + 1 + contact_layers), 5, 4)
                xs.append((np.column_stack([xr, np.full(nxl, self.yrow[j]),
                                            np.full(nxl, k * C_Z)]) + shift)[on])
                ts.append(t[on])
        return xs, ts


def _info(s, x, types, nsub, box, gap, rough, n_am, n_wl, wave_axis, contact_layers):
    """What was built (System.info; contact_counts filled by build)."""
    sub_top = s.ktop * C_Z
    info = {
        "lattice": {"l_a": L_A.tolist(), "l_b": L_B.tolist(), "l_c": L_C.tolist(),
                    "particles_per_cell": 1, "cell_volume_um3": cell_volume(),
                    "mass_pg": MASS, "mass_over_cell_volume": MASS / cell_volume()},
        "substrate_sites": [s.nxs, s.nys, s.nzs],
        "slider_sites": [s.nxl, s.nyl, s.nzl],
        "box": [list(b) for b in box],
        "counts": {"substrate": int(nsub), "slider": int(len(types) - nsub),
                   "total": int(len(types)),
                   "by_type": {str(t): int((types == t).sum()) for t in range(1, 6)}},
        "gap_um": gap, "rough": rough if n_am > 0 else "none",
        "N_am": n_am, "N_wl": (float(n_wl) if n_wl is not None else None),
        "amplitude_um": n_am * C_Z,
        "wavelength_um": (float(n_wl) * B_PAPER if n_wl else None),
        "wave_axis": wave_axis,
        "contact_layers": contact_layers,
        "slider_origin_sites": [int(s.i0), int(s.j0)],
        "substrate_top_z_range_um": [float(sub_top.min()), float(sub_top.max())],
    }
    info["contact_counts"] = {}
    info["warnings"] = s.warnings
    if n_am > 0:
        p = s.p
        info["wave_layers"] = float(p.max() - p.min()) / 2.0
        lam = float(n_wl) * B_PAPER
        info["max_slope"] = 2 * math.pi * n_am * C_Z / lam
        info["mean_abs_slope"] = 4 * n_am * C_Z / lam        # mean |dz/ds| of the sinusoid
        # a wave along x is refused unless periodic in x; it is constant along y
        info["periodic_in_y"] = bool(wave_axis == "x"
                                     or abs(s.Ly / lam - round(s.Ly / lam)) < 1e-9)
    return info


def wave_warnings(p, n_am, n_wl):
    """A wave sampled at too few sites per wavelength spans fewer whole layers than
    the amplitude asks for (peak to peak 2 N_am, p: the quantised surface): say so."""
    if n_am <= 0:
        return []
    have, want = int(p.max() - p.min()), int(math.floor(2.0 * n_am + 1e-9))
    if have >= want:
        return []
    return ["the wavelength N_wl = %g lattice spacings is too short for the lattice "
            "to carry the amplitude N_am = %g: the quantised wave spans %d layers peak "
            "to peak, not %d (amplitude %.3g layers); its contact band is smaller than "
            "(1 + N_am) particles per column" % (n_wl, n_am, have, want, have / 2.0)]


def band_masks(x, types, gap):
    """The contact band (doc/tools.md, asph-build): every slider particle lower than
    the highest mobile substrate particle + gap, every mobile substrate particle higher
    than the lowest slider particle - gap (gap: the built vertical distance between
    facing particles, |l_c| by default). For a flat contact: the two facing layers."""
    sl, sub = types >= 4, (types == 1) | (types == 2)
    tol = 1e-6 * C_Z
    z = x[:, 2]
    return {"slider": sl & (z <= z[sub].max() + gap + tol),
            "substrate": sub & (z >= z[sl].min() - gap - tol)}


def n_columns(x):
    """Number of distinct (x, y) columns of the positions x."""
    return int(len(np.unique(np.round(x[:, :2], 6), axis=0)))


def id_ranges(mask):
    """Runs of True in mask as 1-based inclusive atom-ID ranges [(first, last), ...]."""
    m = np.concatenate([[False], np.asarray(mask, dtype=bool), [False]]).astype(int)
    d = np.diff(m)
    first, last = np.flatnonzero(d == 1) + 1, np.flatnonzero(d == -1)
    return list(zip(first.tolist(), last.tolist()))


def paper_comparison(system):
    c = system.info["counts"]
    return {k: {"built": c[k], "paper": PAPER_COUNTS[k],
                "ratio": c[k] / PAPER_COUNTS[k]} for k in ("slider", "substrate")}


def write_data(system, path, rho=RHO, u=U_DEFAULT, mass=MASS, title=None):
    """LAMMPS data file, atom_style asph: id type rho u x y z x0 y0 z0 (x0 = x)."""
    if not rho > 0:
        raise BuildError("rho %r: must be > 0" % (rho,))
    if not u >= 0:
        raise BuildError("u %r: must be >= 0" % (u,))
    if not mass > 0:
        raise BuildError("mass %r: must be > 0" % (mass,))
    (xlo, xhi), (ylo, yhi), (zlo, zhi) = system.box
    n = len(system.types)
    title = title or "ASPH-TRIBO slider/substrate, CG alpha-SiO2 (asph-build)"
    with open(path, "w") as f:
        f.write("LAMMPS data file: %s\n\n" % title.replace("\n", " "))
        f.write("%d atoms\n5 atom types\n\n" % n)
        f.write("%.10g %.10g xlo xhi\n%.10g %.10g ylo yhi\n%.10g %.10g zlo zhi\n\n"
                % (xlo, xhi, ylo, yhi, zlo, zhi))
        f.write("Masses\n\n")
        for t in range(1, 6):
            f.write("%d %.10g # %s\n" % (t, mass, TYPE_NAMES[t]))
        f.write("\nAtoms # asph\n\n")
        rows = np.column_stack([np.arange(1, n + 1), system.types])
        for (i, t), (x, y, z) in zip(rows, system.x):
            f.write("%d %d %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g\n"
                    % (i, t, rho, u, x, y, z, x, y, z))


def write_groups(path, data_name="", system=None, per_line=8):
    """An include file defining the groups by type (see GROUPS) and, given the system,
    the two contact layers by name: <body>_contact_surface (types 2, 5, the same atoms
    as <body>_contact) and <body>_contact_band (by atom ID ranges, see band_masks)."""
    with open(path, "w") as f:
        f.write("# groups of %s by atom type (written by asph-build)\n" % (data_name or
                                                                           "the data file"))
        for name, types in GROUPS:
            f.write("group %-17s type %s\n" % (name, " ".join(map(str, types))))
        if system is None:
            return
        f.write("# the contact layers: surface (types 2, 5) and band (atoms within the "
                "gap of the\n# other body's extreme particle); in.slide's -var layer "
                "picks one (doc/tools.md)\n")
        for body, t in (("substrate", 2), ("slider", 5)):
            f.write("group %s_contact_surface type %d\n" % (body, t))
        for body in ("substrate", "slider"):
            r = ["%d" % a if a == b else "%d:%d" % (a, b)
                 for a, b in id_ranges(system.band[body])]
            for k in range(0, len(r), per_line):
                f.write("group %s_contact_band id %s\n"
                        % (body, " ".join(r[k:k + per_line])))


def report(system, compare_paper=False):
    """A human-readable account of what was built."""
    i = system.info
    c = i["counts"]
    (xlo, xhi), (ylo, yhi), (zlo, zhi) = system.box
    lines = [
        "lattice: l_a = (0.7374, 0, 0), l_b = (-0.3687, 0.7374, 0), l_c = (0, 0, 0.7373) um;"
        " one CG particle per cell",
        "  cell volume %.5f um^3, M/V = %.4f pg/um^3 (alpha-SiO2: 2.648)"
        % (i["lattice"]["cell_volume_um3"], i["lattice"]["mass_over_cell_volume"]),
        "substrate: %d x %d x %d sites (x, y, z), slider: %d x %d x %d"
        % (tuple(i["substrate_sites"]) + tuple(i["slider_sites"])),
        "box: x %.6g %.6g (p), y %.6g %.6g (p), z %.6g %.6g (use boundary p p f or p p s)"
        % (xlo, xhi, ylo, yhi, zlo, zhi),
        "gap: %.6g um; contact: %s" % (
            i["gap_um"], "smooth" if i["N_am"] == 0 else
            "sinusoidal along %s, N_am = %g (A = %.6g um), N_wl = %g (lambda = %.6g um), "
            "on %s, max slope %.3g%s" % (i["wave_axis"], i["N_am"], i["amplitude_um"],
                                         i["N_wl"], i["wavelength_um"], i["rough"],
                                         i["max_slope"],
                                         "" if i["periodic_in_y"] else
                                         "; WARNING: box y length is not a multiple "
                                         "of lambda")),
        "counts: substrate %d, slider %d, total %d" % (c["substrate"], c["slider"],
                                                       c["total"]),
    ]
    for t in range(1, 6):
        lines.append("  type %d %-30s %d" % (t, TYPE_NAMES[t], c["by_type"][str(t)]))
    cc = i.get("contact_counts")
    if cc:
        lines.append("contact layers (surface / band): " + ", ".join(
            "%s %d / %d (%.4g / %.4g per column)" % (
                b, cc[b]["surface"], cc[b]["band"], cc[b]["surface"] / cc[b]["columns"],
                cc[b]["band"] / cc[b]["columns"]) for b in ("slider", "substrate")))
    for w in i.get("warnings", []):
        lines.append("WARNING: " + w)
    if compare_paper:
        for k, v in paper_comparison(system).items():
            lines.append("  paper's %s: %d particles; built %d (ratio %.3f)"
                         % (k, v["paper"], v["built"], v["ratio"]))
    return "\n".join(lines)


def _parser():
    import argparse

    from . import add_version

    ap = argparse.ArgumentParser(
        prog="asph-build",
        description="Build a slider/substrate system of coarse-grained alpha-SiO2 "
        "(one CG particle per cell l_a, l_b, l_c of doc/model.md section 9; mass 1.061 pg) and write "
        "a LAMMPS data file for atom_style asph (units micro) plus an include file of "
        "group commands. Atom types: 1 substrate bulk, 2 substrate contact layer, "
        "3 substrate fixed bottom layer, 4 slider bulk, 5 slider contact layer. The "
        "groups file also names two readings of the contact layers: "
        "<body>_contact_surface (types 2, 5) and <body>_contact_band (the band the "
        "interface spans, by atom ID), for in.slide's -var layer surface|band.",
        epilog="Examples:\n  asph-build -o slab.data --paper\n"
        "  asph-build -o small.data --slider 12 12 5 --substrate 24 20 5\n"
        "  asph-build -o rough.data --slider 30 30 10 --substrate 60 40 12 "
        "--n-am 3 --n-wl 40\nSee doc/tools.md.",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    add_version(ap)
    ap.add_argument("-o", "--output", required=True, help="data file to write")
    ap.add_argument("--slider", nargs=3, type=float, metavar=("NX", "NY", "NZ"),
                    help="slider size: sites per row, rows, layers (default 30 30 10), "
                    "or lengths in um with --um")
    ap.add_argument("--substrate", nargs=3, type=float, metavar=("NX", "NY", "NZ"),
                    help="substrate size, as --slider (default 80 50 10); NY must be even")
    ap.add_argument("--um", action="store_true",
                    help="read --slider/--substrate as extents in um between the outermost "
                    "particle centres: n = round(L/spacing) + 1")
    ap.add_argument("--paper", action="store_true",
                    help="the paper's sizes: slider 33.7306 x 21.3839 x 6.6356 um, substrate "
                    "79.1151 x 36.1315 x 6.6356 um (as extents); reports the counts against "
                    "the paper's 9000 / 40000")
    ap.add_argument("--n-am", type=float, default=0.0,
                    help="sinusoid amplitude in units of |l_c| (N_am; 0 = smooth, default)")
    ap.add_argument("--n-wl", type=float, default=None,
                    help="sinusoid wavelength in units of |l_b| = 0.7374 um (N_wl)")
    ap.add_argument("--wave-axis", choices=("y", "x"), default="y",
                    help="direction of the sinusoid: y (the paper's, across the rows, "
                    "grooves along the sliding direction; default) or x (z = N_am |l_c| "
                    "sin(2 pi x / (N_wl |l_a|)), crests across the sliding direction; "
                    "NX of the substrate must be a multiple of N_wl)")
    ap.add_argument("--rough", choices=("both", "substrate", "slider"), default="both",
                    help="which surface carries the sinusoid: both facing surfaces "
                    "(conformal contact, default), only the substrate, or only the slider")
    ap.add_argument("--gap", type=float, default=None,
                    help="initial vertical distance between facing particles, um "
                    "(default |l_c| = 0.7373)")
    ap.add_argument("--contact-layers", type=int, default=1,
                    help="contact-layer thickness in layers (default 1)")
    ap.add_argument("--zpad", type=float, default=None,
                    help="empty space below the substrate and above the slider in the box, "
                    "um (default 3 |l_c|)")
    ap.add_argument("--u", type=float, default=U_DEFAULT,
                    help="specific internal energy written for every particle (default 0: "
                    "the paper gives none)")
    ap.add_argument("--rho", type=float, default=RHO, help="density (default 2.648)")
    ap.add_argument("--mass", type=float, default=MASS, help="particle mass, pg (default "
                    "1.061)")
    ap.add_argument("--groups", default=None,
                    help="include file of group commands (default OUTPUT with .groups)")
    ap.add_argument("--info", default=None,
                    help="also write what was built as JSON to this file")
    return ap


def _sizes(a):
    """(slider, substrate) site counts from the options --paper, --slider,
    --substrate, --um."""
    if a.paper:
        return size_from_um(PAPER_SLIDER_UM), size_from_um(PAPER_SUBSTRATE_UM)
    sl = a.slider or (30, 30, 10)
    su = a.substrate or (80, 50, 10)
    if a.um:
        return size_from_um(sl), size_from_um(su)
    for v in list(sl) + list(su):
        if v != int(v):
            raise BuildError("size %g: site counts must be whole numbers "
                             "(use --um for lengths)" % v)
    return sl, su


def main(argv=None):
    ap = _parser()
    a = ap.parse_args(argv)
    try:
        sl, su = _sizes(a)
        system = build(sl, su, n_am=a.n_am, n_wl=a.n_wl, rough=a.rough, gap=a.gap,
                       contact_layers=a.contact_layers, zpad=a.zpad,
                       wave_axis=a.wave_axis)
        for path in (a.output, a.groups, a.info):
            if path:    # an output in a missing folder: the folder is made, as in every tool
                os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
        write_data(system, a.output, rho=a.rho, u=a.u, mass=a.mass)
    except (BuildError, OSError) as e:
        ap.exit(2, "asph-build: error: %s\n" % e)
    groups = a.groups or (os.path.splitext(a.output)[0] + ".groups")
    write_groups(groups, os.path.basename(a.output), system)
    for w in system.info["warnings"]:
        sys.stderr.write("asph-build: WARNING: %s\n" % w)
    system.info["data_file"] = a.output
    system.info["groups_file"] = groups
    system.info["u"] = a.u
    system.info["rho"] = a.rho
    if a.info:
        with open(a.info, "w") as f:
            json.dump(system.info, f, indent=1)
    print(report(system, compare_paper=a.paper))
    print("wrote %s and %s (include it after read_data)" % (a.output, groups))
    return 0
