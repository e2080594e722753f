"""Particles of a LAMMPS dump drawn as ellipses: ``asph-plot particles DUMP``.

Each particle is the ellipsoid of its radii (along its own axes) turned by its
quaternion, as OVITO draws it (doc/compute_asph_atom.md, columns 24-30). The picture
is 2D: each ellipsoid's outline seen along one lab axis (its shadow), drawn back to
front, coloured by a dump column. Matplotlib's 3D surfaces would take minutes for the
tens of thousands of particles of the examples; the shadows take seconds.

The ellipsoid {x : x^T M^-1 x <= 1}, M = R diag(r^2) R^T, casts the shadow
{p : p^T M2^-1 p <= 1}, M2 the 2 x 2 block of M for the two axes in view: its
semi-axes are sqrt(eig(M2)).
"""

import os
import re

import numpy as np

from .common import pyplot, save_png


class DumpError(Exception):
    pass


AXES = {"x": 0, "y": 1, "z": 2}
VIEWS = ("xz", "yz", "xy")


def read_dump(path, frame=-1):
    """One frame of a text dump (dump custom / atom): dict with step, natoms, box
    (3 x 2), columns (list of names), data (natoms x ncols float array).
    frame: index among the file's frames (negative: from the end)."""
    starts = []
    try:
        with open(path) as f:
            pos = 0
            for line in iter(f.readline, ""):
                if line.startswith("ITEM: TIMESTEP"):
                    starts.append(pos)
                pos = f.tell()
            if not starts:
                raise DumpError("%s: not a LAMMPS text dump (no 'ITEM: TIMESTEP')" % path)
            if not -len(starts) <= frame < len(starts):
                raise DumpError("%s: frame %d asked, the file has %d (0..%d)"
                                % (path, frame, len(starts), len(starts) - 1))
            f.seek(starts[frame])
            return _read_frame(f, path)
    except UnicodeDecodeError:
        raise DumpError("%s: not a text dump (binary?)" % path) from None


def _read_frame(f, path):
    def item(name):
        line = f.readline()
        if not line.startswith("ITEM: " + name):
            raise DumpError("%s: expected 'ITEM: %s', found %r" % (path, name, line.strip()))
        return line

    try:
        item("TIMESTEP")
        step = int(f.readline().split()[0])
        item("NUMBER OF ATOMS")
        natoms = int(f.readline().split()[0])
        item("BOX BOUNDS")
        box = np.array([[float(v) for v in f.readline().split()[:2]] for _ in range(3)])
        cols = item("ATOMS").split()[2:]
        rows = [f.readline().split() for _ in range(natoms)]
        data = np.array(rows, dtype=float).reshape(natoms, len(cols))
    except (ValueError, IndexError) as e:
        raise DumpError("%s: malformed frame (%s)" % (path, e)) from None
    return {"step": step, "natoms": natoms, "box": box, "columns": cols, "data": data}


def find_shape_columns(columns, radii=None, quat=None):
    """Names of the three radius and the four quaternion (X Y Z W) columns, and a factor
    for the radii: explicit names; else compute asph/atom's c_ID[24..26] and
    c_ID[27..30]; else LAMMPS' ellipsoid shapex/y/z (diameters: factor 0.5) with
    quati quatj quatk quatw."""
    if radii or quat:
        if not (radii and quat) or len(radii) != 3 or len(quat) != 4:
            raise DumpError("give both --radii (3 columns) and --quat (4 columns, X Y Z W)")
        missing = [c for c in list(radii) + list(quat) if c not in columns]
        if missing:
            raise DumpError("columns not in the dump: %s" % " ".join(missing))
        return list(radii), list(quat), 1.0
    for c in columns:
        m = re.fullmatch(r"c_(\w+)\[24\]", c)
        if m:
            names = ["c_%s[%d]" % (m.group(1), k) for k in range(24, 31)]
            if all(n in columns for n in names):
                return names[:3], names[3:], 1.0
    lammps = ["shapex", "shapey", "shapez"], ["quati", "quatj", "quatk", "quatw"]
    if all(c in columns for c in lammps[0] + lammps[1]):
        return lammps[0], lammps[1], 0.5
    raise DumpError("no ellipsoid columns in the dump: write c_ID[24] ... c_ID[30] of "
                    "compute asph/atom (doc/compute_asph_atom.md), or give --radii and --quat")


def quat_matrix(q):
    """Rotation matrices (n x 3 x 3) of the quaternions q (n x 4, X Y Z W; normalised
    here, as OVITO does)."""
    q = np.atleast_2d(np.asarray(q, dtype=float))
    n = np.linalg.norm(q, axis=1)
    q = np.where(n[:, None] > 0, q / np.where(n > 0, n, 1.0)[:, None], [0, 0, 0, 1])
    x, y, z, w = q.T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1)],
        axis=1)


def ellipsoids(frame, radii=None, quat=None):
    """Positions (n x 3), radii (n x 3, along the particles' axes) and rotations
    (n x 3 x 3, columns = the particles' axes in the lab) of a frame."""
    cols = frame["columns"]
    rnames, qnames, factor = find_shape_columns(cols, radii, quat)
    try:
        pos = frame["data"][:, [cols.index(c) for c in ("x", "y", "z")]]
    except ValueError:
        raise DumpError("the dump has no x y z columns (unscaled positions)") from None
    r = factor * frame["data"][:, [cols.index(c) for c in rnames]]
    R = quat_matrix(frame["data"][:, [cols.index(c) for c in qnames]])
    return pos, r, R


def shadows(r, R, view="xz"):
    """The outlines seen along the axis not in `view`: semi-axes (n x 2, the larger
    first) and angle of the larger one from the horizontal axis (degrees)."""
    i, j = AXES[view[0]], AXES[view[1]]
    M = np.einsum("nak,nk,nbk->nab", R, r * r, R)
    M2 = M[:, [i, j]][:, :, [i, j]]
    lam, vec = np.linalg.eigh(M2)                        # ascending
    semi = np.sqrt(np.maximum(lam[:, ::-1], 0.0))
    angle = np.degrees(np.arctan2(vec[:, 1, 1], vec[:, 0, 1]))
    return semi, angle


def spacing(pos, sample=200, seed=0):
    """Median nearest-neighbour distance over a sample of particles."""
    if len(pos) < 2:
        return 1.0
    rng = np.random.default_rng(seed)
    idx = rng.choice(len(pos), size=min(sample, len(pos)), replace=False)
    d = np.linalg.norm(pos[idx, None, :] - pos[None, :, :], axis=2)
    d[np.arange(len(idx)), idx] = np.inf
    return float(np.median(d.min(axis=1)))


def particles_plot(dump, output, color="type", frame=-1, view="xz", scale="auto",
                   depth=None, radii=None, quat=None, cmap="viridis", crange=None, clabel=None,
                   size=(8, 4), dpi=100, title=None):
    """Draw one frame of `dump` as ellipses to the PNG `output`; returns (output, info)."""
    if view not in VIEWS:
        raise DumpError("view %r: one of %s" % (view, ", ".join(VIEWS)))
    fr = read_dump(dump, frame)
    if color not in fr["columns"]:
        raise DumpError("--color %s: not a column of the dump (%s)"
                        % (color, " ".join(fr["columns"])))
    pos, r, R = ellipsoids(fr, radii, quat)
    values = fr["data"][:, fr["columns"].index(color)]
    k = ({0, 1, 2} - {AXES[view[0]], AXES[view[1]]}).pop()
    keep = np.ones(len(pos), bool)
    if depth is not None:
        keep = (pos[:, k] >= depth[0]) & (pos[:, k] <= depth[1])
        if not keep.any():
            raise DumpError("no particle with %s in [%g, %g]" % ("xyz"[k], depth[0], depth[1]))
    pos, r, R, values = pos[keep], r[keep], R[keep], values[keep]
    if scale == "auto":
        big = np.median(r.max(axis=1))
        s = 0.5 * spacing(pos) / big if big > 0 else 1.0
    else:
        s = float(scale)
    semi, angle = shadows(s * r, R, view)
    order = np.argsort(-pos[:, k])                       # far (large depth) first
    plt = pyplot()
    from matplotlib.collections import EllipseCollection
    fig, ax = plt.subplots(figsize=size)
    i, j = AXES[view[0]], AXES[view[1]]
    discrete = not crange and np.allclose(values, np.round(values)) \
        and len(np.unique(values)) <= 10
    if discrete:
        levels = np.unique(values)
        from matplotlib.colors import ListedColormap
        cm = ListedColormap(plt.get_cmap("tab10").colors[:len(levels)])
        cvals = np.searchsorted(levels, values)
        norm = plt.Normalize(-0.5, len(levels) - 0.5)
    else:
        cm, cvals = plt.get_cmap(cmap), values
        lo, hi = crange if crange else (values.min(), values.max())
        norm = plt.Normalize(lo, hi if hi > lo else lo + 1)
    kw = dict(units="xy", offsets=pos[order][:, [i, j]], cmap=cm, norm=norm,
              edgecolors="0.2", linewidths=0.2)
    try:                                                 # matplotlib >= 3.6
        ec = EllipseCollection(2 * semi[order, 0], 2 * semi[order, 1], angle[order],
                               offset_transform=ax.transData, **kw)
    except TypeError:
        ec = EllipseCollection(2 * semi[order, 0], 2 * semi[order, 1], angle[order],
                               transOffset=ax.transData, **kw)
    ec.set_array(cvals[order])
    ax.add_collection(ec)
    pad = semi.max() if len(semi) else 0.0
    ax.set_xlim(pos[:, i].min() - pad, pos[:, i].max() + pad)
    ax.set_ylim(pos[:, j].min() - pad, pos[:, j].max() + pad)
    ax.set_aspect("equal")
    ax.set_xlabel(view[0])
    ax.set_ylabel(view[1])
    cb = fig.colorbar(ec, ax=ax, shrink=0.8)
    cb.set_label(clabel or color)
    if discrete:
        cb.set_ticks(range(len(levels)))
        cb.set_ticklabels(["%g" % v for v in levels])
    ax.set_title(title if title is not None else "%s, step %d, %d particles, radii x %.3g"
                 % (os.path.basename(dump), fr["step"], len(pos), s), fontsize=9)
    fig.tight_layout()
    out = save_png(fig, output, dpi)
    return out, {"step": fr["step"], "n": len(pos), "scale": s}
