"""Pure-numpy reference of the ASPH kernel (paper eq. 10-11) and of the initial shape
tensor (eq. 7-9 with the element-(3,1) erratum), to cross-check the C++ math layer
(src/ASPH-TRIBO/asph_math.h). Same formulas, no LAMMPS.

    >>> G = shape_G(0.2, 0.2, 0.1, 10.0, 25.0, 60.0)
    >>> bool(np.allclose(np.sort(np.linalg.eigvalsh(G)), [0.1, 0.2, 0.2]))
    True
    >>> w, g, eta2 = kernel_side(G, np.array([1.0, -2.0, 0.5]))
    >>> w > 0 and g.shape == (3,)
    True
"""

import math

import numpy as np


def kernel_norm(alpha_W):
    """alpha_W^(3/4) / (pi Gamma(3/4)): makes the integral of W over space 1 (eq. 10)."""
    return alpha_W**0.75 / (math.pi * math.gamma(0.75))


def default_eta_cut(alpha_W, ratio=1.0e-6):
    """|eta| where W/W(0) = ratio (3.43 for alpha_W = 0.1)."""
    return (math.log(1.0 / ratio) / alpha_W) ** 0.25


def cutoff_semi_axis(G, eta_cut):
    """Largest real-space semi-axis of |G r| < eta_cut: eta_cut / lambda_min(G)."""
    return eta_cut / np.linalg.eigvalsh(0.5 * (G + G.T))[0]


def W(eta2, detG, alpha_W, norm=None):
    """Eq. 10 with eta2 = |eta|^2."""
    if norm is None:
        norm = kernel_norm(alpha_W)
    return norm * detG * np.exp(-alpha_W * np.asarray(eta2) ** 2)


def kernel_side(G, r, alpha_W=0.1, eta_cut=None):
    """W(G r_ij), grad_i W (eq. 11: -4 alpha_W W |eta|^2 G^T eta) and |eta|^2.

    r has shape (3,) or (N, 3) with r_ij = x_i - x_j; W = grad = 0 beyond eta_cut.
    """
    G = np.asarray(G, dtype=float)
    r = np.asarray(r, dtype=float)
    if eta_cut is None:
        eta_cut = default_eta_cut(alpha_W)
    eta = r @ G.T
    eta2 = np.sum(eta * eta, axis=-1)
    w = np.where(eta2 > eta_cut**2, 0.0, W(eta2, np.linalg.det(G), alpha_W))
    grad = (-4.0 * alpha_W * w * eta2)[..., None] * (eta @ G)
    return w[()], grad, eta2[()]    # [()]: numpy scalars for a single r


def kernel_pair(Gi, Gj, r, alpha_W=0.1, eta_cut=None):
    """W_ij = (W(G_i r) + W(G_j r))/2 and grad_i W_ij likewise (sec. 2.1)."""
    wi, gi, _ = kernel_side(Gi, r, alpha_W, eta_cut)
    wj, gj, _ = kernel_side(Gj, r, alpha_W, eta_cut)
    return 0.5 * (wi + wj), 0.5 * (gi + gj)


def rotation_T(phi, psi, theta):
    """Eq. 9 in radians with the erratum T[2,0] = cos(theta) sin(psi) cos(phi) + sin(theta) sin(phi).

    Equals Rx(theta) Ry(psi) Rz(phi) with passive rotations (phi about z, theta about x).
    """
    cf, sf = math.cos(phi), math.sin(phi)
    cp, sp = math.cos(psi), math.sin(psi)
    ct, st = math.cos(theta), math.sin(theta)
    return np.array([
        [cp * cf, cp * sf, -sp],
        [st * sp * cf - ct * sf, st * sp * sf + ct * cf, cp * st],
        [ct * sp * cf + st * sf, ct * sp * sf - st * cf, cp * ct],
    ])


def rotation_T_deg(phi_deg, psi_deg, theta_deg):
    return rotation_T(*(math.radians(a) for a in (phi_deg, psi_deg, theta_deg)))


def shape_G(G11, G22, G33, phi_deg, psi_deg, theta_deg):
    """Eq. 8: T^T diag(G11, G22, G33) T, angles in degrees, the paper's tuple order."""
    T = rotation_T_deg(phi_deg, psi_deg, theta_deg)
    G = T.T @ np.diag([G11, G22, G33]) @ T
    return 0.5 * (G + G.T)


def _self_check():
    import doctest

    failures, _ = doctest.testmod()
    assert failures == 0

    # orthogonality, and the printed element (3,1) that is not
    T = rotation_T_deg(10, 25, 60)
    assert np.abs(T @ T.T - np.eye(3)).max() < 1e-14 and abs(np.linalg.det(T) - 1) < 1e-14
    Tp = T.copy()
    f, p, t = (math.radians(a) for a in (10, 25, 60))
    Tp[2, 0] = math.sin(t) * math.sin(p) * math.cos(f) + math.sin(t) * math.sin(f)
    assert abs(np.abs(Tp @ Tp.T - np.eye(3)).max() - 0.136) < 1e-3

    # lattice normalisation: sum_j a^3 W(G r_ij) = 1 at a bulk site
    G = shape_G(0.6, 0.5, 0.4, 10, 25, 60)
    a = 0.5
    n = int(math.ceil(cutoff_semi_axis(G, default_eta_cut(0.1)) / a)) + 1
    k = np.arange(-n, n + 1) * a
    r = np.stack(np.meshgrid(k, k, k, indexing="ij"), axis=-1).reshape(-1, 3)
    w, _, _ = kernel_side(G, r)
    assert abs(a**3 * w.sum() - 1.0) < 1e-4, a**3 * w.sum()
    wp, _ = kernel_pair(G, shape_G(0.3, 0.45, 0.5, -30, 45, 0), r)
    assert abs(a**3 * wp.sum() - 1.0) < 1e-4

    # gradient against central differences in x_i
    r0 = np.array([1.2, -0.7, 2.1])
    _, g, _ = kernel_side(G, r0)
    h = 1e-5
    fd = np.array([(kernel_side(G, r0 + h * e)[0] - kernel_side(G, r0 - h * e)[0]) / (2 * h)
                   for e in np.eye(3)])
    assert np.linalg.norm(g - fd) < 1e-6 * np.linalg.norm(g)
    print("kernel_ref self-check passed")


if __name__ == "__main__":
    _self_check()
