"""2D finite-element compliance of a tooth on its rim or body segment (scikit-fem, P2).

The model
---------
One tooth and the rim (FS) or body (CS) under it, one tooth pitch wide, in the transverse
plane, plane strain by default (the face width is many times the tooth height), quadratic
triangles (``ElementTriP2``) on a structured mesh mapped to the exact tooth outline in polar
coordinates about the gear centre (:func:`polar_tooth_mesh`).

* FS tooth on its rim: the inner rim surface rests on the wave generator (radial displacement
  fixed, ``support="radial"``); the two radial cuts of the segment are fixed tangentially (the
  neighbouring teeth carry the same load; the rim's global twist is the cup torsion term).
* CS tooth on its body: the outer surface is fixed (``support="clamped"``), the cuts fixed
  tangentially.

A unit normal force per unit face width is applied at a point of the right flank (the
consistent nodal load of a point force).  The compliance is the displacement, along the load,
of the point where the load's line of action crosses the tooth centre line (Weber's
convention), divided by the force: bending, shear, compression and the rim / body
("foundation") deflection, without the local contact flattening, which the Hertz term of
:mod:`strainwave.load.closed_form` adds with the same reference point.  Units: mm, N, MPa;
compliance in mm / (N/mm) = mm^2/N per unit face width.

Convergence: the centre-line displacement converges under uniform refinement at the rate the
re-entrant corner between the flank and the root circle allows (about h^1.2 with P2; measured
in tests/test_load_fe.py and stated in docs/load.md).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..conventions import FloatArray

__all__ = [
    "ToothMesh",
    "polar_tooth_mesh",
    "rectangle_mesh",
    "solve_compliance",
    "ToothCompliance",
    "tooth_compliance",
]


@dataclass(frozen=True)
class ToothMesh:
    """A triangle mesh of a tooth (mm) with its boundary node sets.

    points : (n, 2) mm; triangles : (m, 3) node indices (counter-clockwise);
    flank : (k,) node indices of the loaded (right, x > 0) flank, base to tip;
    far : nodes of the supported surface (rim bottom or body outside, or the clamped base);
    cuts : nodes of the two side cuts (may be empty); axis_angle : the tooth axis is +y.
    """

    points: FloatArray
    triangles: np.ndarray
    flank: np.ndarray
    far: np.ndarray
    cuts: np.ndarray


def _cells(ny: int, nx: int, index: Callable[[int, int], int]) -> list[tuple[int, int, int]]:
    tri = []
    for i in range(ny):
        for j in range(nx):
            a, b, c, d = index(i, j), index(i, j + 1), index(i + 1, j + 1), index(i + 1, j)
            if (i + j) % 2 == 0:
                tri += [(a, b, c), (a, c, d)]
            else:
                tri += [(a, b, d), (b, c, d)]
    return tri


def polar_tooth_mesh(
    base_radius: float,
    tip_radius: float,
    far_radius: float,
    half_thickness: Callable[[FloatArray], FloatArray],
    pitch_half_angle: float,
    size: float,
) -> ToothMesh:
    """Structured P2-ready mesh of a symmetric tooth on its rim / body segment.

    Parameters
    ----------
    base_radius : radius of the tooth base (FS root circle rf1, CS root circle rf2), mm.
    tip_radius : the tooth tip (ra1; ra2 < rf2 for the internal CS tooth), mm.
    far_radius : the rim's inner surface (FS, < base) or the body's outer surface (CS), mm;
        equal to ``base_radius`` for no rim (the base is then the supported surface).
    half_thickness : tooth half-thickness angle (rad) at radius R, vectorised.
    pitch_half_angle : pi / z, rad.
    size : target element edge, mm.
    """
    h0 = float(half_thickness(np.array([base_radius]))[0])
    height = abs(tip_radius - base_radius)
    rim = abs(base_radius - far_radius)
    nt = max(2, math.ceil(2 * h0 * base_radius / size))
    nh = max(2, math.ceil(height / size))
    na = max(1, math.ceil((pitch_half_angle - h0) * base_radius / size)) if rim > 0 else 0
    nr = max(1, math.ceil(rim / size)) if rim > 0 else 0
    nc = 2 * na + nt
    pts: list[tuple[float, float]] = []

    def polar(r: float, a: float) -> tuple[float, float]:
        return (r * math.sin(a), r * math.cos(a))

    # rim / body block: rows from the far surface to the base circle
    col_angles = np.concatenate(
        [
            np.linspace(-pitch_half_angle, -h0, na + 1)[:-1] if na else np.zeros(0),
            np.linspace(-h0, h0, nt + 1),
            np.linspace(h0, pitch_half_angle, na + 1)[1:] if na else np.zeros(0),
        ]
    )
    radii_rim = np.linspace(far_radius, base_radius, nr + 1)
    for r in radii_rim:
        for a in col_angles:
            pts.append(polar(float(r), float(a)))
    off = len(pts)
    radii_tooth = np.linspace(base_radius, tip_radius, nh + 1)
    halfs = half_thickness(radii_tooth)
    for k in range(1, nh + 1):
        for c in range(nt + 1):
            a = -halfs[k] + 2 * halfs[k] * c / nt
            pts.append(polar(float(radii_tooth[k]), float(a)))

    def rim_ix(i: int, c: int) -> int:
        return i * (nc + 1) + c

    def tooth_ix(k: int, c: int) -> int:
        return rim_ix(nr, na + c) if k == 0 else off + (k - 1) * (nt + 1) + c

    tri = _cells(nr, nc, rim_ix) + _cells(nh, nt, tooth_ix)
    p = np.array(pts)
    t = np.array(tri, dtype=np.int64)
    # orient counter-clockwise
    x, y = p[t, 0], p[t, 1]
    area = (x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0]) - (x[:, 2] - x[:, 0]) * (y[:, 1] - y[:, 0])
    t[area < 0] = t[area < 0][:, [0, 2, 1]]
    flank = np.array([tooth_ix(k, nt) for k in range(nh + 1)])
    if nr:
        far = np.array([rim_ix(0, c) for c in range(nc + 1)])
        cuts = np.array([rim_ix(i, c) for i in range(nr + 1) for c in (0, nc)])
    else:
        far = np.array([tooth_ix(0, c) for c in range(nt + 1)])
        cuts = np.zeros(0, dtype=np.int64)
    return ToothMesh(p, t, flank, far, cuts)


def rectangle_mesh(length: float, height: float, size: float) -> ToothMesh:
    """A rectangular tooth (a cantilever) of thickness ``height`` along x and length
    ``length`` along +y, clamped at y = 0, its loaded flank at x = +height/2."""
    nx = max(2, math.ceil(height / size))
    ny = max(2, math.ceil(length / size))
    xs = np.linspace(-height / 2, height / 2, nx + 1)
    ys = np.linspace(0.0, length, ny + 1)
    p = np.array([(x, y) for y in ys for x in xs])

    def ix(i: int, j: int) -> int:
        return i * (nx + 1) + j

    t = np.array(_cells(ny, nx, ix), dtype=np.int64)
    return ToothMesh(
        p,
        t,
        np.array([ix(i, nx) for i in range(ny + 1)]),
        np.array([ix(0, j) for j in range(nx + 1)]),
        np.zeros(0, dtype=np.int64),
    )


def solve_compliance(
    mesh: ToothMesh,
    youngs_modulus: float,
    poissons_ratio: float,
    load_points: FloatArray,
    load_dirs: FloatArray,
    measure_points: FloatArray,
    *,
    support: str = "radial",
    plane_strain: bool = True,
) -> FloatArray:
    """Compliances (mm^2/N per unit face width) for unit point loads.

    Parameters
    ----------
    load_points, load_dirs, measure_points : (k, 2) each; ``load_dirs`` unit vectors.
    support : ``"radial"`` (far surface: displacement along its radius fixed), ``"clamped"``
        (far surface fixed).  The side cuts are always fixed along their normal.

    Returns
    -------
    (k,) the displacement of ``measure_points[i]`` along ``load_dirs[i]`` per unit force.
    """
    import scipy.sparse.linalg as spla
    from skfem import Basis, ElementTriP2, ElementVector, MeshTri, asm
    from skfem.models.elasticity import lame_parameters, linear_elasticity

    m = MeshTri(mesh.points.T.copy(), mesh.triangles.T.copy())
    basis = Basis(m, ElementVector(ElementTriP2()))
    lam, mu = lame_parameters(youngs_modulus, poissons_ratio)
    if not plane_strain:
        lam = 2 * lam * mu / (lam + 2 * mu)
    K = asm(linear_elasticity(lam, mu), basis)
    n = basis.N

    # Dirichlet conditions on facets whose two end nodes are in a node set.  A radial or
    # tangential condition on a curved surface is imposed on the Cartesian component nearest
    # to it: the segment spans +-pi/z, so the error is O((pi/z)^2) (2.5e-4 for z = 200).
    def facets_of(nodes: np.ndarray) -> np.ndarray:
        s = np.zeros(m.p.shape[1], dtype=bool)
        s[nodes] = True
        f = m.facets
        return np.nonzero(s[f[0]] & s[f[1]] & (m.f2t[1] == -1))[0]

    fixed: list[np.ndarray] = []
    far = basis.get_dofs(facets=facets_of(mesh.far))
    if support == "clamped":
        fixed.append(far.all())
    elif support == "radial":
        fixed.append(far.all("u^2"))
    else:
        raise ValueError(f"support must be 'radial' or 'clamped', got {support!r}")
    if mesh.cuts.size:
        fixed.append(basis.get_dofs(facets=facets_of(mesh.cuts)).all("u^1"))
    D = np.unique(np.concatenate(fixed))
    free = np.setdiff1d(np.arange(n), D)
    lu = spla.splu(K[free][:, free].tocsc(), permc_spec="MMD_AT_PLUS_A")
    lp = np.asarray(load_points, dtype=float)
    ld = np.asarray(load_dirs, dtype=float)
    mp = np.asarray(measure_points, dtype=float)
    k = lp.shape[0]
    # probes of a vector basis: rows [u_x(p_0..p_k-1), u_y(p_0..p_k-1)]
    P_load = basis.probes(lp.T).tocsr()
    P_meas = basis.probes(mp.T).tocsr()
    F = (P_load[:k].T.multiply(ld[:, 0]) + P_load[k:].T.multiply(ld[:, 1])).toarray()
    U = np.zeros((n, k))
    U[free] = lu.solve(F[free])
    ux = np.einsum("ij,ji->i", P_meas[:k].toarray(), U)
    uy = np.einsum("ij,ji->i", P_meas[k:].toarray(), U)
    return ux * ld[:, 0] + uy * ld[:, 1]


@dataclass(frozen=True)
class ToothCompliance:
    """FE compliance of one tooth at points along its loaded flank.

    radius : (k,) mm, the radius of each load point (about the tooth's gear centre);
    compliance : (k,) mm^2/N per unit face width; half_thickness_mm : (k,) half the chord
    thickness at each load point (the Hertz reference depth); elements, dofs: mesh size.
    """

    radius: FloatArray
    compliance: FloatArray
    half_thickness: FloatArray
    elements: int
    dofs: int

    def at(self, radius: FloatArray) -> FloatArray:
        """Compliance at radii (linear in R, clamped to the loaded range), mm^2/N."""
        return np.interp(radius, self.radius, self.compliance)

    def half_thickness_at(self, radius: FloatArray) -> FloatArray:
        """Half tooth thickness at radii (linear in R, clamped to the loaded range), mm."""
        return np.interp(radius, self.radius, self.half_thickness)


def _flank_loads(mesh: ToothMesh, inward_sign: float, n_loads: int, lo: float, hi: float):
    """Load points on the flank chords at fractions between ``lo`` and ``hi`` of the flank."""
    fp = mesh.points[mesh.flank]
    seg = np.diff(fp, axis=0)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(seg[:, 0], seg[:, 1]))])
    targets = s[-1] * np.linspace(lo, hi, n_loads)
    pts, dirs, meas, half = [], [], [], []
    for tgt in targets:
        i = min(int(np.searchsorted(s, tgt, side="right")) - 1, len(seg) - 1)
        w = (tgt - s[i]) / (s[i + 1] - s[i])
        x = fp[i] + w * seg[i]
        tan = seg[i] / np.hypot(*seg[i])
        nrm = np.array([tan[1], -tan[0]])
        if nrm[0] < 0:
            nrm = -nrm  # outward (+x)
        d = -nrm  # the mating flank pushes the tooth inwards
        x_in = x + 1e-9 * d  # a hair inside, for the element finder
        # centre-line point on the line of action
        lam = -x[0] / d[0]
        c = x + lam * d
        pts.append(x_in)
        dirs.append(d)
        meas.append(c)
        half.append(abs(lam))
    radius = np.hypot(np.array(pts)[:, 0], np.array(pts)[:, 1])
    return np.array(pts), np.array(dirs), np.array(meas), np.array(half), radius * inward_sign


@functools.lru_cache(maxsize=64)
def tooth_compliance(
    base_radius: float,
    tip_radius: float,
    far_radius: float,
    half_thickness_key: tuple[tuple[float, ...], tuple[float, ...]],
    pitch_half_angle: float,
    youngs_modulus: float,
    poissons_ratio: float,
    support: str,
    size: float,
    plane_strain: bool = True,
    n_loads: int = 9,
    flank_range: tuple[float, float] = (0.05, 0.95),
) -> ToothCompliance:
    """Compliance of a symmetric tooth at ``n_loads`` points along its flank (cached).

    ``half_thickness_key`` is (radii, half angles) sampled finely along the tooth (hashable, so
    that the result is cached per geometry); the outline is their linear interpolant.
    """
    rr, hh = (np.asarray(a) for a in half_thickness_key)
    order = np.argsort(rr)

    def half(r: FloatArray) -> FloatArray:
        return np.interp(r, rr[order], hh[order])

    mesh = polar_tooth_mesh(base_radius, tip_radius, far_radius, half, pitch_half_angle, size)
    lp, ld, mp, hw, radius = _flank_loads(mesh, 1.0, n_loads, *flank_range)
    c = solve_compliance(
        mesh,
        youngs_modulus,
        poissons_ratio,
        lp,
        ld,
        mp,
        support=support,
        plane_strain=plane_strain,
    )
    o = np.argsort(radius)
    return ToothCompliance(
        radius[o], c[o], hw[o], int(mesh.triangles.shape[0]), int(2 * _p2_nodes(mesh))
    )


def _p2_nodes(mesh: ToothMesh) -> int:
    t = mesh.triangles
    edges = np.sort(np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [0, 2]]]), axis=1)
    return int(mesh.points.shape[0] + np.unique(edges, axis=0).shape[0])
