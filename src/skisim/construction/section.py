"""Layered cross-sections: material map, mass, neutral axis, bending stiffness (vectorised).

A section at station xi is the stack of layers of :class:`~skisim.specs.construction.Construction`
on the full width w(xi), with side inserts (steel edges, sidewalls). Section coordinates:
eta across (0 on the centre line, the section is symmetric), zeta up from the base (0).

The section is cut into a grid of rectangular cells, one material each, by the layer interfaces,
the tops of the inserts (in zeta) and the inner faces of the inserts (in eta). Because every
station has the same layup, the grid has the same topology everywhere: all arrays carry a leading
station axis and all properties are exact sums over rectangles. Only the right half
(0 <= eta <= w/2) is stored; integrals are doubled.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from skisim.specs.construction import Construction


@dataclass(frozen=True)
class SectionGrid:
    """Material map of the right half of the sections at ``n`` stations.

    Attributes
    ----------
    eta_edges : ndarray (n, ny + 1)
        Cell boundaries across, from 0 (centre line) to w/2 (edge). [m]
    zeta_edges : ndarray (n, nz + 1)
        Cell boundaries up, from 0 (base) to the section height; zero-height cells occur where
        an insert top coincides with an interface. [m]
    E, G, rho : ndarray (n, ny, nz)
        Young's modulus [Pa], shear modulus [Pa] and density [kg/m^3] of each cell.
    """

    eta_edges: np.ndarray
    zeta_edges: np.ndarray
    E: np.ndarray
    G: np.ndarray
    rho: np.ndarray

    def station(self, i: int) -> SectionGrid:
        """The grid of station ``i`` alone (leading axis of length 1)."""
        s = slice(i, i + 1)
        return SectionGrid(self.eta_edges[s], self.zeta_edges[s], self.E[s], self.G[s],
                           self.rho[s])


def layer_thicknesses(construction: Construction, core_thickness) -> np.ndarray:
    """Thickness of every layer, bottom to top, at each station.

    Parameters
    ----------
    construction : Construction
        The layup.
    core_thickness : array_like (n,)
        Core thickness at each station. [m]

    Returns
    -------
    ndarray (n, n_layers)
        Layer thicknesses. [m]
    """
    tc = np.atleast_1d(np.asarray(core_thickness, dtype=float))
    cols = [tc if layer.is_core else np.full_like(tc, layer.thickness)
            for layer in construction.layers]
    return np.stack(cols, axis=1)


def section_grid(construction: Construction, full_width, core_thickness) -> SectionGrid:
    """Cut the sections at ``n`` stations into rectangular single-material cells.

    Parameters
    ----------
    construction : Construction
        The layup (layers and side inserts).
    full_width : array_like (n,)
        Width of the running surface at each station. [m]
    core_thickness : array_like (n,)
        Core thickness at each station. [m]

    Returns
    -------
    SectionGrid
        The right half of each section.
    """
    layers = construction.layers
    half = 0.5 * np.atleast_1d(np.asarray(full_width, dtype=float))
    thick = layer_thicknesses(construction, core_thickness)
    n, n_layers = thick.shape
    interfaces = np.concatenate([np.zeros((n, 1)), np.cumsum(thick, axis=1)], axis=1)
    inserts = [(j, layer) for j, layer in enumerate(layers) if layer.side_material is not None]
    tops = []
    for j, layer in inserts:
        height = thick[:, j] if layer.side_height is None else np.full(n, layer.side_height)
        tops.append(np.minimum(interfaces[:, j] + height, interfaces[:, -1]))
    zeta_edges = np.sort(np.concatenate([interfaces] + [t[:, None] for t in tops], axis=1), axis=1)
    side_widths = sorted({layer.side_width for _, layer in inserts}, reverse=True)
    eta_edges = np.stack([np.zeros(n)] + [half - s for s in side_widths] + [half], axis=1)

    eta_mid = 0.5 * (eta_edges[:, 1:] + eta_edges[:, :-1])[:, :, None]     # (n, ny, 1)
    zeta_mid = 0.5 * (zeta_edges[:, 1:] + zeta_edges[:, :-1])[:, None, :]  # (n, 1, nz)
    ny, nz = eta_mid.shape[1], zeta_mid.shape[2]
    # layer index of each cell: number of interior interfaces at or below the cell's middle
    k = np.sum(zeta_mid[..., None] >= interfaces[:, None, None, 1:-1], axis=-1)
    k = np.broadcast_to(k, (n, ny, nz))
    props = np.array([[lay.material.E, lay.material.G, lay.material.rho] for lay in layers])
    E, G, rho = (props[k, c].copy() for c in range(3))
    # inserts: the lowest layer's insert wins where inserts overlap, so paint top-down
    for (j, layer), top in reversed(list(zip(inserts, tops, strict=True))):
        inside = ((eta_mid > half[:, None, None] - layer.side_width)
                  & (zeta_mid >= interfaces[:, j, None, None])
                  & (zeta_mid < top[:, None, None]))
        mat = layer.side_material
        E = np.where(inside, mat.E, E)
        G = np.where(inside, mat.G, G)
        rho = np.where(inside, mat.rho, rho)
    return SectionGrid(eta_edges, zeta_edges, E, G, rho)


def section_properties(grid: SectionGrid) -> dict[str, np.ndarray]:
    """Mass, neutral axis and bending stiffness of layered sections.

    Parameters
    ----------
    grid : SectionGrid
        Material map (right halves) at ``n`` stations.

    Returns
    -------
    dict of ndarray (n,)
        ``height`` [m], ``mass_per_length`` [kg/m], ``centroid_height`` (mass centre above the
        base) [m], ``EA`` [N], ``neutral_axis_height`` [m], ``EI`` (about the transverse axis
        through the neutral axis) [N m^2], ``mass_moment_eta`` = int rho eta^2 dA [kg m],
        ``mass_moment_zeta`` = int rho (zeta - zeta_G)^2 dA [kg m].

    Notes
    -----
    Transformed section (Euler-Bernoulli, plane sections, uniaxial stress, no Poisson coupling):
    zeta_n = sum E_i A_i zeta_i / sum E_i A_i and
    EI = sum E_i (b_i h_i^3 / 12 + A_i (zeta_i - zeta_n)^2), with cell widths b_i, heights h_i,
    areas A_i and centres zeta_i; both halves counted.
    """
    d_eta = np.diff(grid.eta_edges, axis=1)[:, :, None]
    d_zeta = np.diff(grid.zeta_edges, axis=1)[:, None, :]
    eta_c = 0.5 * (grid.eta_edges[:, 1:] + grid.eta_edges[:, :-1])[:, :, None]
    zeta_c = 0.5 * (grid.zeta_edges[:, 1:] + grid.zeta_edges[:, :-1])[:, None, :]
    area = 2.0 * d_eta * d_zeta                       # both halves
    sum_cells = (1, 2)
    mass = np.sum(grid.rho * area, axis=sum_cells)
    zeta_g = np.sum(grid.rho * area * zeta_c, axis=sum_cells) / mass
    EA = np.sum(grid.E * area, axis=sum_cells)
    zeta_n = np.sum(grid.E * area * zeta_c, axis=sum_cells) / EA
    own = area * d_zeta**2 / 12.0
    EI = np.sum(grid.E * (own + area * (zeta_c - zeta_n[:, None, None]) ** 2), axis=sum_cells)
    mass_eta = np.sum(grid.rho * area * (eta_c**2 + d_eta**2 / 12.0), axis=sum_cells)
    mass_zeta = np.sum(grid.rho * (own + area * (zeta_c - zeta_g[:, None, None]) ** 2),
                       axis=sum_cells)
    return {
        "height": grid.zeta_edges[:, -1].copy(),
        "mass_per_length": mass,
        "centroid_height": zeta_g,
        "EA": EA,
        "neutral_axis_height": zeta_n,
        "EI": EI,
        "mass_moment_eta": mass_eta,
        "mass_moment_zeta": mass_zeta,
    }


def central_column_levels(grid: SectionGrid) -> tuple[np.ndarray, np.ndarray]:
    """Full-width layering seen on the centre line (side inserts ignored).

    Returns
    -------
    thickness : ndarray (n, nz)
        Level thicknesses, bottom to top (zero-height levels included). [m]
    G : ndarray (n, nz)
        Shear modulus of each level on the centre line. [Pa]
    """
    return np.diff(grid.zeta_edges, axis=1), grid.G[:, 0, :].copy()
